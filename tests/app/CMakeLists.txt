# The program: configuration table and YAML, and the real uwme-sim executable run as a
# user runs it (exit status, one-line errors, output files, end-to-end accuracy).
uwme_add_gtest(test_config SOURCES test_config.cpp LIBS uwme_app)
# The CSV quoting of frames.csv and sweep.csv (app/outputs.h).
uwme_add_gtest(test_outputs SOURCES test_outputs.cpp LIBS uwme_app)
# RunSession: the reference comparison against cv::norm.
uwme_add_gtest(test_session SOURCES test_session.cpp LIBS uwme_app)

uwme_add_gtest(test_cli SOURCES test_cli.cpp cli_runner.cpp LIBS uwme_app uwme_stimuli uwme_host opencv_videoio TIMEOUT 600 LABELS program)
target_compile_definitions(test_cli PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
add_dependencies(test_cli uwme-sim)

# The frame schedule: schedule.csv, the Gantt chart's pixels, `uwme-sim schedule`.
uwme_add_gtest(test_schedule SOURCES test_schedule.cpp cli_runner.cpp LIBS uwme_app LABELS program)
target_compile_definitions(test_schedule PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
add_dependencies(test_schedule uwme-sim)

# The long run's latency and slack: frames.csv read by name, the picture's pixels against
# its layout, `uwme-sim schedule --realtime`.
uwme_add_gtest(test_realtime_plot SOURCES test_realtime_plot.cpp cli_runner.cpp LIBS uwme_app LABELS program)
target_compile_definitions(test_realtime_plot PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
add_dependencies(test_realtime_plot uwme-sim)

# Real-time verdicts against the simulated schedule, in every view the build has; the
# 1000-frame run is the `long` twin.
uwme_add_gtest(test_cli_realtime SOURCES test_cli_realtime.cpp realtime_checks.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 900 LABELS program)
uwme_add_gtest(test_cli_realtime_long SOURCES test_cli_realtime_long.cpp realtime_checks.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 1800 LABELS long)
foreach(t test_cli_realtime test_cli_realtime_long)
  target_compile_definitions(${t} PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
  if(UWME_WITH_SYSTEMC)
    target_compile_definitions(${t} PRIVATE UWME_TEST_WITH_SYSTEMC)
  endif()
  add_dependencies(${t} uwme-sim)
endforeach()

# The 1000-frame long runs of docs/quality.md (TLM, the default configuration): frames
# kept, drift, re-anchoring, recomputed from the outputs. The generated sequences are
# kept in the build tree between runs.
if(UWME_WITH_SYSTEMC)
  uwme_add_gtest(test_cli_long_runs SOURCES test_cli_long_runs.cpp cli_runner.cpp LIBS uwme_app uwme_stimuli opencv_imgcodecs
                 TIMEOUT 1800 LABELS long)
  target_compile_definitions(test_cli_long_runs PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>"
    UWME_LONG_RUNS_CACHE="${CMAKE_CURRENT_BINARY_DIR}/long_runs_inputs")
  add_dependencies(test_cli_long_runs uwme-sim)
endif()

# `uwme-sim run --model rtl` (needs the SystemC views in the program).
if(UWME_WITH_SYSTEMC)
  uwme_add_gtest(test_cli_rtl SOURCES test_cli_rtl.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 600 LABELS program)
  target_compile_definitions(test_cli_rtl PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
  add_dependencies(test_cli_rtl uwme-sim)
endif()

# Video-timing faults through `uwme-sim run --model rtl` (testbench.fault).
if(UWME_WITH_SYSTEMC)
  uwme_add_gtest(test_cli_faults SOURCES test_cli_faults.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 600 LABELS program)
  target_compile_definitions(test_cli_faults PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
  add_dependencies(test_cli_faults uwme-sim)
endif()

# `uwme-sim run --model tlm` against --model rtl (both need the SystemC views).
if(UWME_WITH_SYSTEMC)
  uwme_add_gtest(test_cli_tlm SOURCES test_cli_tlm.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 900 LABELS program)
  target_compile_definitions(test_cli_tlm PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
  add_dependencies(test_cli_tlm uwme-sim)
endif()

# partition.texture = board in the three views: the same pairs and frames.
if(UWME_WITH_SYSTEMC)
  uwme_add_gtest(test_cli_partition_views SOURCES test_cli_partition_views.cpp cli_runner.cpp LIBS uwme_app
                 TIMEOUT 900 LABELS program)
  target_compile_definitions(test_cli_partition_views PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
  add_dependencies(test_cli_partition_views uwme-sim)
endif()

# video.fields = 2 (every field an image, 20 ms period) in every view the build has: the
# camera's field timing, the views' agreement, the drops of a design that falls behind.
uwme_add_gtest(test_cli_fields SOURCES test_cli_fields.cpp realtime_checks.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 900 LABELS program)
target_compile_definitions(test_cli_fields PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
if(UWME_WITH_SYSTEMC)
  target_compile_definitions(test_cli_fields PRIVATE UWME_TEST_WITH_SYSTEMC)
endif()
add_dependencies(test_cli_fields uwme-sim)

# partition.texture = board (the reference model's board): decisions, clocks, costs.
uwme_add_gtest(test_cli_partition SOURCES test_cli_partition.cpp realtime_checks.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 300 LABELS program)
target_compile_definitions(test_cli_partition PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
add_dependencies(test_cli_partition uwme-sim)

# `uwme-sim sweep` (reference model points: no SystemC needed).
uwme_add_gtest(test_sweep SOURCES test_sweep.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 300 LABELS program)
target_compile_definitions(test_sweep PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
add_dependencies(test_sweep uwme-sim)

# Bad input, bad configuration and interruption, for every model the build has: exit
# status 2 with one line naming the culprit, 130/143 with complete outputs, sweep resume.
uwme_add_gtest(test_cli_errors SOURCES test_cli_errors.cpp cli_runner.cpp LIBS uwme_app uwme_stimuli TIMEOUT 900 LABELS program)
target_compile_definitions(test_cli_errors PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
if(UWME_WITH_SYSTEMC)
  target_compile_definitions(test_cli_errors PRIVATE UWME_TEST_WITH_SYSTEMC=1)
endif()
add_dependencies(test_cli_errors uwme-sim)

# Every result belongs to its run: a re-used output folder, natural frame order and each
# frame's file, the summary line, options refused by every model that cannot honour them.
uwme_add_gtest(test_cli_results SOURCES test_cli_results.cpp cli_runner.cpp LIBS uwme_app opencv_videoio TIMEOUT 600 LABELS program)
target_compile_definitions(test_cli_results PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
if(UWME_WITH_SYSTEMC)
  target_compile_definitions(test_cli_results PRIVATE UWME_TEST_WITH_SYSTEMC=1)
endif()
add_dependencies(test_cli_results uwme-sim)

# `uwme-sim sweep --emit slurm` submitted to a real Slurm controller (the job array, then
# --merge, against the same sweep run locally). Skipped (exit 77) when no controller
# answers: scripts/slurm_local.sh start runs a single-node one; scripts/test.sh does.
add_test(NAME test_sweep_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_slurm.sh $<TARGET_FILE:uwme-sim>
          ${CMAKE_CURRENT_BINARY_DIR}/test_sweep_slurm ${PROJECT_SOURCE_DIR})
set_tests_properties(test_sweep_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "program;slurm")

# `uwme-sim eval`: the thesis' chapter-4 experiments, recomputed with OpenCV directly.
uwme_add_gtest(test_eval SOURCES test_eval.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 300 LABELS program)
target_compile_definitions(test_eval PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
add_dependencies(test_eval uwme-sim)

# The short whole-chip run through the real executable, in every view the build has: a
# few frames of the shipped sequence, pairs.csv of RTL and TLM equal to the reference
# model's (CI runs it under the sanitizers, label smoke).
add_test(NAME smoke_three_views
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke_three_views.sh $<TARGET_FILE:uwme-sim>
          ${CMAKE_CURRENT_BINARY_DIR}/smoke_three_views ${PROJECT_SOURCE_DIR} $<BOOL:${UWME_WITH_SYSTEMC}>)
set_tests_properties(smoke_three_views PROPERTIES TIMEOUT 600 LABELS "program;smoke")
uwme_register_quick_target(uwme-sim smoke)

# README.md's "A five-minute tour" run as printed: its ```sh blocks, extracted from the
# README, from the root of a scratch tree whose build/ is this build (scripts/demo.sh
# replaced by the demo's own uwme-sim command); any non-zero exit fails.
add_test(NAME readme_tour
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_tour.sh $<TARGET_FILE_DIR:uwme-sim>
          ${CMAKE_CURRENT_BINARY_DIR}/readme_tour ${PROJECT_SOURCE_DIR} $<BOOL:${UWME_WITH_SYSTEMC}>)
set_tests_properties(readme_tour PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS program)

# No file of the repository cites a document outside it (the starting brief, its list of
# examples, the tracker's numbers): the design is docs/design.md, the contract
# docs/outputs.md. Needs no build.
add_test(NAME no_outside_citations
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_outside_citations.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(no_outside_citations PROPERTIES TIMEOUT 60 LABELS unit)

# scripts/bench.sh --baseline's comparison of two builds' outputs, with fake builds (nothing
# timed, no build needed): wall-clock fields ignored, a differing file named and failing.
add_test(NAME bench_baseline_script
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_baseline.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/bench_baseline_script)
set_tests_properties(bench_baseline_script PROPERTIES TIMEOUT 120 LABELS unit)

# docs/images/architecture.svg is what Graphviz makes of docs/architecture.dot now (a .dot
# edited without rendering it again fails). Needs no build. The .dot against the model:
# test_architecture_rtl and test_architecture_tlm (tests/systemc/architecture).
add_test(NAME test_architecture_svg
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/render_architecture.sh --check)
set_tests_properties(test_architecture_svg PROPERTIES TIMEOUT 60 LABELS unit)

# No function in systemc_modules/ longer than 80 lines (universal-ctags; skipped without
# it). Needs no build.
add_test(NAME function_length
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/function_length.sh ${PROJECT_SOURCE_DIR} 80)
set_tests_properties(function_length PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS unit)

# docs/schedule.md's example rows and the figures of docs/schedule.md, timing.md and tlm.md
# that come from runs, checked against TLM and RTL runs of the shipped sequence.
add_test(NAME docs_figures
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_figures.sh $<TARGET_FILE:uwme-sim>
          ${CMAKE_CURRENT_BINARY_DIR}/docs_figures ${PROJECT_SOURCE_DIR} $<BOOL:${UWME_WITH_SYSTEMC}>)
set_tests_properties(docs_figures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS program)

# The frame decoder process: decodes as cv::imread does here; every way a decoder can
# fail (abort, crash, exit, hang, garbage) is an error, not the end of the program. The
# fake helper misbehaves on request.
add_executable(fake_frame_decoder fake_frame_decoder.cpp)
target_link_libraries(fake_frame_decoder PRIVATE uwme_frame_decoder_server)
uwme_add_gtest(test_frame_decoder SOURCES test_frame_decoder.cpp cli_runner.cpp LIBS uwme_app opencv_videoio)
target_compile_definitions(test_frame_decoder PRIVATE UWME_FAKE_FRAME_DECODER="$<TARGET_FILE:fake_frame_decoder>"
  UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")  # cli_runner.cpp is here for fresh_dir
add_dependencies(test_frame_decoder fake_frame_decoder)

# PNG written and read with libpng (app/png_io.h) against OpenCV's cv::imwrite and
# cv::imread on a battery of images made here, the opencv-doc pictures and the fuzz
# corpus, and the frame decoder's answers against cv::imread.
uwme_add_gtest(test_png_io SOURCES test_png_io.cpp LIBS uwme_png uwme_frame_decoding opencv_imgproc PNG::PNG)
target_compile_definitions(test_png_io PRIVATE UWME_FRAME_DECODER="$<TARGET_FILE:uwme-frame-decoder>")
add_dependencies(test_png_io uwme-frame-decoder)

# `uwme-sim thesis`: the thesis' chapters 5–6 regenerated from the model (docs/thesis.md is
# the generated page; every difference explained; table 6.13 at 66 ns; eq. 6.8's factors).
uwme_add_gtest(test_thesis SOURCES test_thesis.cpp cli_runner.cpp LIBS uwme_app TIMEOUT 900 LABELS program)
target_compile_definitions(test_thesis PRIVATE UWME_SIM_EXE="$<TARGET_FILE:uwme-sim>")
if(UWME_WITH_SYSTEMC)
  target_compile_definitions(test_thesis PRIVATE UWME_TEST_WITH_SYSTEMC=1)
endif()
add_dependencies(test_thesis uwme-sim)

# These tests write their images and take their expected pixels with OpenCV's own codecs
# (the independent side); uwme_app no longer links them.
get_property(uwme_app_test_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(t ${uwme_app_test_targets})
  get_target_property(kind ${t} TYPE)
  if(kind STREQUAL "EXECUTABLE")
    target_link_libraries(${t} PRIVATE opencv_imgcodecs)
  endif()
endforeach()
