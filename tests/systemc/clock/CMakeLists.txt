# Gated clocks (systemc_modules/clock/gated_clock.h, docs/clocks.md). One simulating test
# per executable: the clock alone beside an sc_clock, then block benches instantiated
# twice in one elaboration, on sc_clocks and on GatedClocks, with identical results.
uwme_add_systemc_test(test_gated_clock SOURCES test_gated_clock.cpp LIBS uwme_rtl_clock TIMEOUT 60)
uwme_add_systemc_test(test_gated_clock_level SOURCES test_gated_clock_level.cpp LIBS uwme_rtl_clock TIMEOUT 60)
uwme_add_systemc_test(test_clock_frame_grabber SOURCES test_clock_frame_grabber.cpp
  LIBS uwme_rtl_frame_grabber uwme_rtl_frame_buffer uwme_testbench opencv_imgcodecs opencv_imgproc opencv_core
  TIMEOUT 120)
uwme_add_systemc_test(test_clock_address_generator SOURCES test_clock_address_generator.cpp
  LIBS uwme_rtl_address_generator uwme_rtl_matcher uwme_rtl_frame_buffer uwme_reference opencv_imgcodecs
  TIMEOUT 120)
uwme_add_systemc_test(test_clock_pci SOURCES test_clock_pci.cpp LIBS uwme_rtl_pci TIMEOUT 60)
