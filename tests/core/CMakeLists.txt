pb_add_test(core_test
  SOURCES config_test.cc rng_test.cc polyline_test.cc file_io_test.cc plot_layout_test.cc
    semantic_cloud_test.cc
  LIBS prunebench::core)
