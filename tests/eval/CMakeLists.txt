pb_add_test(eval_test SOURCES matching_test.cc metrics_test.cc trajectory_metrics_test.cc arm_reach_test.cc
  vinum_table4_test.cc
  LIBS prunebench::eval)
pb_add_test(cli_test SOURCES cli_test.cc LIBS prunebench::core)
add_dependencies(cli_test prunebench)
pb_add_test(end_to_end_test SOURCES end_to_end_test.cc LIBS prunebench::eval)
pb_add_test(render_pipeline_cli_test SOURCES render_pipeline_cli_test.cc LIBS prunebench::core)
add_dependencies(render_pipeline_cli_test prunebench)
pb_add_test(reference_test SOURCES reference_test.cc LIBS prunebench::eval)
add_dependencies(reference_test prunebench)
pb_add_test(episode_test SOURCES episode_test.cc LIBS prunebench::eval)
add_dependencies(episode_test prunebench)
