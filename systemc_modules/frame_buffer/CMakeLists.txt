# Frame buffers (thesis 6.2.6): an SDR SDRAM channel with its controller (sdram.h).
add_library(uwme_rtl_frame_buffer STATIC sdram.cpp)
target_link_libraries(uwme_rtl_frame_buffer PUBLIC uwme_systemc_common uwme_rtl_clock opencv_core)
