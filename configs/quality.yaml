# uwme-sim: the configuration docs/quality.md measures its best figures with. Only what
# differs from the thesis' design point (configs/default.yaml / the key table) is here;
# use it as `--config configs/quality.yaml`.
corner:
  p_bits: 48            # P at the full width of table 6.1: a saturating 34-bit P turns the
                        # strongest corners into plateaus that fill the N best (docs/quality.md)
host:
  predict_velocity: true  # an AUV keeps its velocity from frame to frame: the search window
                          # follows the motion instead of staying where the last frame was
  outlier:
    epsilon: 0.02       # texture rejection tuned for recall: the DLT's residual refinement
                        # (host.refine_px) removes what texture cannot tell apart
