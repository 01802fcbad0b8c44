# The `dodge` command-line tool: commands live in a library so tests can drive them in-process.
add_library(dodge_cli
  src/bench_command.cpp
  src/cli.cpp
  src/mission_command.cpp
  src/planner_options.cpp
  src/plan_command.cpp
  src/scenario.cpp
  src/security_command.cpp
  src/terrain_command.cpp
  src/train_command.cpp
)
add_library(dodge::cli ALIAS dodge_cli)
target_include_directories(dodge_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dodge_cli PUBLIC dodge::core PRIVATE dodge::config dodge::io dodge::security dodge::planners dodge::train dodge::bench_suite)
dodge_set_warnings(dodge_cli)

add_executable(dodge main.cpp)
target_link_libraries(dodge PRIVATE dodge::cli)
dodge_set_warnings(dodge)
