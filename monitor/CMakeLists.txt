# The monitor's aggregation of what robots publish (fleet view), its terminal view and its
# report writer. No DDS in here: dodge-monitor feeds it messages received over DDS.
add_library(dodge_monitor_core
  src/fleet_view.cpp
  src/report.cpp
  src/verdict.cpp
  src/terminal_view.cpp
)
add_library(dodge::monitor_core ALIAS dodge_monitor_core)
target_include_directories(dodge_monitor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dodge_monitor_core PUBLIC dodge::messages dodge::config dodge::io)
dodge_set_warnings(dodge_monitor_core)

# dodge-monitor: the view fed over DDS (the DDS adaptor in its monitor role). Nothing of the
# agent's core (protocol, re-planning, choice policies) is linked.
add_library(dodge_monitor_app src/monitor_app.cpp)
add_library(dodge::monitor_app ALIAS dodge_monitor_app)
target_link_libraries(dodge_monitor_app PUBLIC dodge::monitor_core dodge::dds)
dodge_set_warnings(dodge_monitor_app)

add_executable(dodge-monitor main.cpp)
target_link_libraries(dodge-monitor PRIVATE dodge::monitor_app)
dodge_set_warnings(dodge-monitor)
