#pragma once
// The DDS topics dodge uses: name, type (generated from idl/dodge.idl) and the named QoS
// profiles of configs/dds/*.xml for their writers and readers. Names are "rt/" + the ROS 2
// topic name, so ROS 2 tools see them as /dodge/<name> (idl/README.md).

#include <string>

namespace dodge::msg {

struct TopicSpec {
  const char* name;            // DDS topic name
  const char* writer_profile;  // data_writer profile_name in configs/dds/*.xml
  const char* reader_profile;  // data_reader profile_name in configs/dds/*.xml
};

// NodeChoice: the planner's decision log; every replica needs all of it.
inline constexpr TopicSpec kChoicesTopic{"rt/dodge/choices", "dodge_log_writer", "dodge_log_reader"};
// Heartbeat: liveness, periodic, a lost one is replaced by the next.
inline constexpr TopicSpec kHeartbeatsTopic{"rt/dodge/heartbeats", "dodge_heartbeat_writer", "dodge_heartbeat_reader"};
// Plan: each robot's subarea and route of the current epoch.
inline constexpr TopicSpec kPlansTopic{"rt/dodge/plans", "dodge_latest_writer", "dodge_latest_reader"};
// Progress: where each robot is along its route.
inline constexpr TopicSpec kProgressTopic{"rt/dodge/progress", "dodge_latest_writer", "dodge_latest_reader"};
// CoverageState: the monitor's summary of the fleet.
inline constexpr TopicSpec kCoverageTopic{"rt/dodge/coverage", "dodge_latest_writer", "dodge_latest_reader"};
// ReplicaDigest: one per robot and round, to detect diverging replicas.
inline constexpr TopicSpec kDigestsTopic{"rt/dodge/digests", "dodge_log_writer", "dodge_log_reader"};

// ReplanAck and ReplanCommit: the agreement on a re-planning epoch after a death; every robot,
// late ones included, needs the whole history (a restarted robot learns from it that it is dead).
inline constexpr TopicSpec kReplanAcksTopic{"rt/dodge/replan_acks", "dodge_log_writer", "dodge_log_reader"};
inline constexpr TopicSpec kReplanCommitsTopic{"rt/dodge/replan_commits", "dodge_log_writer", "dodge_log_reader"};

// nav_msgs/msg/Path (idl/nav_msgs.idl, ROS 2 type nav_msgs/msg/Path): robot K's route of its
// latest epoch in the map's frame, one topic per robot ("rt/dodge/robot_K/path", ROS 2 topic
// /dodge/robot_K/path), so that ROS 2 tools and a navigation stack on the robot can take it.
// Reliable and transient local with the newest sample kept, as ROS 2 latches a map.
inline constexpr const char* kRoutePathWriterProfile = "dodge_latest_writer";
inline constexpr const char* kRoutePathReaderProfile = "dodge_latest_reader";
inline std::string routePathTopic(unsigned robot_id) { return "rt/dodge/robot_" + std::to_string(robot_id) + "/path"; }
// The type name ROS 2 (rmw_fastrtps) registers for nav_msgs/msg/Path; fastddsgen -typeros2 gives the same.
inline constexpr const char* kRoutePathTypeName = "nav_msgs::msg::dds_::Path_";

}  // namespace dodge::msg
