# A spur-pruned vine in its row, scanned as the grapevine paper's robot does:
# the target vine with a neighbour on each side, the trellis (wires, posts)
# and the ground; a RealSense D405 on the arm (arm-kinematics poses) runs the
# fig. 9 scan of 15 poses around every pruning region, one image a second.
#
#   prunebench render scenes/vine_row.yaml --out DIR [--preview]
#   prunebench render scenes/vine_row.yaml --trajectory row_sweep --camera realsense_d435 --out DIR
#
# Blocks (eval/render_command.h): name, seed, plant, rules, scene, camera,
# segmentation, pose, trajectory; each starts from its defaults, so this file
# states only what differs. Any key can be overridden: trajectory.target=region
# trajectory.target_id=2 scans one region only.
name: vine_row
seed: 1
plant:
  species: grapevine
  grapevine:
    preset: field_spur_cordon
scene:
  ground: true
  trellis: true
  neighbours_in_row: 1
camera:
  preset: realsense_d405
segmentation:
  preset: moderate
pose:
  preset: arm
trajectory:
  type: vinum_scan15
  target: regions
  distance: 0.35        # the paper works at 30-50 cm
  frame_rate: 1.0       # the paper's 1 Hz
  arc_deg: 60.0         # yaw sweep along the rows of fig. 9
  elevation_deg: 10.0
  elevation_sweep_deg: 30.0  # pitch between the top and the bottom row
  target_height: 0.08   # look a little above the spur base, at the canes' first nodes
