# SDRAM frame buffer (systemc_modules/frame_buffer/sdram.h). One simulating test per executable.
uwme_add_systemc_test(test_sdram_timing SOURCES test_sdram_timing.cpp LIBS uwme_rtl_frame_buffer TIMEOUT 60)
uwme_add_systemc_test(test_sdram_images SOURCES test_sdram_images.cpp LIBS uwme_rtl_frame_buffer TIMEOUT 60)
uwme_add_systemc_test(test_sdram_lazy_refresh SOURCES test_sdram_lazy_refresh.cpp LIBS uwme_rtl_frame_buffer TIMEOUT 120)
# The loosely-timed view against the RTL controller.
uwme_add_systemc_test(test_sdram_lt SOURCES test_sdram_lt.cpp LIBS uwme_tlm_frame_buffer TIMEOUT 60)
