# The uwme-sim program: configuration, frame input, the run loop and its outputs.

# Frames are decoded in processes of their own (frame_decoder.h): a decoder that aborts or
# hangs on a malformed file cannot end uwme-sim. Images go to uwme-frame-decoder, with
# OpenCV's image codecs only (it starts in half the time of one that also loads the video
# I/O with FFmpeg and GStreamer), a video to uwme-video-decoder. The client and the
# helpers' loop are one library; the paths this build puts the helpers at are for the
# programs that do not run beside them (tests, fuzz targets).
#
# Neither uwme-sim nor the helpers link OpenCV's image codecs (about 140 shared libraries
# with GDAL and GDCM: 50-80 ms of dynamic linking at every start, docs/performance.md
# "Start-up"). PNG is written and read with libpng (png_io.h, cv::imwrite's bytes and
# cv::imread's pixels); any other image the helpers read through the codecs in a module
# they load on first use (opencv_imread_module.cpp).
# The helpers' side (frame_decoder_server.cpp) and read_png use OpenCV's headers (cv::Mat
# types) but none of its libraries: uwme-frame-decoder does not load even libopencv_core
# (17 shared libraries with LAPACK, TBB and X11).
add_library(uwme_png_read png_read.cpp)
target_include_directories(uwme_png_read PUBLIC ${PROJECT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(uwme_png_read PUBLIC PNG::PNG)
add_library(uwme_png png_io.cpp)
target_link_libraries(uwme_png PUBLIC uwme_png_read opencv_core)

add_library(uwme_opencv_imread MODULE opencv_imread_module.cpp)
target_include_directories(uwme_opencv_imread PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(uwme_opencv_imread PRIVATE opencv_core opencv_imgcodecs)
set_target_properties(uwme_opencv_imread PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_library(uwme_frame_decoder_server frame_decoder_server.cpp)
target_compile_definitions(uwme_frame_decoder_server PRIVATE UWME_OPENCV_IMREAD_BUILT="$<TARGET_FILE:uwme_opencv_imread>")
target_link_libraries(uwme_frame_decoder_server PUBLIC uwme_png_read PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(uwme_frame_decoder_server uwme_opencv_imread)

add_library(uwme_frame_decoding frame_decoder.cpp)
target_include_directories(uwme_frame_decoding PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(uwme_frame_decoding PRIVATE
  UWME_FRAME_DECODER_BUILT="${CMAKE_BINARY_DIR}/uwme-frame-decoder"
  UWME_VIDEO_DECODER_BUILT="${CMAKE_BINARY_DIR}/uwme-video-decoder")
target_link_libraries(uwme_frame_decoding PUBLIC opencv_core fmt::fmt)
add_executable(uwme-frame-decoder frame_decoder_main.cpp)
target_link_libraries(uwme-frame-decoder PRIVATE uwme_frame_decoder_server)
add_executable(uwme-video-decoder video_decoder_main.cpp)
target_link_libraries(uwme-video-decoder PRIVATE uwme_frame_decoder_server opencv_videoio opencv_core)
set_target_properties(uwme-frame-decoder uwme-video-decoder PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_library(uwme_app
  config.cpp
  eval.cpp
  input.cpp
  outputs.cpp
  params.cpp
  plot_script.cpp
  provenance.cpp
  quality.cpp
  realtime_plot.cpp
  run.cpp
  session.cpp
  schedule.cpp
  sweep.cpp
  thesis.cpp
  timing_closure.cpp
  viz.cpp)
target_include_directories(uwme_app PUBLIC ${PROJECT_SOURCE_DIR})
# `uwme-sim sweep` draws its plots with this script (Debian's matplotlib).
target_compile_definitions(uwme_app PRIVATE UWME_PLOT_SWEEP_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py")
# `uwme-sim eval` draws the chapter-4 experiments with this one.
target_compile_definitions(uwme_app PRIVATE UWME_PLOT_EVAL_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_eval.py")
# `uwme-sim thesis` runs the thesis as published unless told otherwise.
target_compile_definitions(uwme_app PRIVATE UWME_THESIS_CONFIG="${PROJECT_SOURCE_DIR}/configs/thesis.yaml")
target_link_libraries(uwme_app PUBLIC uwme_frame_decoding uwme_png uwme_reference uwme_host uwme_stimuli
  opencv_core opencv_imgproc opencv_features2d opencv_calib3d
  yaml-cpp fmt::fmt nlohmann_json::nlohmann_json OpenSSL::Crypto)

# The SystemC views of the accelerator (--model rtl), in their own library so that the
# rest of the program and its tests do not need SystemC.
if(UWME_WITH_SYSTEMC)
  add_library(uwme_app_rtl STATIC chip_run.cpp run_rtl.cpp run_tlm.cpp)
  target_link_libraries(uwme_app_rtl PUBLIC uwme_app uwme_chip_testbench uwme_chip_testbench_lt uwme_sc_tracing)
endif()

# Whatever links uwme_app reads frames through the helper: build it with them.
add_dependencies(uwme_app uwme-frame-decoder uwme-video-decoder)

add_executable(uwme-sim main.cpp)
target_link_libraries(uwme-sim PRIVATE uwme_app CLI11::CLI11)
if(UWME_WITH_SYSTEMC)
  target_link_libraries(uwme-sim PRIVATE uwme_app_rtl)
  target_compile_definitions(uwme-sim PRIVATE UWME_WITH_SYSTEMC=1)
endif()
# The README and scripts run build/uwme-sim.
set_target_properties(uwme-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
