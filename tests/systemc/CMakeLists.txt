# SystemC tests. SystemC cannot elaborate twice in one process, so each simulating
# test is an executable of its own with its own main (main -> sc_elab_and_sim ->
# sc_main -> RUN_ALL_TESTS); gtest_main is not used here. One ctest entry per
# executable, each with a timeout.

# The shared main (sc_elab_and_sim -> sc_main -> RUN_ALL_TESTS, SystemC errors as
# test failures).
add_library(uwme_sc_gtest_main STATIC sc_gtest_main.cpp)
target_link_libraries(uwme_sc_gtest_main PUBLIC uwme_systemc_common GTest::gtest)

# uwme_add_systemc_test(NAME SOURCES src... [LIBS lib...] [TIMEOUT s] [LABELS l...])
# (labels: systemc and, by default, unit; see tests/CMakeLists.txt)
function(uwme_add_systemc_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE uwme_sc_gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE UWME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    TIMEOUT ${T_TIMEOUT}
    LABELS "systemc;${T_LABELS}"
    # Keep the kernel's copyright banner out of the test logs.
    ENVIRONMENT "SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=DISABLE")
  uwme_register_quick_target(${name} ${T_LABELS})
endfunction()

uwme_add_systemc_test(test_systemc_kernel SOURCES test_systemc_kernel.cpp TIMEOUT 60)

# One folder per block, each with its own unit-test executables.
add_subdirectory(common)
add_subdirectory(testbench)
add_subdirectory(corner_detector)
add_subdirectory(matcher)
add_subdirectory(frame_buffer)
add_subdirectory(pci)
add_subdirectory(address_generator)
add_subdirectory(texture_unit)
add_subdirectory(frame_grabber)
add_subdirectory(clock)
add_subdirectory(board_protocol)
add_subdirectory(board_controller)
add_subdirectory(accelerator)
add_subdirectory(architecture)
