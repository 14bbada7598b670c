# Matcher RTL view (thesis 6.2.2–6.2.5): window buffers, PE array (Yang, AB1, AS1), PPE
# with Li's pipelined square root, max block, result FIFO, K lanes of them.
# docs/rtl_matcher.md describes it.
add_library(uwme_rtl_matcher STATIC
  ab1_array.cpp
  as1_array.cpp
  li_sqrt_unit.cpp
  matcher.cpp
  pe_array.cpp
  ppe.cpp
  yang_array.cpp)
# uwme_reference only for shared types and constants (WindowSums, MatchParams, widths::):
# the RTL computes every result itself, cycle by cycle.
target_link_libraries(uwme_rtl_matcher PUBLIC uwme_systemc_common uwme_rtl_clock uwme_reference)

# Loosely-timed TLM-2.0 view (matcher_lt.h): the reference kernel with the RTL's fetch
# and match cycles, its windows from the address generator's LT view.
add_library(uwme_tlm_matcher STATIC matcher_lt.cpp)
target_link_libraries(uwme_tlm_matcher PUBLIC uwme_systemc_common uwme_reference uwme_tlm_address_generator)
