# The board controller's structure: one module per clock domain, every crossing a signal
# of the wrapper with one writing side and a reading side in another domain.
uwme_add_systemc_test(test_board_domains SOURCES test_board_domains.cpp LIBS uwme_chip_testbench TIMEOUT 60)
