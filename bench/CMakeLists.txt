# Google Benchmark binaries. Speed is measured here, in one run on the same data, never
# in ctest (machines are noisy).
find_package(benchmark REQUIRED)

add_executable(bench_reference bench_reference.cpp)
target_link_libraries(bench_reference PRIVATE uwme_reference uwme_stimuli opencv_core opencv_imgproc
  benchmark::benchmark)
