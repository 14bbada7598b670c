# libFuzzer targets (clang only; scripts/fuzz.sh builds and runs them): the inputs people
# hand to uwme-sim. Each target lets through only the errors the program reports as bad
# input (ConfigError, InputError); any other exception, a crash or a sanitizer report
# is a finding.
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE uwme_app)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_image_loader fuzz_image_loader.cpp)
target_link_libraries(fuzz_image_loader PRIVATE uwme_app opencv_imgcodecs)  # its first frame: cv::imwrite
target_link_options(fuzz_image_loader PRIVATE -fsanitize=fuzzer)
