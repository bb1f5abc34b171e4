find_package(embree 3 REQUIRED)
add_library(prunebench_sim
  appearance.cc camera.cc dataset.cc renderer.cc scene.cc trajectory.cc)
# The Embree renderer's stages (renderer.cc is its frame loop).
target_sources(prunebench_sim PRIVATE
  background_grid.cc embree_scene.cc shading_queue.cc surface_shading.cc thin_structures.cc)
add_library(prunebench::sim ALIAS prunebench_sim)
target_link_libraries(prunebench_sim PUBLIC prunebench::core prunebench::plants
  PRIVATE embree)
# MuJoCo 2.2.2 through headless OSMesa (no libGL): the cross-check renderer.
find_package(mujoco REQUIRED)
target_sources(prunebench_sim PRIVATE mujoco_renderer.cc)
target_link_libraries(prunebench_sim PRIVATE mujoco::mujoco OSMesa)
# Sensor error models: depth, segmentation output, reported poses.
target_sources(prunebench_sim PRIVATE
  depth_noise.cc segmentation_noise.cc pose_noise.cc scene_renderer.cc sensor_model.cc)
# Datasets on disk (DESIGN.md section 4).
target_sources(prunebench_sim PRIVATE dataset_io.cc)
