# plants/agronomy: pruning rules on a PlantGraph; linked by the pipeline too.
add_library(prunebench_agronomy
  agronomy/plant_graph.cc agronomy/spur_pruning.cc)
add_library(prunebench::agronomy ALIAS prunebench_agronomy)
target_link_libraries(prunebench_agronomy PUBLIC prunebench::core)

add_library(prunebench_plants
  plant_model.cc grapevine.cc)
add_library(prunebench::plants ALIAS prunebench_plants)
target_link_libraries(prunebench_plants PUBLIC prunebench::core prunebench::agronomy)
