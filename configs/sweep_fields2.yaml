# Which configurations keep up with every PAL field (video.fields = 2: 50 fields/s, a
# 20 ms period)? docs/timing.md, "Every field". Run with
#   build/uwme-sim sweep --config configs/sweep_fields2.yaml --out out/sweep_fields2 --jobs 2
# and read sweep.csv's dropped, deadline_misses, sustained_fps, steady_state beside
# timing_closure and the resources (le, dsp, memory_bits, fits_device).
input: ../stimuli/default
base: thesis.yaml      # the thesis' loop (its host's table 6.9 times)
model: tlm
set: {video.fields: 2}
sweep:
  - pci.bytes_per_clock: [1, 4]
  - match.arrays: [1, 2]
  - corner.n_points: [20, 40, 80]
  - match.clock_mhz: [15, 19, 25]
