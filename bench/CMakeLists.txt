# Google Benchmark binaries. Speed is measured here, in one run on the same data, never
# in ctest (machines are noisy).
find_package(benchmark REQUIRED)

add_executable(bench_reference bench_reference.cpp)
target_link_libraries(bench_reference PRIVATE uwme_reference uwme_stimuli opencv_core opencv_imgproc
  benchmark::benchmark)

# Decoding a frame in uwme-frame-decoder beside cv::imread in-process (docs/performance.md).
add_executable(bench_frame_decoder bench_frame_decoder.cpp)
target_link_libraries(bench_frame_decoder PRIVATE uwme_frame_decoding opencv_imgproc opencv_imgcodecs benchmark::benchmark)
target_compile_definitions(bench_frame_decoder PRIVATE UWME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_frame_decoder uwme-frame-decoder)
