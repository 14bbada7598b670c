# Frame grabber (systemc_modules/frame_grabber/frame_grabber.h). One simulating test per
# executable: PAL source -> grabber -> two SDRAM frame memories, at two rows of table 6.7.
set(UWME_FG_TEST_LIBS uwme_rtl_frame_grabber uwme_rtl_frame_buffer uwme_testbench opencv_imgcodecs opencv_imgproc
    opencv_core)
# The same test at the thesis' design point (420x288 @ 8 MHz) and the most demanding row.
uwme_add_systemc_test(test_frame_grabber_420 SOURCES test_frame_grabber_rows.cpp LIBS ${UWME_FG_TEST_LIBS} TIMEOUT 120)
target_compile_definitions(test_frame_grabber_420 PRIVATE UWME_FG_WIDTH=420 UWME_FG_CLOCK_HZ=8.0e6)
uwme_add_systemc_test(test_frame_grabber_630 SOURCES test_frame_grabber_rows.cpp LIBS ${UWME_FG_TEST_LIBS} TIMEOUT 120)
target_compile_definitions(test_frame_grabber_630 PRIVATE UWME_FG_WIDTH=630 UWME_FG_CLOCK_HZ=12.0e6)
uwme_add_systemc_test(test_frame_grabber_faults SOURCES test_frame_grabber_faults.cpp LIBS ${UWME_FG_TEST_LIBS} TIMEOUT 120)
# The loosely-timed view: double buffering and the held-memory drop.
uwme_add_systemc_test(test_frame_grabber_lt SOURCES test_frame_grabber_lt.cpp
  LIBS uwme_tlm_frame_grabber uwme_tlm_frame_buffer TIMEOUT 60)
# Posted rows (the pixel side sleeps through each row, video_sample_signal.h) against one
# pixel per clock: the same memory traffic at the same edges and deltas.
uwme_add_systemc_test(test_frame_grabber_posted_rows SOURCES test_frame_grabber_posted_rows.cpp
  LIBS ${UWME_FG_TEST_LIBS} uwme_rtl_clock TIMEOUT 120)
