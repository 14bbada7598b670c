# Address generator RTL tests (one simulating test per executable; see tests/systemc).
# The same bench twice: without prediction and with a prediction homography.
uwme_add_systemc_test(test_address_generator_frame
  SOURCES test_address_generator_frame.cpp
  LIBS uwme_rtl_address_generator uwme_rtl_matcher uwme_rtl_frame_buffer uwme_reference opencv_imgcodecs
  TIMEOUT 120)
target_compile_definitions(test_address_generator_frame PRIVATE UWME_AG_PREDICTION=0)
uwme_add_systemc_test(test_address_generator_prediction
  SOURCES test_address_generator_frame.cpp
  LIBS uwme_rtl_address_generator uwme_rtl_matcher uwme_rtl_frame_buffer uwme_reference opencv_imgcodecs
  TIMEOUT 120)
target_compile_definitions(test_address_generator_prediction PRIVATE UWME_AG_PREDICTION=1)
# The loosely-timed view: prediction registers, search centres, window words.
uwme_add_systemc_test(test_address_generator_lt SOURCES test_address_generator_lt.cpp
  LIBS uwme_tlm_address_generator uwme_tlm_frame_buffer TIMEOUT 60)
