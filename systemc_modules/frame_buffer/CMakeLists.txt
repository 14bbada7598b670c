# Frame buffers (thesis 6.2.6): an SDR SDRAM channel with its controller (sdram.h).
add_library(uwme_rtl_frame_buffer STATIC sdram.cpp)
target_link_libraries(uwme_rtl_frame_buffer PUBLIC uwme_systemc_common uwme_rtl_clock opencv_core)

# Loosely-timed TLM-2.0 view (sdram_lt.h): b_transport + DMI target.
add_library(uwme_tlm_frame_buffer STATIC sdram_lt.cpp)
target_link_libraries(uwme_tlm_frame_buffer PUBLIC uwme_rtl_frame_buffer)
