# The board's texture unit (thesis 4.4 in hardware; the specification is
# reference_model/texture_unit.h): patch fetches from the frame and reference memories,
# Laws energies, similarity, the frame's threshold and the decisions.
add_library(uwme_rtl_texture_unit STATIC texture_unit.cpp texture_datapath.cpp)
# uwme_reference only for shared types, constants and the geometry (TextureUnitParams,
# texture_unit_geometry, the closed-form clocks, laws_coefficients): the datapath
# (texture_datapath.h) computes every value itself, clock by clock.
target_link_libraries(uwme_rtl_texture_unit PUBLIC uwme_systemc_common uwme_rtl_clock uwme_reference)

# Loosely-timed TLM-2.0 view (texture_unit_lt.h): one message per frame from the board
# controller, the patch rows read from the SdramLt memories, the closed-form clocks.
add_library(uwme_tlm_texture_unit STATIC texture_unit_lt.cpp)
target_link_libraries(uwme_tlm_texture_unit PUBLIC uwme_systemc_common uwme_reference)
