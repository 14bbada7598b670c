# Synthetic underwater image sequences with exact ground truth (docs/stimuli.md).
add_library(uwme_stimuli
  generator.cpp
  io.cpp
  noise.cpp
  seabed.cpp
  trajectory.cpp
  fish.cpp
  render.cpp)
target_include_directories(uwme_stimuli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uwme_stimuli
  PUBLIC opencv_core
  PRIVATE opencv_imgproc uwme_png yaml-cpp)  # uwme_png: app/png_io.h, cv::imwrite's bytes without OpenCV's codecs
