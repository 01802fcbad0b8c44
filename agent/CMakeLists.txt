add_subdirectory(messages)
add_subdirectory(dds)
add_subdirectory(security)

# The daemon's protocol state machine and the choice policies it plans with. No DDS in here:
# the DDS adaptor (dds/) implements dodge::agent::Transport for it.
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
target_link_libraries(dodge_agent_core PUBLIC dodge::messages dodge::config dodge::policy dodge::route)
dodge_set_warnings(dodge_agent_core)

# The daemon around a robot: command line, DDS node, protocol and executor wired together.
add_library(dodge_agent_daemon src/daemon.cpp)
add_library(dodge::agent_daemon ALIAS dodge_agent_daemon)
target_link_libraries(dodge_agent_daemon PUBLIC dodge::agent_core dodge::dds)
dodge_set_warnings(dodge_agent_daemon)

add_executable(dodge-agent main.cpp)
target_link_libraries(dodge-agent PRIVATE dodge::agent_daemon)
dodge_set_warnings(dodge-agent)
