# The pipeline links only core and the agronomy rules: it never sees truth.
add_library(prunebench_pipeline
  backproject.cc clustering.cc organ_graph.cc pipeline.cc voxel_fusion.cc)
add_library(prunebench::pipeline ALIAS prunebench_pipeline)
target_link_libraries(prunebench_pipeline PUBLIC prunebench::core prunebench::agronomy
  PRIVATE ${PCL_LIBRARIES})
target_include_directories(prunebench_pipeline SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(prunebench_pipeline PRIVATE ${PCL_DEFINITIONS})
