# The planning libraries, one per concern, each with its own include folder and linked only
# downward, so a header of a higher layer is not on a lower layer's include path and a wrong
# include fails to build:
#   core -> map -> route -> plan -> policy -> planners, config; io on plan and route.
# docs/architecture.md draws the graph. None of them uses DDS.

# dodge_add_library(NAME core SOURCES ... PUBLIC ... PRIVATE ...): target dodge_<name>, alias
# dodge::<name>, include folder lib/<name>/include.
function(dodge_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target dodge_${ARG_NAME})
  add_library(${target} ${ARG_SOURCES})
  add_library(dodge::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_NAME}/include)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  dodge_set_warnings(${target})
endfunction()

find_package(Threads REQUIRED)

# Errors, the random generator, hashing, argument parsing and the checked YAML readers that the
# map and mission files share.
dodge_add_library(NAME core
  SOURCES core/src/args.cpp core/src/exit_status.cpp core/src/paths.cpp core/src/rng.cpp core/src/yaml_support.cpp
  PUBLIC yaml-cpp)
# Where defaultPolicyPath() looks when DODGE_POLICY is not set.
target_compile_definitions(dodge_core PRIVATE DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The grid, its graph, map files and the terrain generator; the yard map compiled in.
set(default_map ${PROJECT_SOURCE_DIR}/configs/maps/yard.txt)
file(READ ${default_map} DODGE_DEFAULT_MAP_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_map})
configure_file(map/src/default_map.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_map.cpp @ONLY)
dodge_add_library(NAME map
  SOURCES ${CMAKE_CURRENT_BINARY_DIR}/default_map.cpp map/src/cell_grid.cpp map/src/cell_graph.cpp
          map/src/map_io.cpp map/src/terrain.cpp map/src/reachable.cpp map/src/footprint.cpp
  PUBLIC dodge::core)

# Spanning Tree Coverage routes and their waypoints.
dodge_add_library(NAME route
  SOURCES route/src/stc.cpp route/src/waypoints.cpp
  PUBLIC dodge::map nlohmann_json::nlohmann_json)

# The planning problem, partitions, metrics, the baseline planners, the post-passes, the registry.
dodge_add_library(NAME plan
  SOURCES plan/src/planner.cpp plan/src/registry.cpp plan/src/metrics.cpp plan/src/voronoi_planner.cpp
          plan/src/darp_planner.cpp plan/src/mfc_planner.cpp plan/src/awstc_planner.cpp plan/src/cut_cells.cpp
          plan/src/overlap_trim.cpp plan/src/balance.cpp plan/src/blocks.cpp plan/src/bottleneck.cpp
  PUBLIC dodge::map)

# The learned policy: environment, layers, network, policy file, episodes, the DODGE planner.
dodge_add_library(NAME policy
  SOURCES policy/src/decision_step.cpp policy/src/environment.cpp policy/src/episode.cpp policy/src/layers.cpp policy/src/worker_pool.cpp
          policy/src/policy_file.cpp policy/src/policy_net.cpp policy/src/tensor_file.cpp
          policy/src/dodge_planner.cpp
  PUBLIC dodge::plan Eigen3::Eigen Threads::Threads)

# Every planner, registered once (the composition root of plan and policy).
dodge_add_library(NAME planners SOURCES planners/src/registry.cpp PUBLIC dodge::policy)

# Mission files: the map, the robots, the planning settings. No policy code: the monitor reads missions.
dodge_add_library(NAME config SOURCES config/src/mission.cpp PUBLIC dodge::map dodge::plan)

# Plans as JSON and SVG.
dodge_add_library(NAME io SOURCES io/src/plan_json.cpp io/src/plan_svg.cpp PUBLIC dodge::plan dodge::route)
