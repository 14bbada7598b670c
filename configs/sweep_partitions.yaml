# Where should texture rejection run? The partitions (partition.*) against the host's
# speed and the PCI width, at 25 frames/s and at every field (50 fields/s):
# docs/partitioning.md. Run with
#   build/uwme-sim sweep --config configs/sweep_partitions.yaml --out out/sweep_partitions --jobs 2
# and read sweep.csv's deadline_misses, sustained_fps and steady_state beside the
# resources (le, dsp, memory_bits, fits_device) and timing_closure. The reference model
# computes the loop's schedule as the TLM view does exactly (docs/timing.md). The host is
# the thesis' (configs/thesis.yaml): texture rejection is the task the partition moves.
input: ../stimuli/default
base: thesis.yaml
model: reference
sweep:
  - partition.texture: [host, board]
  - host.cpu_speedup: [15, 25, 40, 60]
  - pci.bytes_per_clock: [1, 4]
  - video.fields: [1, 2]
