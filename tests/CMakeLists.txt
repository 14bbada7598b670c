# GoogleTest suites, one ctest entry per test case (gtest_discover_tests). Pure C++
# code runs in ordinary gtest binaries; a SystemC test that simulates gets an
# executable of its own (SystemC cannot elaborate twice in one process).
find_package(GTest REQUIRED)
include(GoogleTest)

# Labels (ctest -L): `unit` a library or block on its own, `chip` a whole-chip
# simulation, `program` the uwme-sim executable run as a user runs it, `smoke` the short
# whole-chip runs (a chip simulation and the program in every view), `long` the
# exhaustive checks. scripts/test.sh --quick runs `unit|smoke` and builds only their
# executables (the target uwme_quick_tests; CI's sanitizer run).
# uwme_register_quick_target(TARGET LABELS...): TARGET is needed by the quick tests.
function(uwme_register_quick_target target)
  if(ARGN MATCHES "(^|;)(unit|smoke)(;|$)")
    set_property(GLOBAL APPEND PROPERTY UWME_QUICK_TARGETS ${target})
  endif()
endfunction()

# Test data: the repository's own (stimuli/, fuzz/corpus/) and Debian's opencv-doc images
# (UWME_OPENCV_SAMPLES_DIR; scripts/install_deps.sh installs them). No test reads the
# real frames beside the repository (../shared/data): a clone does not have them. A test
# that needs them must say so and GTEST_SKIP (or exit with its SKIP_RETURN_CODE) with a
# message when they are absent, never fall back to other data.
# uwme_add_gtest(NAME SOURCES src... LIBS lib... [TIMEOUT s] [LABELS l...])  (default unit)
function(uwme_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    UWME_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    UWME_OPENCV_SAMPLES_DIR="/usr/share/doc/opencv-doc/examples/data")
  # Discovery runs the executable: under the sanitizers it starts slower.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
  uwme_register_quick_target(${name} ${T_LABELS})
endfunction()

add_subdirectory(reference_model)
add_subdirectory(host_model)
add_subdirectory(stimuli)
add_subdirectory(app)
if(UWME_WITH_SYSTEMC)
  add_subdirectory(systemc)
endif()

# Everything `ctest -L "unit|smoke"` runs (scripts/test.sh --quick).
get_property(uwme_quick_targets GLOBAL PROPERTY UWME_QUICK_TARGETS)
add_custom_target(uwme_quick_tests)
add_dependencies(uwme_quick_tests ${uwme_quick_targets})
