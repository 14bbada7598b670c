# The board's host protocol (systemc_modules/board_protocol): map, prediction codec, drop reasons.
uwme_add_systemc_test(test_board_protocol SOURCES test_board_protocol.cpp LIBS uwme_board_protocol TIMEOUT 60)
