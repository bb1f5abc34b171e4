# Pipeline tests on synthetic inputs made in synthetic.cc (no sim/ or plants/).
pb_add_test(pipeline_test
  SOURCES synthetic.cc backproject_test.cc fusion_test.cc clustering_test.cc
          skeleton_test.cc organ_graph_test.cc pipeline_test.cc layering_test.cc petioles_test.cc
          pose_graph_test.cc registration_test.cc neighbors_test.cc hdbscan_test.cc
          lateral_thickness_test.cc vinum_graph_test.cc pruning_regions_2d_test.cc lowest_region_test.cc
          image_components_test.cc keyframes_test.cc multiview_labels_test.cc vine_graph_test.cc
          vine_crossings_test.cc vine_organs_test.cc
  LIBS prunebench::pipeline)
# The dataset reader and the PNG / TUM formats under it, on hand-made folders.
pb_add_test(dataset_reader_test SOURCES dataset_reader_test.cc LIBS prunebench::pipeline)
