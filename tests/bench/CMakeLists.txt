# Google Benchmark binaries; run with --benchmark_format=json for the nightly
# comparison. One binary per layer keeps heavy headers apart.
find_package(benchmark REQUIRED)
add_executable(bench_grow grow_bench.cc)
target_link_libraries(bench_grow PRIVATE prunebench::plants benchmark::benchmark_main)
add_executable(bench_render render_bench.cc)
target_link_libraries(bench_render PRIVATE prunebench::sim prunebench::plants benchmark::benchmark_main)
add_executable(bench_pipeline fusion_bench.cc)
target_link_libraries(bench_pipeline PRIVATE prunebench::pipeline benchmark::benchmark_main)
# Registration on the pipeline tests' synthetic spur region.
add_executable(bench_registration registration_bench.cc ${PROJECT_SOURCE_DIR}/tests/pipeline/synthetic.cc)
target_link_libraries(bench_registration PRIVATE prunebench::pipeline benchmark::benchmark_main)
add_executable(bench_mujoco mujoco_bench.cc)
target_link_libraries(bench_mujoco PRIVATE prunebench::sim prunebench::plants benchmark::benchmark)
# Arm reachability: ms per cut and per vine (issue 12).
add_executable(bench_reach reach_bench.cc)
target_link_libraries(bench_reach PRIVATE prunebench::sim prunebench::plants benchmark::benchmark_main)
