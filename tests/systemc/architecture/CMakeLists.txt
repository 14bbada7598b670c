# docs/architecture.dot against the model (check_architecture_dot.sh): board_hierarchy
# elaborates one view of the board per run and lists its blocks; one test per view.
# (The rendered SVG against the .dot: test_architecture_svg, tests/app.)
add_executable(board_hierarchy board_hierarchy.cpp)
target_link_libraries(board_hierarchy PRIVATE uwme_chip_testbench_lt)
foreach(view rtl tlm)
  add_test(NAME test_architecture_${view}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_architecture_dot.sh $<TARGET_FILE:board_hierarchy> ${view}
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_architecture_${view} PROPERTIES TIMEOUT 60 LABELS "systemc;unit")
endforeach()
uwme_register_quick_target(board_hierarchy unit)
