# Whole-chip tests (systemc_modules/accelerator + testbench/chip_testbench). One simulating test per executable.
# test_chip_sequence (4 frames of the default sequence against the reference model) is
# the short one CI's sanitizer run takes (label smoke).
foreach(t test_chip_sequence test_chip_table613 test_chip_clocks test_chip_formats test_chip_overrun
    test_chip_kept_reference test_chip_video_rows
    test_chip_watchdog test_chip_texture)
  if(t STREQUAL test_chip_sequence)
    set(labels chip smoke)
  else()
    set(labels chip)
  endif()
  uwme_add_systemc_test(${t} SOURCES ${t}.cpp LIBS uwme_chip_testbench uwme_reference uwme_stimuli opencv_imgcodecs opencv_imgproc
    TIMEOUT 600 LABELS ${labels})
endforeach()

# The memory switch on its own: lines follow the selection in the delta of the change.
uwme_add_systemc_test(test_memory_switch SOURCES test_memory_switch.cpp LIBS uwme_rtl_accelerator TIMEOUT 60)
