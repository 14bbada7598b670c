# uwme-sim: the thesis as published — its design point (table 6.15) and its host (texture
# rejection, one DLT, the mosaic controller of 4.2.2). Every thesis table the project
# reproduces (resources, timing, the experiments) holds with this file, and the tests
# that check them run with it: `--config configs/thesis.yaml`. Where the default
# configuration departs from the thesis (docs/quality.md, "What changed the figures"),
# this file sets the thesis' choice back; the rest it states explicitly.
video:
  width: 420              # table 6.7: 420×288 active pixels per field at 8 MHz
  height: 288
  pixel_clock_mhz: 8
  fields: 1               # one field per PAL frame, 25 images/s
corner:
  lambda: 1000            # λt of eq. 6.3
  n_points: 100           # N of the SPE array (table 6.12)
  p_bits: 34              # table 6.2 / 6.12: the P register, saturating
  p_format: saturate
match:
  corr_window: 15         # table 6.13's design point: 15×15 in 29×29
  search_window: 29
  array: yang             # the thesis' linear systolic array (eq. 6.14)
  arrays: 1
  clock_mhz: 15           # fc of table 6.13
memory:
  clock_mhz: 133.333333   # the SDRAM's clock (thesis 6.2.6)
pci:
  clock_mhz: 33           # §6.3.4: 32-bit PCI at 33 MHz, one byte per clock as estimated
  bytes_per_clock: 1
partition:
  texture: host           # the thesis' split: texture rejection on the host
host:
  window_margin: -1       # no window check: every pair goes to texture rejection
  outlier:
    enabled: true         # texture rejection (4.4): L5S5, abs_mean, m = 25, s = 2, w = 7, ε = 0.1
    operator: L5S5
    statistic: abs_mean
    neighbourhood: 25
    subsample: 2
    energy_window: 7
    epsilon: 0.1
    combine: none
  homography: dlt         # one normalised DLT on the texture-kept pairs (eq. 4.5) ...
  motion_model: homography  # ... of the 8-unknown homography (eq. 4.4) ...
  refine_px: 0            # ... without the residual refinement
  subpixel: false         # ... on the integer match positions
  predict: true           # eq. 4.3: the search window at rHc(k−1)·c
  predict_velocity: false
  reference: mosaic       # 4.2.2: the reference cut from the mosaic ...
  overlap_threshold: 0.4  # ... when the overlap falls below 40 % of the image
  renew_kept_fraction: 0  # the overlap rule alone
  mosaic_blend: first     # eq. 4.1: use first
  reanchor: false         # the chain alone: no anchors, no re-acquisition
  max_scale_step: 0       # every estimate from enough pairs is used
