# Matcher RTL unit tests (one simulating test per executable; see tests/systemc).
uwme_add_systemc_test(test_matcher_sqrt
  SOURCES test_matcher_sqrt.cpp
  LIBS uwme_rtl_matcher
  TIMEOUT 60)
uwme_add_systemc_test(test_matcher_rtl
  SOURCES test_matcher_rtl.cpp
  LIBS uwme_rtl_matcher uwme_reference opencv_imgcodecs
  TIMEOUT 120)
uwme_add_systemc_test(test_matcher_speed
  SOURCES test_matcher_speed.cpp
  LIBS uwme_rtl_matcher uwme_reference opencv_imgcodecs
  TIMEOUT 60)
# Bulk steps (bulk_steps = true) against the matcher clocked on every edge, side by side:
# the same outputs at the same edges, on sc_clocks and on GatedClocks.
uwme_add_systemc_test(test_matcher_bulk
  SOURCES test_matcher_bulk.cpp
  LIBS uwme_rtl_matcher uwme_reference opencv_imgcodecs
  TIMEOUT 120)
# The loosely-timed view with a stand-in address generator: reference results, RTL cycles.
uwme_add_systemc_test(test_matcher_lt SOURCES test_matcher_lt.cpp LIBS uwme_tlm_matcher TIMEOUT 60)
