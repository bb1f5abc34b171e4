# The default experiment: spur-pruned grapevines seen by an ideal camera
# with true poses. With perfect inputs the cuts must be near perfect; any
# shortfall points at a stage that is wrong.
name: default
seed: 1
episodes: 3
plant:
  species: grapevine
camera:
  preset: ideal
trajectory:
  type: region_arc
  distance: 0.40
  views_per_region: 6
# A UR5e on a platform that stops in front of each pruning region (the
# common field-robot arm): the cuts' reachability (README "Arm reachability").
arm:
  model: ur5e
  placement: per_region
