add_library(prunebench_sim
  camera.cc dataset.cc renderer.cc scene.cc trajectory.cc)
add_library(prunebench::sim ALIAS prunebench_sim)
target_link_libraries(prunebench_sim PUBLIC prunebench::core prunebench::plants
  PRIVATE embree)
