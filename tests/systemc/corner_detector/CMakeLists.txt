# RTL corner detector: one simulating test per executable (several DUTs side by side).
set(UWME_CD_TEST_LIBS uwme_rtl_corner_detector uwme_reference opencv_imgcodecs opencv_imgproc opencv_core)

# Corner lists of consecutive fields = uwme::detect_corners, 10 configurations; and
# latency (eq. 6.13) measured for W = 420 and W = 210 side by side, internal taps
# (Prewitt, sums, P, NMS) = uwme::compute_cornerness_maps at every pixel. Each built
# once per P format (corner.p_format): saturate, and float (the _float executables).
foreach(test fields latency)
  uwme_add_systemc_test(test_rtl_corner_detector_${test}
    SOURCES test_rtl_corner_detector_${test}.cpp
    LIBS ${UWME_CD_TEST_LIBS}
    TIMEOUT 120)
  uwme_add_systemc_test(test_rtl_corner_detector_${test}_float
    SOURCES test_rtl_corner_detector_${test}.cpp
    LIBS ${UWME_CD_TEST_LIBS}
    TIMEOUT 120)
  target_compile_definitions(test_rtl_corner_detector_${test}_float PRIVATE UWME_CD_P_FORMAT_FLOAT=1)
endforeach()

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
