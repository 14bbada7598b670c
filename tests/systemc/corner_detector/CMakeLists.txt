# RTL corner detector: one simulating test per executable (several DUTs side by side).
set(UWME_CD_TEST_LIBS uwme_rtl_corner_detector uwme_reference opencv_imgcodecs opencv_imgproc opencv_core)

# Corner lists of consecutive fields = uwme::detect_corners, 7 configurations.
uwme_add_systemc_test(test_rtl_corner_detector_fields
  SOURCES test_rtl_corner_detector_fields.cpp
  LIBS ${UWME_CD_TEST_LIBS}
  TIMEOUT 120)

# Latency (eq. 6.13) measured for W = 420 and W = 210 side by side; internal taps
# (Prewitt, sums, P, NMS) = uwme::compute_cornerness_maps at every pixel.
uwme_add_systemc_test(test_rtl_corner_detector_latency
  SOURCES test_rtl_corner_detector_latency.cpp
  LIBS ${UWME_CD_TEST_LIBS}
  TIMEOUT 120)

# Field protocol: a vsync during the drain / read-out is reported and drops that field.
uwme_add_systemc_test(test_rtl_corner_detector_protocol
  SOURCES test_rtl_corner_detector_protocol.cpp
  LIBS ${UWME_CD_TEST_LIBS}
  TIMEOUT 60)

# Sleeping (sleep_when_idle = true) against the detector clocked on every pixel clock,
# side by side: the same outputs at the same edges, the same counters and reports; on
# the harness' source and on the chip's PAL source with gated pixel clocks.
uwme_add_systemc_test(test_rtl_corner_detector_sleep
  SOURCES test_rtl_corner_detector_sleep.cpp
  LIBS ${UWME_CD_TEST_LIBS} uwme_testbench
  TIMEOUT 120)

# Video-timing faults from the PAL source: one status word per broken field, the other
# fields' lists unchanged.
uwme_add_systemc_test(test_rtl_corner_detector_faults
  SOURCES test_rtl_corner_detector_faults.cpp
  LIBS ${UWME_CD_TEST_LIBS} uwme_testbench
  TIMEOUT 120)

# The loosely-timed view: the reference list at the field's last line, the RTL's cycles.
uwme_add_systemc_test(test_corner_detector_lt SOURCES test_corner_detector_lt.cpp
  LIBS uwme_tlm_corner_detector TIMEOUT 60)
