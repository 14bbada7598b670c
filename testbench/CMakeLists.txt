# Testbench of the SystemC views: the PAL video source (pal_source.h) and, later,
# scoreboards against the reference model.
add_library(uwme_testbench STATIC pal_source.cpp)
target_link_libraries(uwme_testbench PUBLIC uwme_systemc_common opencv_core)
