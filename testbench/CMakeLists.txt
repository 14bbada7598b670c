# Testbench of the SystemC views: the PAL video source (pal_source.h) and the
# whole-chip testbench (chip_testbench.h: camera -> board -> PCI -> host_driver.h, the
# host PC as a module that sees the board only through PCI).
add_library(uwme_testbench STATIC pal_source.cpp)
target_link_libraries(uwme_testbench PUBLIC uwme_systemc_common uwme_rtl_clock uwme_rtl_video_line uwme_reference opencv_core)

add_library(uwme_chip_testbench STATIC chip_testbench.cpp host_driver.cpp)
target_link_libraries(uwme_chip_testbench PUBLIC uwme_testbench uwme_rtl_accelerator uwme_board_protocol fmt::fmt)

# The same testbench for the loosely-timed view: camera (TLM), board (TLM), HostDriver.
add_library(uwme_chip_testbench_lt STATIC chip_testbench_lt.cpp pal_source_lt.cpp)
target_link_libraries(uwme_chip_testbench_lt PUBLIC uwme_chip_testbench uwme_tlm_accelerator)
