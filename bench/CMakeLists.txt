# Google Benchmark programs; not part of the test suite. Run: build/release/bench/dodge_bench_planning
add_executable(dodge_bench_planning bench_main.cpp stc_bench.cpp planners_bench.cpp policy_bench.cpp)
target_link_libraries(dodge_bench_planning PRIVATE dodge::planners dodge::route benchmark::benchmark)
dodge_set_warnings(dodge_bench_planning)

# The planning protocol of a whole fleet in one process (bench/fleet-overhead.sh compares it with DDS).
add_executable(dodge_bench_fleet bench_main.cpp fleet_bench.cpp)
target_link_libraries(dodge_bench_fleet PRIVATE dodge::agent_core benchmark::benchmark)
target_compile_definitions(dodge_bench_fleet PRIVATE DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
dodge_set_warnings(dodge_bench_fleet)
