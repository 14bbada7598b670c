# uwme-sim default configuration: the thesis' design point (table 6.15).
# Every key is listed in docs/config.md; `--set key=value` overrides any of them.
sim:
  model: rtl            # reference | rtl | tlm
  frames: 0             # 0 = every frame of the input

video:                  # one PAL field per frame (thesis 6.3.2, table 6.7)
  width: 420
  height: 288
  pixel_clock_mhz: 8
  fps: 25
  resize: false

corner:                 # modified Tomasi–Kanade detector and SPE array (6.2.1)
  n_points: 100
  lambda: 1000
  p_bits: 34
  spe: full             # full | time_shared

match:                  # MNCC on the Yang linear PE array (6.2.2–6.2.5)
  corr_window: 15
  search_window: 29
  clock_mhz: 15
  min_score: 0.5
  prefilter: false

pci:
  clock_mhz: 33
  bytes_per_clock: 1

host:
  outlier:              # Laws texture rejection (4.4, table 4.3)
    enabled: true
    operator: L5S5
    statistic: abs_mean
    neighbourhood: 25
    subsample: 2
    energy_window: 7
    epsilon: 0.1
    combine: none       # none | sum | min
    operator2: E3E3
    statistic2: abs_mean
  homography: dlt       # dlt | ransac | lmeds
  ransac_threshold: 2
  min_pairs: 4
  predict: true
  reference: mosaic     # mosaic | keyframe | previous
  overlap_threshold: 0.4
