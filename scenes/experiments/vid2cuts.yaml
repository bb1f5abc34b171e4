# The Vid2Cuts setting (REFERENCE.md section 1, vid2cuts-grapevine-ar):
# cane-pruned field vines filmed by hand along a zigzag (its fig. 4),
# segmented by a network as good as its DDRNet (table 2 IoU: one-year wood
# 0.48, two-year 0.45, stem 0.61, nodes 0.23, wire 0.39; secondary classes:
# buds recall 0.03), pruned gently by its stack (`pipeline.preset=vid2cuts`:
# keyframes, multi-view labels, the vine graph, ranking and table 1 cuts,
# README "The stacks under test").
# The report grades every proposed cut good / neutral / poor / fatal (README
# "Grades of gentle-pruning cuts") beside the paper's expert grades
# (outdoor 45.6 / 15.9 / 16.4 / 20.1 %, lab 53.5 / 19.0 / 12.7 / 14.9 %).
# Camera: Vid2Cuts filmed with a smartphone and took depth from multi-view
# stereo; a RealSense D435 at half a metre gives about 1 mm of depth noise
# (REFERENCE.md section 2), the order of an MVS cloud of a close-up video.
# Poses: a handheld camera tracked by visual SLAM (`handheld_slam`), which
# the stack refines with its pose-graph registration, our stand-in for the
# paper's structure from motion.
# Measured (3 vines): cut F1 0.040, grades 0 / 38.7 / 25.8 / 35.5 %,
# scenario agreement 1 of 3; with ideal sensors F1 0.667, grades 52.9 /
# 29.4 / 5.9 / 11.8 %, 2 of 3 (README "The stacks under test", stage by
# stage). Runs in about 90 s with its ideal-sensor reference.
name: vid2cuts
seed: 1
episodes: 3
plant:
  species: grapevine
  grapevine:
    preset: field_cane_pruned
camera:
  preset: realsense_d435
segmentation:
  preset: vid2cuts_ddrnet
pose:
  preset: handheld_slam
pipeline:
  preset: vid2cuts
  # The paper keeps keyframes with at least 30 % foreground. A dormant
  # vine's wood covers the same share of a view on it at any distance, and
  # our field_cane_pruned vines (about 11 one-year canes) cover 4-15 % of
  # one, the paper's unpruned vines with many more canes far more: at 30 %
  # not one frame of ours qualifies (the stack would see nothing), so the
  # threshold is scaled to our vines: 5 % drops the views at the ends of
  # the passes that look past the vine and keeps those on it.
  keyframes:
    min_foreground_share: 0.05
# A handheld video: 2 frames per second while walking the zigzag at
# 0.15 m/s, from which the keyframes are chosen (4 sectors). The zigzag
# covers the whole vine as in the paper's fig. 4: five passes over the
# plant's bounding-box centre reaching 0.5 m to either side and above and
# below it (the canes rise to about 1.7 m, the head is at 0.65 m).
trajectory:
  type: zigzag
  target: plant
  sweep_margin: 0.5
  distance: 0.50
  zigzag_rows: 5
  speed: 0.15
  frame_rate: 2.0
reference: ideal_sensors
