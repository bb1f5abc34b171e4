# The default experiment seen through realistic sensors: the same 3
# spur-pruned vines and region_arc scan, but a RealSense D405 (the grapevine
# paper's arm camera; stereo depth noise, holes and thin-cane dropout at its
# 848x480), a good but imperfect segmentation network (`moderate`) and
# reported poses from an arm (joint-encoder jitter plus a fixed hand-eye
# calibration error). The reference run repeats the episodes with ideal
# sensors of the same geometry, so the summary's "reference.delta" is what
# realistic sensing costs the default pipeline.
name: default_realistic
seed: 1
episodes: 3
plant:
  species: grapevine
camera:
  preset: realsense_d405
segmentation:
  preset: moderate
pose:
  preset: arm
trajectory:
  type: region_arc
  distance: 0.40
  views_per_region: 6
reference: ideal_sensors
# A UR5e on a platform that stops in front of each pruning region (the
# common field-robot arm): the cuts' reachability (README "Arm reachability").
arm:
  model: ur5e
  placement: per_region
