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
    enabled: false      # texture rejection also removes right pairs whose texture changed
                        # (turbidity, lighting): with a consensus below it is not needed
  homography: ransac    # the majority of the pairs decides (the thesis' 2005 host could not
                        # afford it, table 6.9; ours can) ...
  refine_sigma: 0       # ... and every pair is judged against it at the accuracy asked for
                        # (host.refine_px = 2 px = quality.tolerance_px)
  overlap_threshold: 0.9  # a new reference while 90 % still overlap: the seabed is not a plane,
                          # and over a long baseline the corners' best homography drifts from
                          # the camera's motion (docs/quality.md, Sparus II)
  mosaic_blend: last    # references cut from the mosaic show the seabed as last seen: at the
                        # current scale, not at frame 0's
