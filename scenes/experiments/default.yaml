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
