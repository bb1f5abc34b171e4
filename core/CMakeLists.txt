add_library(prunebench_core
  camera.cc classes.cc config.cc error.cc file_io.cc geometry.cc json_fields.cc polyline.cc
  rng.cc semantic_cloud.cc)
add_library(prunebench::core ALIAS prunebench_core)
target_include_directories(prunebench_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(prunebench_core PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
# PNG and TUM text IO of the dataset layout; OpenCV stays private to image_io.cc.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
target_sources(prunebench_core PRIVATE image_io.cc staged_dir.cc tum.cc)
target_link_libraries(prunebench_core PRIVATE opencv_core opencv_imgcodecs)
target_include_directories(prunebench_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
