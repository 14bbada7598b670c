# uwme-sim default configuration: the thesis' design point (table 6.15) for the hardware,
# with the P register in float format and the host chosen from measurements on real and
# generated footage (docs/quality.md); configs/thesis.yaml is the thesis as published.
# Every key is listed in docs/config.md; `--set key=value` overrides any of them.
sim:
  model: rtl            # reference | rtl | tlm
  frames: 0             # 0 = every frame of the input
  quantum_us: 10        # TLM: quantum keeper's global quantum

video:                  # one PAL field per frame (thesis 6.3.2, table 6.7)
  width: 420
  height: 288
  pixel_clock_mhz: 8
  fps: 25
  fields: 1             # fields processed per frame: 1 = field 1 only (25 images/s, 40 ms);
                        # 2 = every field (50 fields/s, 20 ms period)
  lines_per_frame: 625  # two fields; line period 1 / (fps · lines) = 64 µs
  active_lines: 288     # a field's active window
  resize: false

corner:                 # modified Tomasi–Kanade detector and SPE array (6.2.1)
  n_points: 100
  lambda: 1000
  p_bits: 34
  p_format: float       # saturate (the thesis) | float: leading-one exponent + mantissa in p_bits,
                        # no plateau of saturated corners (docs/quality.md)
  spe: full             # full | time_shared

match:                  # MNCC on a linear PE array (6.2.2–6.2.5)
  corr_window: 15
  search_window: 29
  array: yang           # yang | ab1 | as1 (fig. 6.6/6.7, table 5.2)
  arrays: 1             # K PE arrays on different points in parallel
  clock_mhz: 15
  min_score: 0.5
  prefilter: false

pci:
  clock_mhz: 33
  bytes_per_clock: 1
  burst_bytes: 256

memory:                 # PC133 SDR SDRAM frame/reference memories (6.2.6), in memory clocks
  clock_mhz: 133.333333
  cas_latency: 3
  t_rcd: 3
  t_rp: 3
  t_ras: 6
  t_rrd: 2
  t_wr: 2
  t_rfc: 9
  t_refi: 1041
  refresh: true
  burst: 8

testbench:              # RTL testbench: video-timing fault injection; RTL and TLM: the watchdog
  fault: none           # none | missing_hsync | short_line | vsync_glitch | extra_line
  fault_frame: 0
  watchdog_frames: 8    # no frame finishing for this many frame periods = a hang (error naming the block)

trace:                  # with --vcd: which frames and blocks are recorded
  start_frame: 0
  frames: 1
  window: frame         # frame: until the last frame's pairs and image are up | periods: trace.frames periods
  format: vcd           # vcd | fst: converted after the run by vcd2fst (gtkwave package), smaller
  scopes: "*"

partition:              # which tasks of the loop run on the board (docs/partitioning.md)
  texture: host         # host | board: texture rejection on the board's texture unit

host:
  window_margin: 2      # px; pairs predicted outside the reference's window area are dropped
  outlier:              # Laws texture rejection (4.4, table 4.3)
    enabled: false      # texture rejection also removes right pairs whose texture changed
                        # (turbidity, light); the consensus below judges by geometry
    operator: L5S5
    statistic: abs_mean
    neighbourhood: 25
    subsample: 2
    energy_window: 7
    epsilon: 0.1
    combine: none       # none | sum | min
    operator2: E3E3
    statistic2: abs_mean
  homography: ransac    # dlt (the thesis) | ransac | lmeds: the majority of the pairs decides
  motion_model: affine  # homography (the thesis, eq. 4.4) | affine: no perspective drift over long runs
  ransac_threshold: 2
  refine_px: 2          # keep residuals within max(2 px, refine_sigma robust sigma), fit again (0: off)
  refine_sigma: 0       # after a consensus start the gate is the 2-px accuracy alone
  subpixel: true        # estimate from sub-pixel match positions (the thesis: the integer ones)
  min_pairs: 4
  max_scale_step: 1.1   # an estimate that changes the scale by more than 10 % in a frame is wrong
  predict: true
  predict_velocity: true    # constant velocity: the search window follows the motion (eq. 4.3: false)
  keep_reference: true  # a kept reference stays on the board: only the prediction goes down
  decision_lag: 0       # 1: frame k+1's command decided from frame k-1, sent before the host works on k
  cpu_speedup: 60       # host CPU model: × the thesis' K7-1300 (table 6.9): 10.2 ms per frame
  reference: mosaic     # mosaic (the thesis: cut from the mosaic) | keyframe | previous
  mosaic_blend: last    # first (the thesis: "use first") | last (each frame overwrites its footprint)
  overlap_threshold: 0.9  # a new reference while 90 % still overlap (the thesis: 0.4): short baselines
  renew_kept_fraction: 0.5  # also a new reference when fewer than this fraction of N pairs are kept
  reanchor: true        # anchors: loop closure where the path comes back, recovery after a lost frame
  reanchor_gap: 100     # frames: an anchor this old closes a loop
  reanchor_interval: 25 # frames from one loop closure to the next try
  anchor_overlap: 0.5   # an anchor covers a view at 50 % overlap
  reacquire_search: 32  # px: the host's own search around the believed pose
  reacquire_min_score: 0.6

eval:                   # uwme-sim eval (docs/experiments.md)
  windows: config       # config: the match.* windows | n/q list, e.g. 15/29,25/61 (one folder each)

quality:                # against gt.csv beside the input frames, or SIFT + RANSAC (docs/quality.md)
  tolerance_px: 2
  sift: false
