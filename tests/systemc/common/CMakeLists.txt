# Tracing helpers (systemc_modules/common/tracing.h): windowed VCD, scope filter, generic
# tracer and GTKWave save file, checked by reading the files back; vcd2fst (Debian's
# gtkwave package) must accept the VCD.
uwme_add_systemc_test(test_tracing
  SOURCES test_tracing.cpp
  LIBS uwme_sc_tracing
  TIMEOUT 60)

# The pixel line with posted rows (video_sample_signal.h) read beside a plain signal
# written on every edge: clocked, between edges, after the writes, and edges read back.
uwme_add_systemc_test(test_video_sample_signal
  SOURCES test_video_sample_signal.cpp
  LIBS uwme_rtl_video_line
  TIMEOUT 60)
