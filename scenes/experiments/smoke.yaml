# A small, fast experiment for scripts/test.sh: two vines, fewer views.
name: smoke
seed: 11
episodes: 2
trajectory:
  views_per_region: 4
