# PAL video source (testbench/pal_source.h). One simulating test per executable.
uwme_add_systemc_test(test_pal_source_timing SOURCES test_pal_source_timing.cpp LIBS uwme_testbench TIMEOUT 60)
uwme_add_systemc_test(test_pal_source_faults SOURCES test_pal_source_faults.cpp LIBS uwme_testbench TIMEOUT 60)
uwme_add_systemc_test(test_pal_source_stream SOURCES test_pal_source_stream.cpp LIBS uwme_testbench TIMEOUT 60)
