# The pepper paper's lab setting with its sensors: potted sweet peppers, a
# handheld RealSense L515-like camera (ToF range noise, flying pixels,
# 640x480) about 0.4 m away on the paper's "mix" path with hand shake, the
# paper's segmentation quality (pepper_paper: mIoU about 0.75) and poses
# from a SLAM-like odometry (handheld_slam: drift and jitter). The task is
# the paper's: the lowest petiole's pruning point.
#
# Registration is off here (pipeline.registration.method: none, the
# reported poses as they are), which is why the lowest petiole is found in
# 0 of 10 episodes: the SLAM drift smears the fused cloud by ~17 mm. With
# `pipeline.registration.method=frame_to_frame` (the paper's ICP refinement)
# it is found in 7 of 10, with `pose_graph` in 8 of 10 (issue 11). The
# paper's own stack (`pipeline.preset=pepper_lowest`, frame_to_frame ICP)
# finds it in 6 of 10 (8 of 10 with ideal sensors).
#
# `reference: ideal_sensors` runs the same episodes again with ideal
# sensors (that is scenes/experiments/pepper_lab.yaml), and the summary
# reports how far each metric falls from there.
name: pepper_l515
seed: 1
episodes: 10
reference: ideal_sensors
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
  crop: pepper
