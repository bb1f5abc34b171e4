# The grapevine paper's setting (VINUM, REFERENCE.md section 1): potted
# spur-pruned vines, a RealSense D405 on a 7-DoF arm scanning each pruning
# region with the 15 poses of its fig. 9 (diagonal right-up, yaw sweep,
# pitch down, yaw sweep back, pitch up, back to the start) at its normal
# working distance of 30 cm, poses from the arm's kinematics (encoder jitter
# plus a hand-eye calibration error).
# Segmentation: `moderate`. The paper reports no per-class IoU for its
# 5-class network, and vid2cuts_ddrnet (IoU 0.23-0.61) is a network trained
# on field video, far below what the paper's close-up model achieves on its
# own vines; `moderate` (IoU 0.55-0.85 on the woody classes) stands for a
# network tuned to the scene.
# The paper traced most wrong cuts to depth error at this range breaking the
# 7 mm thickness decision; the delta to the ideal-sensor reference shows how
# much of the pipeline's score the D405, the network and the arm cost.
# Registration is off here (the arm's kinematic poses as they are). With
# `pipeline.registration.method=pose_graph` (VINUM's ICP, fitness gate and
# pose graph, each region's scan on its own) the relative pose error falls
# from 1.46 to 0.42 mm, but the world-frame error does not (2.8 -> 3.1 mm):
# most of it is the hand-eye offset, which ICP between frames cannot see
# (issue 11's closing note has the numbers).
# The paper's own stack: `pipeline.preset=vinum` (README "The stacks under
# test"; pose-graph registration included) gives cut F1 0.342 here (0.933
# with ideal sensors) against our stack's 0.494 (1.000); its report.md puts
# VINUM's table 4 (frames captured, not matched, discarded, used, merged
# points per region) beside the paper's. The paper captured 61.6 images per
# region at 1 Hz while the arm moved; this scan takes one per pose (15):
# `trajectory.views_between=3` gives 57.
name: vinum_scan15_d405
seed: 1
episodes: 4
plant:
  species: grapevine
  grapevine:
    preset: vinum_potted
camera:
  preset: realsense_d405
segmentation:
  preset: moderate
pose:
  preset: arm
trajectory:
  type: vinum_scan15
  distance: 0.30
  frame_rate: 1.0
reference: ideal_sensors
# The paper's Kinova Gen3 7-DoF on a fixed base 45 cm in front of the potted
# vine, 70 cm up, facing it: the cuts' reachability (README "Arm reachability").
arm:
  model: gen3
  placement: fixed
  base: [0.0, 0.45, 0.70, -90.0]
