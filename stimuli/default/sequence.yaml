# Synthetic underwater sequence made by uwme-vp's stimuli generator (docs/stimuli.md).
# Regenerate it with the same parameters, e.g.
#   uwme-sim stimuli --out DIR --frames 30 --seed 1 --scene mixed
# (other parameters than frames/seed/scene must be given as listed here).
generator: uwme_stimuli
generator_version: 1
scene: "mixed"
width: 420
height: 288
frames: 30
seed: 1
blur_sigma: 0.6
scattering: 0.2
light_strength: 0.5
caustics: 0.12
contrast: 0.85
noise_sigma: 2
moving_objects: 2
speed_px: 4
yaw_deg_per_frame: 0.25
scale_rate: 0.002
path_bend_deg: 20
tilt_deg: 0.3
focal_px: 0
trajectory: "meander"
files:
  frames: "frame_%04d.png"
  objects: "objects/objects_%04d.png"
  ground_truth: "gt.csv"
ground_truth_convention: >-
  gt.csv row k holds H_k row-major (h11..h33, h33 = 1): it maps pixel coordinates of
  frame k to frame 0; pixels, x right, y down, (0,0) the centre of the top-left pixel.
