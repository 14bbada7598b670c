# Address generator / window prefetch (thesis 6.2.6, eq. 6.11, fig. 6.10): corners in,
# projection + clamp, SDRAM window fetch, dual-clock FIFO, matcher write port and start.
add_library(uwme_rtl_address_generator STATIC address_generator.cpp)
# uwme_reference only for shared types (MatchParams, FixedHomography's Q39.24 words).
target_link_libraries(uwme_rtl_address_generator PUBLIC uwme_systemc_common uwme_rtl_clock uwme_reference)
