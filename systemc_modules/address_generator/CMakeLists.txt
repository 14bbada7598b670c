# Address generator / window prefetch (thesis 6.2.6, eq. 6.11, fig. 6.10): corners in,
# projection + clamp, SDRAM window fetch, dual-clock FIFO, matcher write port and start.
add_library(uwme_rtl_address_generator STATIC address_generator.cpp)
# uwme_reference only for shared types (MatchParams, FixedHomography's Q39.24 words).
target_link_libraries(uwme_rtl_address_generator PUBLIC uwme_systemc_common uwme_rtl_clock uwme_reference)

# Loosely-timed TLM-2.0 view (address_generator_lt.h): the prediction registers, the
# search centre of eq. 4.3 and the window-load cycles, DMI to the three memories.
add_library(uwme_tlm_address_generator STATIC address_generator_lt.cpp)
target_link_libraries(uwme_tlm_address_generator PUBLIC uwme_tlm_frame_grabber uwme_reference uwme_board_protocol)
