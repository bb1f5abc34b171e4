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
# The true secondary labels (wounds, dry wood, buds) the segmentation model starts from.
target_sources(prunebench_sim PRIVATE secondary_labels.cc)
# Datasets on disk (DESIGN.md section 4).
target_sources(prunebench_sim PRIVATE dataset_io.cc)
# Robot arms and cut reachability (issue 12): MJCF strings (arm_model), MuJoCo
# kinematics and IK (arm_kinematics, the one MuJoCo file besides the
# renderer), Bullet collision and clearance (collision_world, the one Bullet
# file), and the cut poses and verdicts (reachability).
find_package(Bullet REQUIRED)
target_sources(prunebench_sim PRIVATE
  arm/arm_model.cc arm/arm_kinematics.cc arm/collision_world.cc arm/reachability.cc)
set_source_files_properties(arm/collision_world.cc PROPERTIES
  INCLUDE_DIRECTORIES ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR})
target_link_libraries(prunebench_sim PRIVATE BulletCollision LinearMath)
