# Testbench of the SystemC views: PAL video source, scoreboards against the
# reference model. Placeholder: issue 3 fills it (sources, and a link to
# uwme_reference); until then it is an INTERFACE library carrying only SystemC,
# so that targets can already name it.
add_library(uwme_testbench INTERFACE)
target_link_libraries(uwme_testbench INTERFACE uwme_systemc_common)
