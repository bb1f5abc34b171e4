# The pepper paper's own experiment (pepper-pruning-points-3d, sec. 4,
# fig. 10 and table 1): per plant a handheld L515-like camera at 3 start
# positions, each with 4 paths (up, left, right, and a mix of the three),
# always stopping back at its start, about 0.4 m from the plant; the
# paper's stack (pipeline.preset pepper_lowest: 2D pruning regions, a
# semantic cloud registered frame to frame by ICP, the lowest group of
# fused pruning-region points).
#
# Each of the 12 scans is a variant (`variants`), run on every episode's
# plant. report.md carries the paper's table 1 measure per start position
# (the average difference between the mix path's pruning point and the
# other three paths', the paper: 4.19, 6.15, 4.01 mm) next to what the
# paper could not measure: each path's distance to the true lowest-petiole
# cut. Sensors as in pepper_l515.yaml (ToF noise, the paper's segmentation
# quality, SLAM-like poses with drift, hand shake).
#
#   build/prunebench run scenes/experiments/pepper_paths.yaml
name: pepper_paths
seed: 1
episodes: 3
plant:
  species: pepper
  pepper:
    preset: lab_potted
rules:
  deleafing:
    policy: lowest_k
    k: 1
scene:
  trellis: true
  neighbour_rows: 0
camera:
  preset: realsense_l515
segmentation:
  preset: pepper_paper
pose:
  preset: handheld_slam
trajectory:
  type: pepper_mix
  target: plant
  target_height: -0.15
  start_position: 1
  distance: 0.40
  travel: 0.15
  speed: 0.05
  frame_rate: 2.0
  shake_m: 0.002
  shake_deg: 0.5
pipeline:
  preset: pepper_lowest
variants:
  - trajectory.start_position=1 trajectory.type=pepper_up
  - trajectory.start_position=1 trajectory.type=pepper_left
  - trajectory.start_position=1 trajectory.type=pepper_right
  - trajectory.start_position=1 trajectory.type=pepper_mix
  - trajectory.start_position=2 trajectory.type=pepper_up
  - trajectory.start_position=2 trajectory.type=pepper_left
  - trajectory.start_position=2 trajectory.type=pepper_right
  - trajectory.start_position=2 trajectory.type=pepper_mix
  - trajectory.start_position=3 trajectory.type=pepper_up
  - trajectory.start_position=3 trajectory.type=pepper_left
  - trajectory.start_position=3 trajectory.type=pepper_right
  - trajectory.start_position=3 trajectory.type=pepper_mix
