cmake_minimum_required(VERSION 3.16)
project(uwme_vp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Virtual prototype of an FPGA motion-estimation accelerator for underwater video")

# C++17 everywhere: it must match the standard SystemC was built with, or the link
# fails on sc_api_version_..._cxx201703L.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(UWME_BUILD_TESTS "Build the GoogleTest suites" ON)
option(UWME_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(UWME_WITH_SYSTEMC "Build the SystemC views (RTL/TLM)" ON)
option(UWME_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UWME_FUZZ "Build the libFuzzer targets of fuzz/ (clang; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(UWME_SANITIZE)
  # -O1, as AddressSanitizer's documentation advises (higher levels may optimise away
  # the faulty access a check watches), and instrumented code at -O3 takes GCC 3-4x
  # longer to compile (72 s against 19 s for one test file); -g1 gives the reports'
  # stack traces their file and line.
  set(CMAKE_CXX_FLAGS_RELEASE "-O1 -g1 -DNDEBUG")
  # GCC 12's -Wmaybe-uninitialized misfires on instrumented code (std::regex's NFA states
  # in libstdc++); the Release build keeps the warning.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  add_link_options(-fsanitize=address,undefined)
endif()

if(UWME_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UWME_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Coverage for the fuzzer in every library, ASan + UBSan to turn bugs into reports.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d features2d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)       # PNG without OpenCV's image codecs (app/png_io.h)
find_package(OpenSSL REQUIRED)   # SHA-256 of a run's inputs (app/provenance.cpp)
if(UWME_WITH_SYSTEMC)
  include(UwmeSystemC)   # defines the imported target uwme::systemc
endif()

# Libraries, in dependency order. Every folder is one part of the design:
#   reference_model/  the bit-accurate algorithm, no SystemC (the scoreboard)
#   host_model/       the host's algorithms: texture rejection, homography, mosaic
#   stimuli/          synthetic underwater sequences with exact ground truth
#   systemc_modules/  the accelerator's RTL / TLM views (SystemC)
#   testbench/        PAL video source and scoreboards for the SystemC views
#   app/              the uwme-sim program: configuration, input, run loop, outputs
add_subdirectory(reference_model)
add_subdirectory(host_model)
add_subdirectory(stimuli)
if(UWME_WITH_SYSTEMC)
  add_subdirectory(systemc_modules)
  add_subdirectory(testbench)
endif()
add_subdirectory(app)

if(UWME_FUZZ)
  add_subdirectory(fuzz)
endif()
if(UWME_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UWME_BUILD_BENCH)
  add_subdirectory(bench)
endif()
