# Gated clocks (gated_clock.h, docs/clocks.md): clock channels that stop toggling while
# every block of their domain sleeps, and the clock look-ups the blocks use.
add_library(uwme_rtl_clock STATIC gated_clock.cpp)
target_link_libraries(uwme_rtl_clock PUBLIC uwme_systemc_common)
