# Board controller tests (systemc_modules/board_controller). One simulating test per executable.
# The RTL view's structure: one module per clock domain, every crossing a signal of the
# wrapper with one writing side and a reading side in another domain.
uwme_add_systemc_test(test_board_domains SOURCES test_board_domains.cpp LIBS uwme_chip_testbench TIMEOUT 60)
# The loosely-timed view between stand-ins of its neighbours and the PCI DMA LT.
uwme_add_systemc_test(test_board_controller_lt SOURCES test_board_controller_lt.cpp
  LIBS uwme_tlm_board_controller uwme_tlm_frame_buffer uwme_tlm_pci TIMEOUT 60)
