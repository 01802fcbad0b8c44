# The planning core: maps, terrain, cell graph, STC routes, metrics, planners, plan I/O.
# No DDS in here: the daemons and the tools both build on it.
set(default_map ${PROJECT_SOURCE_DIR}/configs/maps/yard.txt)
file(READ ${default_map} DODGE_DEFAULT_MAP_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_map})
configure_file(src/map/default_map.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_map.cpp @ONLY)

add_library(dodge_common
  ${CMAKE_CURRENT_BINARY_DIR}/default_map.cpp
  src/config/mission.cpp
  src/core/args.cpp
  src/core/rng.cpp
  src/core/yaml_support.cpp
  src/map/cell_grid.cpp
  src/map/cell_graph.cpp
  src/map/map_io.cpp
  src/map/terrain.cpp
  src/route/stc.cpp
  src/route/waypoints.cpp
  src/plan/planner.cpp
  src/plan/metrics.cpp
  src/plan/voronoi_planner.cpp
  src/plan/darp_planner.cpp
  src/plan/mfc_planner.cpp
  src/plan/awstc_planner.cpp
  src/plan/dodge_planner.cpp
  src/plan/cut_cells.cpp
  src/plan/overlap_trim.cpp
  src/plan/balance.cpp
  src/io/plan_json.cpp
  src/io/plan_svg.cpp
  src/policy/decision_step.cpp
  src/policy/environment.cpp
  src/policy/episode.cpp
  src/policy/layers.cpp
  src/policy/worker_pool.cpp
  src/policy/policy_file.cpp
  src/policy/policy_net.cpp
  src/policy/tensor_file.cpp
)
add_library(dodge::common ALIAS dodge_common)
target_include_directories(dodge_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(dodge_common PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads PRIVATE yaml-cpp)
# Where defaultPolicyPath() looks when DODGE_POLICY is not set.
target_compile_definitions(dodge_common PRIVATE DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dodge_set_warnings(dodge_common)
