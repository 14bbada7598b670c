# The uwme-sim program: configuration, frame input, the run loop and its outputs.
add_library(uwme_app
  config.cpp
  input.cpp
  outputs.cpp
  params.cpp
  run.cpp)
target_include_directories(uwme_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uwme_app PUBLIC uwme_reference uwme_host uwme_stimuli
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)

add_executable(uwme-sim main.cpp)
target_link_libraries(uwme-sim PRIVATE uwme_app CLI11::CLI11)
# The README and scripts run build/uwme-sim.
set_target_properties(uwme-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
