# The daemon's protocol state machine and the choice policies it plans with. No DDS in here:
# the DDS adaptor implements dodge::agent::Transport on top of this library.
add_library(dodge_agent_core
  src/choice_policy.cpp
  src/executor.cpp
  src/failure_detector.cpp
  src/memory_transport.cpp
  src/plan_recorder.cpp
  src/protocol.cpp
  src/replan.cpp
  src/replan_coordinator.cpp
  src/robot.cpp
)
add_library(dodge::agent_core ALIAS dodge_agent_core)
target_include_directories(dodge_agent_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dodge_agent_core PUBLIC dodge::config dodge::policy dodge::route)
dodge_set_warnings(dodge_agent_core)

# The Fast DDS adaptor and the daemon around it: the only part of the agent that includes DDS.
add_library(dodge_agent_dds
  src/daemon.cpp
  src/dds_node.cpp
)
add_library(dodge::agent_dds ALIAS dodge_agent_dds)
target_link_libraries(dodge_agent_dds PUBLIC dodge::agent_core PRIVATE dodge::msgs)
# Where defaultLoopbackProfile() looks when the binary is not installed.
target_compile_definitions(dodge_agent_dds PRIVATE DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dodge_set_warnings(dodge_agent_dds)

add_executable(dodge-agent main.cpp)
target_link_libraries(dodge-agent PRIVATE dodge::agent_dds)
dodge_set_warnings(dodge-agent)
