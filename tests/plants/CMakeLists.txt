# tests for plants and plants/agronomy
pb_add_test(plants_test
  SOURCES plant_graph_test.cc spur_pruning_test.cc cane_pruning_test.cc plant_model_test.cc grapevine_test.cc
    preview_test.cc pepper_test.cc plant_sketch_test.cc
  LIBS prunebench::plants)
# The deleafing rules on hand-built graphs (agronomy only).
pb_add_test(plants_deleafing_test SOURCES deleafing_test.cc LIBS prunebench::agronomy)
