# A potted sweet pepper in the lab, scanned as in the pepper paper: an L515
# held by hand about 0.4 m from the plant, moved from one of three start
# positions up, left, right or all three ("mix"), back to the start, with
# ORB-SLAM-like reported poses and the paper's segmentation quality.
#
#   prunebench render scenes/pepper_pot.yaml --out DIR [--preview]
#   prunebench render scenes/pepper_pot.yaml --trajectory pepper_up trajectory.start_position=3 --out DIR
#
# NOTE: the sweet pepper generator does not exist yet (issue 4). Until it
# does, `plant.species: pepper` is rejected (exit 2). The `pepper:` block
# follows issue 4's plan (presets lab_potted and greenhouse, chosen with
# `preset`); when the generator lands, check that PlantSpec names its block
# `pepper` and that the pot comes with the plant (scene.trellis draws it).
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
