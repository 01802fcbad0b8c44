# The monitor's aggregation of what robots publish (fleet view), its terminal view and its
# report writer. No DDS in here: dodge-monitor feeds it messages received over DDS.
add_library(dodge_monitor_core
  src/fleet_view.cpp
  src/report.cpp
  src/verdict.cpp
  src/live_state.cpp
  src/terminal_view.cpp
)
add_library(dodge::monitor_core ALIAS dodge_monitor_core)
target_include_directories(dodge_monitor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dodge_monitor_core PUBLIC dodge::messages dodge::config dodge::io)
dodge_set_warnings(dodge_monitor_core)

# dodge-monitor: the view fed over DDS (the DDS adaptor in its monitor role). Nothing of the
# agent's core (protocol, re-planning, choice policies) is linked.
# The browser view (--http): cpp-httplib (Debian libcpp-httplib-dev, one header) and the page,
# compiled in from monitor/web/index.html so the binary needs no files beside it.
# Debian builds it as a library (libcpp-httplib.so, with OpenSSL and zlib), found by pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DODGE_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(Threads REQUIRED)
set(dodge_page ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${dodge_page})
file(READ ${dodge_page} DODGE_MONITOR_PAGE)
configure_file(src/monitor_page.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/monitor_page.hpp @ONLY)

add_library(dodge_monitor_app src/monitor_app.cpp src/http_view.cpp)
add_library(dodge::monitor_app ALIAS dodge_monitor_app)
target_include_directories(dodge_monitor_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(dodge_monitor_app PUBLIC dodge::monitor_core dodge::dds PRIVATE PkgConfig::DODGE_HTTPLIB Threads::Threads)
dodge_set_warnings(dodge_monitor_app)

add_executable(dodge-monitor main.cpp)
target_link_libraries(dodge-monitor PRIVATE dodge::monitor_app)
dodge_set_warnings(dodge-monitor)
