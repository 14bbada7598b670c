# Texture unit tests (one simulating test per executable; see tests/systemc): the RTL
# view against the reference model (values bit for bit, the closed-form clocks, the
# stage with its double-buffered fetch, fetch words) on opencv-doc's aero1.jpg and on a
# pattern at the widths' bounds.
uwme_add_systemc_test(test_texture_unit_rtl
  SOURCES test_texture_unit_rtl.cpp
  LIBS uwme_rtl_texture_unit uwme_rtl_frame_buffer uwme_reference opencv_imgcodecs
  TIMEOUT 120)
target_compile_definitions(test_texture_unit_rtl PRIVATE
  UWME_OPENCV_SAMPLES_DIR="/usr/share/doc/opencv-doc/examples/data")
# The loosely-timed view with three SdramLt memories: reference values, closed-form
# clocks, the stage's closed form as its time, the memories' annotated time.
uwme_add_systemc_test(test_texture_unit_lt
  SOURCES test_texture_unit_lt.cpp
  LIBS uwme_tlm_texture_unit uwme_tlm_frame_buffer uwme_reference opencv_imgcodecs
  TIMEOUT 60)
target_compile_definitions(test_texture_unit_lt PRIVATE
  UWME_OPENCV_SAMPLES_DIR="/usr/share/doc/opencv-doc/examples/data")
