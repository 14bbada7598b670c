# GoogleTest suites, one ctest entry per test case (gtest_discover_tests). Pure C++
# code runs in ordinary gtest binaries; a SystemC test that simulates gets an
# executable of its own (SystemC cannot elaborate twice in one process).
find_package(GTest REQUIRED)
include(GoogleTest)

# uwme_add_gtest(NAME SOURCES src... LIBS lib... [TIMEOUT s])
function(uwme_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    UWME_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UWME_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    UWME_OPENCV_SAMPLES_DIR="/usr/share/doc/opencv-doc/examples/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
endfunction()

add_subdirectory(reference_model)
add_subdirectory(host_model)
add_subdirectory(stimuli)
add_subdirectory(app)
if(UWME_WITH_SYSTEMC)
  add_subdirectory(systemc)
endif()
