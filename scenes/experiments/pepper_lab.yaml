# The pepper paper's lab task (pepper-pruning-points-3d): find the pruning
# point of the lowest petiole of a potted sweet pepper. A handheld camera
# with the L515's geometry (640x480, 70 deg) starts about 0.4 m in front of
# the plant and moves up, left and right and back (the paper's "mix" path),
# aimed below the plant's centre, where the lowest leaves are.
#
# Sensors here are ideal (exact depth, perfect segmentation, true poses):
# this is the yardstick of the pipeline's pepper path itself. The
# acceptance figure is lowest_cut_identified_rate, the share of plants whose
# proposed lowest-petiole cut lies within 10 mm of the true one (issue 4:
# at least 0.9). scenes/experiments/pepper_l515.yaml runs the same with the
# L515's noise, the paper's segmentation quality and SLAM-like poses.
# `pipeline.preset=pepper_lowest` runs the paper's own stack instead: 17 of
# 20 (the lowest region is always on the lowest petiole, but in 3 plants it
# reaches far out along it; tests/eval/pepper_lowest_test.cc says why).
#
# Truth and pipeline share the deleafing rules: the lowest petiole only, as
# in the paper, cut a few mm off the stem surface.
name: pepper_lab
seed: 1
episodes: 20
plant:
  species: pepper
  pepper:
    preset: lab_potted
rules:
  deleafing:
    policy: lowest_k
    k: 1
scene:
  trellis: true          # draws the plant's pot with its soil
  neighbour_rows: 0
camera:
  preset: realsense_l515
  depth:
    model: ideal
segmentation:
  preset: perfect
pose:
  preset: "true"
trajectory:
  type: pepper_mix
  target: plant
  target_height: -0.15   # aim 15 cm below the plant's centre: the lower leaves
  start_position: 1
  distance: 0.40
  travel: 0.15
  speed: 0.05
  frame_rate: 2.0
pipeline:
  crop: pepper
