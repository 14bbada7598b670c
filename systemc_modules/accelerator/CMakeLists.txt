# The accelerator board, RTL view: the chip top level (thesis fig. 6.1) and the memory
# switch; the board controller is in ../board_controller.
add_library(uwme_rtl_accelerator STATIC
  accelerator.cpp
  memory_switch.cpp)
target_link_libraries(uwme_rtl_accelerator PUBLIC
  uwme_rtl_corner_detector uwme_rtl_frame_grabber uwme_rtl_frame_buffer uwme_rtl_address_generator
  uwme_rtl_matcher uwme_rtl_pci uwme_rtl_board_controller uwme_board_protocol uwme_rtl_texture_unit)

# The accelerator board, loosely-timed TLM-2.0 view (accelerator_lt.h): the netlist of
# the blocks' LT views (uwme_rtl_accelerator for the shared configuration and its checks).
add_library(uwme_tlm_accelerator STATIC accelerator_lt.cpp)
target_link_libraries(uwme_tlm_accelerator PUBLIC
  uwme_rtl_accelerator uwme_tlm_frame_grabber uwme_tlm_corner_detector uwme_tlm_frame_buffer
  uwme_tlm_address_generator uwme_tlm_matcher uwme_tlm_board_controller uwme_tlm_pci)
