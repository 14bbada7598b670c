# Whole-chip tests (systemc_modules/accelerator + testbench/chip_testbench). One simulating test per executable.
foreach(t test_chip_sequence test_chip_table613 test_chip_clocks test_chip_formats test_chip_overrun
    test_chip_watchdog)
  uwme_add_systemc_test(${t} SOURCES ${t}.cpp LIBS uwme_chip_testbench uwme_reference opencv_imgcodecs opencv_imgproc
    TIMEOUT 600)
endforeach()
