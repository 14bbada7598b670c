# Tests of the bit-accurate reference model. Expected values come from independent
# sources only: OpenCV, the thesis' equations and tables, or brute force written in
# the tests from the SPEC's definitions (never from output of the code under test).
# Real images: opencv-doc's samples (UWME_OPENCV_SAMPLES_DIR).
set(UWME_REF_TEST_LIBS uwme_reference opencv_imgcodecs opencv_imgproc opencv_core)

uwme_add_gtest(test_ref_corner_detector
  SOURCES test_corner_detector.cpp
  LIBS ${UWME_REF_TEST_LIBS})

uwme_add_gtest(test_ref_isqrt
  SOURCES test_isqrt.cpp
  LIBS ${UWME_REF_TEST_LIBS})

# 16 shards of 2^28 radicands each, one ctest entry per shard (run them with ctest -j).
uwme_add_gtest(test_ref_isqrt_exhaustive
  SOURCES test_isqrt_exhaustive.cpp
  LIBS ${UWME_REF_TEST_LIBS}
  TIMEOUT 900
  LABELS long)

uwme_add_gtest(test_ref_mncc
  SOURCES test_mncc.cpp
  LIBS ${UWME_REF_TEST_LIBS})

uwme_add_gtest(test_ref_prefilter_prediction
  SOURCES test_prefilter.cpp test_prediction.cpp
  LIBS ${UWME_REF_TEST_LIBS})

uwme_add_gtest(test_ref_timing_widths
  SOURCES test_timing.cpp test_bit_widths.cpp test_loop_schedule.cpp
  LIBS ${UWME_REF_TEST_LIBS})

uwme_add_gtest(test_ref_criteria_harris
  SOURCES test_criteria.cpp test_harris.cpp
  LIBS ${UWME_REF_TEST_LIBS})

uwme_add_gtest(test_ref_accelerator
  SOURCES test_accelerator.cpp
  LIBS ${UWME_REF_TEST_LIBS})

# The resource model against thesis tables 6.11, 6.12, 6.14, 6.15 (numbers typed in).
uwme_add_gtest(test_resources
  SOURCES test_resources.cpp
  LIBS ${UWME_REF_TEST_LIBS})

uwme_add_gtest(test_timing_closure
  SOURCES test_timing_closure.cpp
  LIBS ${UWME_REF_TEST_LIBS})

# The board's texture unit against the host's floating-point texture rejection.
uwme_add_gtest(test_ref_texture_unit
  SOURCES test_texture_unit.cpp
  LIBS ${UWME_REF_TEST_LIBS} uwme_host)

# The software model's wide PPE (correlation windows 17…25, D beyond 64 bits).
uwme_add_gtest(test_ref_mncc_wide
  SOURCES test_mncc_wide.cpp
  LIBS ${UWME_REF_TEST_LIBS})
