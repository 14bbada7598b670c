# The board controller (thesis fig. 6.1's control unit): frame sequencing and the
# crossings between the pixel, memory, matcher and PCI clock domains.
add_library(uwme_rtl_board_controller STATIC
  board_controller.cpp
  pixel_side.cpp
  memory_side.cpp
  matcher_side.cpp
  pci_side.cpp)
target_link_libraries(uwme_rtl_board_controller PUBLIC
  uwme_rtl_corner_detector uwme_rtl_frame_buffer uwme_rtl_address_generator uwme_rtl_matcher uwme_rtl_clock
  uwme_board_protocol)

# Loosely-timed TLM-2.0 view (board_controller_lt.h): sequencing, the corner-list RAM,
# the PCI job queue, the host registers and the per-frame monitors.
add_library(uwme_tlm_board_controller STATIC board_controller_lt.cpp)
target_link_libraries(uwme_tlm_board_controller PUBLIC
  uwme_tlm_frame_grabber uwme_tlm_corner_detector uwme_tlm_address_generator uwme_tlm_matcher uwme_tlm_texture_unit
  uwme_board_protocol)
