# System tests: real DDS participants. Every one runs with the loopback-only profile
# (configs/dds/loopback.xml) through the only variable Fast DDS 2.9 reads; the test refuses to
# create participants when the variable is missing or the profile is not in force.
set(dodge_loopback_profile ${PROJECT_SOURCE_DIR}/configs/dds/loopback.xml)

add_executable(dds_smoke_test dds_smoke_test.cpp)
target_link_libraries(dds_smoke_test PRIVATE dodge::msgs GTest::gtest GTest::gtest_main)
target_include_directories(dds_smoke_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(dds_smoke_test PRIVATE
  DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
  DODGE_DDS_LOOPBACK_PROFILE="${dodge_loopback_profile}")
dodge_set_warnings(dds_smoke_test)
gtest_discover_tests(dds_smoke_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS system
             ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${dodge_loopback_profile}")

# Routes as ROS 2 nav_msgs/msg/Path: DdsNode and dodge-agent publish, a plain reader takes them.
add_executable(ros_path_test ros_path_test.cpp)
target_link_libraries(ros_path_test PRIVATE dodge::dds dodge::msgs dodge::config GTest::gtest GTest::gtest_main)
target_include_directories(ros_path_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(ros_path_test PRIVATE
  DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
  DODGE_AGENT_BIN="$<TARGET_FILE:dodge-agent>")
add_dependencies(ros_path_test dodge-agent)
dodge_set_warnings(ros_path_test)
gtest_discover_tests(ros_path_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS system
             ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${dodge_loopback_profile}")

# The browser view's test opens the page in headless Chromium (Debian chromium, deploy/setup.sh)
# through headless-chromium.sh, which keeps it on loopback.
# Whole fleets: dodge-monitor and dodge-agent processes, a DDS domain per test.
add_executable(fleet_test fleet_test.cpp)
target_link_libraries(fleet_test PRIVATE dodge::config dodge::policy GTest::gtest GTest::gtest_main)
target_include_directories(fleet_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(fleet_test PRIVATE
  DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
  DODGE_AGENT_BIN="$<TARGET_FILE:dodge-agent>"
  DODGE_MONITOR_BIN="$<TARGET_FILE:dodge-monitor>"
  DODGE_HEADLESS_CHROMIUM="${CMAKE_CURRENT_SOURCE_DIR}/headless-chromium.sh"
  DODGE_BROWSER_WATCH="${CMAKE_CURRENT_SOURCE_DIR}/browser_watch.py"
  DODGE_BROWSER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/browser")
# dodge too: deploy/launch-local.sh, which one test runs, normalizes the mission with it.
add_dependencies(fleet_test dodge-agent dodge-monitor dodge)
dodge_set_warnings(fleet_test)
gtest_discover_tests(fleet_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS system
             ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${dodge_loopback_profile}")

# `dodge` as a process: how it answers SIGINT and SIGTERM. No DDS.
add_executable(cli_signal_test cli_signal_test.cpp)
target_link_libraries(cli_signal_test PRIVATE GTest::gtest GTest::gtest_main)
target_include_directories(cli_signal_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(cli_signal_test PRIVATE DODGE_CLI_BIN="$<TARGET_FILE:dodge>")
add_dependencies(cli_signal_test dodge)
dodge_set_warnings(cli_signal_test)
gtest_discover_tests(cli_signal_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS system)

# The kill drill: dds-churn-node participants killed and restarted 50 times on the default
# profile (label drill: run by .ci/run with every other test).
add_executable(dds-churn-node dds_churn_node.cpp)
target_link_libraries(dds-churn-node PRIVATE dodge::dds)
dodge_set_warnings(dds-churn-node)
add_executable(churn_test churn_test.cpp)
target_link_libraries(churn_test PRIVATE GTest::gtest GTest::gtest_main)
target_include_directories(churn_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(churn_test PRIVATE DODGE_CHURN_NODE_BIN="$<TARGET_FILE:dds-churn-node>")
add_dependencies(churn_test dds-churn-node)
dodge_set_warnings(churn_test)
gtest_discover_tests(churn_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 LABELS drill
             ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${dodge_loopback_profile}")

# The fleet on a simulated network (deploy/netfleet.sh: network namespaces, the LAN profile,
# loss, a cut link, a split). Needs root; each runs alone (RUN_SERIAL): 9 processes, and it
# compares plan times.
add_executable(netfleet_test netfleet_test.cpp)
target_link_libraries(netfleet_test PRIVATE GTest::gtest GTest::gtest_main)
target_include_directories(netfleet_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(netfleet_test PRIVATE
  DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
  DODGE_NETFLEET_SCRIPT="${PROJECT_SOURCE_DIR}/deploy/netfleet.sh"
  DODGE_LAUNCH_LOCAL_SCRIPT="${PROJECT_SOURCE_DIR}/deploy/launch-local.sh"
  DODGE_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(netfleet_test dodge-agent dodge-monitor dodge)
dodge_set_warnings(netfleet_test)
gtest_discover_tests(netfleet_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 240 LABELS drill RUN_SERIAL TRUE
             ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${dodge_loopback_profile}")

# DDS Security drills: a fleet with `dodge security init` files against intruders (dds-intruder:
# no certificate, another CA, a fleet member forging other robots' ids).
add_executable(dds-intruder dds_intruder.cpp)
target_link_libraries(dds-intruder PRIVATE dodge::dds dodge::config)
dodge_set_warnings(dds-intruder)
add_executable(security_test security_test.cpp)
target_link_libraries(security_test PRIVATE dodge::config dodge::policy dodge::security GTest::gtest GTest::gtest_main)
target_include_directories(security_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(security_test PRIVATE
  DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
  DODGE_AGENT_BIN="$<TARGET_FILE:dodge-agent>"
  DODGE_MONITOR_BIN="$<TARGET_FILE:dodge-monitor>"
  DODGE_INTRUDER_BIN="$<TARGET_FILE:dds-intruder>")
add_dependencies(security_test dodge-agent dodge-monitor dds-intruder)
dodge_set_warnings(security_test)
gtest_discover_tests(security_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 LABELS drill
             ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${dodge_loopback_profile}")

# DdsNode between two participants in one process (the joining hold), and its send-buffer advice.
add_executable(dds_node_test dds_node_test.cpp)
target_link_libraries(dds_node_test PRIVATE dodge::dds GTest::gtest GTest::gtest_main)
target_include_directories(dds_node_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(dds_node_test PRIVATE DODGE_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
dodge_set_warnings(dds_node_test)
gtest_discover_tests(dds_node_test DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS system
             ENVIRONMENT "FASTRTPS_DEFAULT_PROFILES_FILE=${dodge_loopback_profile}")
