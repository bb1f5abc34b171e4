# Vid2Cuts' setting (REFERENCE.md section 1): one zigzag recording over the
# whole vine (its fig. 4), passes alternating right-to-left and
# left-to-right and descending from above the cordon to below it, with a
# segmentation as good as its DDRNet (table 2 IoU: one-year wood 0.48,
# two-year 0.45, stem 0.61, nodes 0.23, wire 0.39).
# Plants: field spur-pruned cordons (`field_spur_cordon`), not Vid2Cuts'
# cane-pruned vines: this experiment measures what the paper's recording
# and network cost the prunebench stack on the vines it prunes well. The
# paper's own stack on its own vines (cane-pruned, gentle pruning, graded
# cuts) is `vid2cuts.yaml`.
# Camera: a RealSense D435. Vid2Cuts filmed with a handheld camera and took
# depth from multi-view stereo; the zigzag covers the whole vine from about
# half a metre, where the D435's 50 mm baseline gives about 1 mm depth noise
# (the D405's 18 mm gives about 2.5 mm there) and its 0.28 m min-Z is no
# limit. Poses are true, so the delta to the ideal-sensor reference is the
# DDRNet-level segmentation plus the D435's depth, not pose drift.
name: zigzag_vid2cuts
seed: 1
episodes: 3
plant:
  species: grapevine
  grapevine:
    preset: field_spur_cordon
camera:
  preset: realsense_d435
segmentation:
  preset: vid2cuts_ddrnet
# Vid2Cuts keeps keyframes of its video, not every frame: one every 15 cm
# of the path (0.15 m/s at 1 Hz) still sees each spur in about six frames of
# every pass (the view is about 0.95 m wide at 0.5 m).
trajectory:
  type: zigzag
  distance: 0.50
  zigzag_rows: 4
  speed: 0.15
  frame_rate: 1.0
reference: ideal_sensors
# A UR5e on a platform that stops in front of each pruning region (the
# common field-robot arm): the cuts' reachability (README "Arm reachability").
arm:
  model: ur5e
  placement: per_region
