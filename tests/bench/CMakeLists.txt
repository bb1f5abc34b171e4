# Google Benchmark binaries; run with --benchmark_format=json for the nightly
# comparison. One binary per layer keeps heavy headers apart.
find_package(benchmark REQUIRED)
add_executable(bench_grow grow_bench.cc)
target_link_libraries(bench_grow PRIVATE prunebench::plants benchmark::benchmark_main)
add_executable(bench_render render_bench.cc)
target_link_libraries(bench_render PRIVATE prunebench::sim prunebench::plants benchmark::benchmark_main)
add_executable(bench_pipeline fusion_bench.cc)
target_link_libraries(bench_pipeline PRIVATE prunebench::pipeline benchmark::benchmark_main)
# Registration on the pipeline tests' synthetic spur region, with PCL's own
# ICP as the baseline (PCL headers in this one benchmark file).
add_executable(bench_registration registration_bench.cc ${PROJECT_SOURCE_DIR}/tests/pipeline/synthetic.cc)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search registration)
target_include_directories(bench_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_registration PRIVATE ${PCL_DEFINITIONS})
target_compile_options(bench_registration PRIVATE -Wno-array-bounds)
target_link_libraries(bench_registration PRIVATE prunebench::pipeline benchmark::benchmark_main
                      pcl_common pcl_kdtree pcl_search pcl_registration)
add_executable(bench_mujoco mujoco_bench.cc)
target_link_libraries(bench_mujoco PRIVATE prunebench::sim prunebench::plants benchmark::benchmark)
# The whole pipeline per frame on a rendered pepper scan, per registration method.
add_executable(bench_episode_pipeline episode_pipeline_bench.cc)
target_link_libraries(bench_episode_pipeline PRIVATE prunebench::eval benchmark::benchmark_main)
target_compile_definitions(bench_episode_pipeline PRIVATE PB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Arm reachability: ms per cut and per vine (issue 12).
add_executable(bench_reach reach_bench.cc)
target_link_libraries(bench_reach PRIVATE prunebench::sim prunebench::plants benchmark::benchmark_main)
