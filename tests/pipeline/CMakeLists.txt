# Pipeline tests on synthetic inputs made in synthetic.cc (no sim/ or plants/).
pb_add_test(pipeline_test
  SOURCES synthetic.cc backproject_test.cc fusion_test.cc clustering_test.cc
          skeleton_test.cc organ_graph_test.cc pipeline_test.cc layering_test.cc
  LIBS prunebench::pipeline)
