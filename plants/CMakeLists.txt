# plants/agronomy: pruning rules on a PlantGraph; linked by the pipeline too.
add_library(prunebench_agronomy
  agronomy/plant_graph.cc agronomy/spur_pruning.cc agronomy/cane_pruning.cc
  agronomy/deleafing.cc agronomy/pruning_rules.cc)
add_library(prunebench::agronomy ALIAS prunebench_agronomy)
target_link_libraries(prunebench_agronomy PUBLIC prunebench::core)

# OpenCV draws the preview and the plant sketches; its headers stay in
# preview.cc and plant_sketch.cc.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(prunebench_plants
  plant_model.cc surface_mesh.cc vine_builder.cc grapevine.cc pepper.cc plant_sketch.cc preview.cc)
add_library(prunebench::plants ALIAS prunebench_plants)
target_link_libraries(prunebench_plants PUBLIC prunebench::core prunebench::agronomy
  PRIVATE opencv_core opencv_imgproc)
target_include_directories(prunebench_plants SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
