# The pipeline links only core and the agronomy rules: it never sees truth.
# PCL for registration only, inside registration.cc (its ICP loop and solvers).
# Everywhere else every neighbour query has a fixed radius on a voxelised
# cloud, which a hashed grid (neighbors.h) answers faster than a kd-tree
# (HDBSCAN's k-th neighbour and nearest-other-component queries have none:
# hdbscan.cc keeps a small k-d tree of its own), and
# the thin-branch geometry (tube_fit.h, circle_fit.h) is our own for the
# reasons given there.
add_library(prunebench_pipeline
  axis_frames.cc backproject.cc branch_tracing.cc circle_fit.cc clustering.cc crop_paths.cc crossings.cc
  hdbscan.cc image_components.cc lateral_thickness.cc lowest_region.cc multiview_labels.cc neighbors.cc
  organ_graph.cc cane_nodes.cc petioles.cc pipeline.cc pruning_regions_2d.cc registration.cc tube_fit.cc vine_crossings.cc vine_graph.cc vine_organs.cc vinum_graph.cc
  voxel_fusion.cc wood_tree.cc)
# Ceres optimises the registration's pose graph; its headers stay in pose_graph.cc.
find_package(Ceres REQUIRED)
target_sources(prunebench_pipeline PRIVATE pose_graph.cc)
target_link_libraries(prunebench_pipeline PRIVATE Ceres::ceres)
add_library(prunebench::pipeline ALIAS prunebench_pipeline)
target_link_libraries(prunebench_pipeline PUBLIC prunebench::core prunebench::agronomy)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search registration)
target_include_directories(prunebench_pipeline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(prunebench_pipeline PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(prunebench_pipeline PRIVATE pcl_common pcl_kdtree pcl_search pcl_registration)
# GCC 12 at -O3 reports -Warray-bounds inside Eigen as PCL's point-to-plane
# estimation instantiates it (a false positive in system headers).
set_source_files_properties(registration.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
# Vid2Cuts keyframe selection measures blur with OpenCV's Laplacian; its
# headers stay in keyframes.cc.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
target_sources(prunebench_pipeline PRIVATE keyframes.cc)
target_link_libraries(prunebench_pipeline PRIVATE opencv_core opencv_imgproc)
target_include_directories(prunebench_pipeline SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# Datasets on disk: reads only what a robot records (dataset_reader.h).
target_sources(prunebench_pipeline PRIVATE dataset_reader.cc)
