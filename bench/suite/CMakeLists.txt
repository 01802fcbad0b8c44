# The table-reproduction suite behind `dodge bench` (built always: the CLI links it).
add_library(dodge_bench_suite src/suite.cpp src/charts.cpp)
add_library(dodge::bench_suite ALIAS dodge_bench_suite)
target_include_directories(dodge_bench_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dodge_bench_suite PUBLIC dodge::plan PRIVATE dodge::planners dodge::io)
dodge_set_warnings(dodge_bench_suite)
