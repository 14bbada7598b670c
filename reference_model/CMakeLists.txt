# The bit-accurate reference model of the accelerator: plain C++ (no SystemC), the
# scoreboard every other view is checked against.
add_library(uwme_reference
  accelerator.cpp
  corner_detector.cpp
  criteria.cpp
  harris.cpp
  isqrt.cpp
  mncc.cpp
  prediction.cpp
  prefilter.cpp
  resources.cpp
  timing.cpp
  timing_closure.cpp
  loop_schedule.cpp
  drop_reason.cpp
  texture_unit.cpp)
target_include_directories(uwme_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uwme_reference PUBLIC opencv_core opencv_imgproc PRIVATE fmt::fmt)
# The kernels never read errno or floating-point exception flags; without them the
# compiler may vectorise the square roots and selects of the PPE screen. (No
# reassociation: results stay exactly those of the source.)
target_compile_options(uwme_reference PRIVATE -fno-math-errno -fno-trapping-math)
