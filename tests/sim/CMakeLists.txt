pb_add_test(sim_test
  SOURCES camera_test.cc scene_test.cc renderer_test.cc trajectory_test.cc dataset_test.cc
    pepper_scene_test.cc
  LIBS prunebench::sim)
pb_add_test(sim_parity_test
  SOURCES parity_test.cc mujoco_test.cc
  LIBS prunebench::sim prunebench::plants)
pb_add_test(sim_noise_test
  SOURCES camera_presets_test.cc depth_noise_test.cc segmentation_noise_test.cc pose_noise_test.cc
  LIBS prunebench::sim prunebench::plants)
# True secondary labels (wounds, dry wood, buds) of rendered views.
pb_add_test(secondary_labels_test SOURCES secondary_labels_test.cc LIBS prunebench::sim prunebench::plants)
# Datasets on disk, read back by OpenCV directly (a second, independent path).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc features2d calib3d)
pb_add_test(dataset_io_test
  SOURCES dataset_io_test.cc
  LIBS prunebench::sim prunebench::plants prunebench::pipeline opencv_core opencv_imgcodecs)
target_include_directories(dataset_io_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The Embree RGB's texture, measured as odometry would: corner detectors.
pb_add_test(sim_texture_test
  SOURCES renderer_texture_test.cc
  LIBS prunebench::sim prunebench::plants opencv_core opencv_imgproc opencv_features2d opencv_calib3d)
target_include_directories(sim_texture_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The arms: kinematics against the published tables, IK, reachability verdicts.
pb_add_test(arm_test SOURCES arm_test.cc LIBS prunebench::sim prunebench::plants)
