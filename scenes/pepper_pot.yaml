# A potted sweet pepper in the lab, scanned as in the pepper paper: an L515
# held by hand about 0.4 m from the plant, moved from one of three start
# positions up, left, right or all three ("mix"), back to the start, with
# ORB-SLAM-like reported poses and the paper's segmentation quality.
#
#   prunebench render scenes/pepper_pot.yaml --out DIR [--preview]
#   prunebench render scenes/pepper_pot.yaml --trajectory pepper_up trajectory.start_position=3 --out DIR
#
# The plant is a lab_potted sweet pepper (plants/pepper.h) in its pot with
# soil (drawn with scene.trellis); the truth cuts are every petiole's
# (rules.deleafing.policy: all), the lowest flagged.
name: pepper_pot
seed: 1
plant:
  species: pepper
  pepper:
    preset: lab_potted
scene:
  ground: true
  trellis: true          # the plant's pot, where the generator provides one
  neighbours_in_row: 0
camera:
  preset: realsense_l515
segmentation:
  preset: pepper_paper   # mIoU about 0.75
pose:
  preset: handheld_slam
trajectory:
  type: pepper_mix
  target: plant          # the plant's bounding-box centre
  target_height: 0.0
  start_position: 1
  start_spread_deg: 40.0
  distance: 0.40         # the paper's ~400 mm to the pruning points
  travel: 0.15           # each handheld leg (m)
  speed: 0.05            # m/s, a slow hand (ICP needs overlap between frames)
  frame_rate: 2.0        # about what 0.725 s per frame of processing keeps up with
  shake_m: 0.002
  shake_deg: 0.5
