# Tracing helpers (systemc_modules/common/tracing.h): windowed VCD, scope filter, generic
# tracer and GTKWave save file, checked by reading the files back; vcd2fst (Debian's
# gtkwave package) must accept the VCD.
uwme_add_systemc_test(test_tracing
  SOURCES test_tracing.cpp
  LIBS uwme_sc_tracing
  TIMEOUT 60)
