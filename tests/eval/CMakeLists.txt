pb_add_test(eval_test SOURCES matching_test.cc metrics_test.cc LIBS prunebench::eval)
pb_add_test(cli_test SOURCES cli_test.cc LIBS prunebench::core)
add_dependencies(cli_test prunebench)
pb_add_test(end_to_end_test SOURCES end_to_end_test.cc LIBS prunebench::eval)
