# The board's host protocol (host-memory map, prediction codec, drop reasons), no SystemC:
# one definition for the RTL board, the TLM board and the host driver.
add_library(uwme_board_protocol STATIC board_protocol.cpp)
target_include_directories(uwme_board_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uwme_board_protocol PUBLIC uwme_reference)
target_compile_features(uwme_board_protocol PUBLIC cxx_std_17)
