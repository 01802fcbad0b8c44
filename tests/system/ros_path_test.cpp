// A robot's route on DDS as ROS 2 sees it: published by DdsNode (and by dodge-agent) as a
// nav_msgs/msg/Path on rt/dodge/robot_K/path, read back here by a plain Fast DDS reader of the
// type generated from idl/nav_msgs.idl, the way a ROS 2 node with rmw_fastrtps would read it:
// - the type is registered as "nav_msgs::msg::dds_::Path_" and the topic is named as ROS 2
//   names /dodge/robot_K/path;
// - a route comes back pose for pose (position, heading as a quaternion about z, frame, stamp),
//   also to a reader that joins after it was published (transient local), also when it is far
//   larger than one UDP datagram;
// - a daemon publishes the route it wrote to its CSV file.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "dds_domain.hpp"
#include "dodge/agent/dds_node.hpp"
#include "dodge/config/mission.hpp"
#include "temp_dir.hpp"

#include <dodge/msg/topics.hpp>
#include <dodge/ros/nav_msgsPubSubTypes.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "fastdds_asan.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using dodge::agent::DdsNode;
using dodge::agent::DdsRole;
using dodge::agent::RoutePath;
using RetCode = eprosima::fastrtps::types::ReturnCode_t;

constexpr std::chrono::seconds kWait{10};

// Domains 200..231 (fleet_test takes 1..99, dds_smoke_test 100..199).
int domainId() {
  static const int id = dodge::testing_support::lockDdsDomain(200, 32);
  return id;
}

dodge::agent::DdsProfileChoice loopback() {
  return dodge::agent::selectDdsProfile(std::nullopt, fs::path(DODGE_CONFIGS_DIR) / "dds" / "loopback.xml");
}

// A plain participant reading one robot's path topic with the type ROS 2 would use.
class PathReader : public dds::DataReaderListener {
 public:
  explicit PathReader(unsigned robot_id) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    participant_ = factory->create_participant(domainId(), factory->get_default_participant_qos());
    if (participant_ == nullptr) return;
    dds::TypeSupport type(new nav_msgs::msg::PathPubSubType());
    type_name_ = type.get_type_name();
    type.register_type(participant_);
    topic_ = participant_->create_topic(dodge::msg::routePathTopic(robot_id), type_name_, dds::TOPIC_QOS_DEFAULT);
    dds::Subscriber* subscriber = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    dds::DataReaderQos qos;
    if (subscriber == nullptr || topic_ == nullptr ||
        subscriber->get_datareader_qos_from_profile(dodge::msg::kRoutePathReaderProfile, qos) != RetCode::RETCODE_OK)
      return;
    reader_ = subscriber->create_datareader(topic_, qos, this, dds::StatusMask::data_available());
  }
  ~PathReader() override {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  PathReader(const PathReader&) = delete;
  PathReader& operator=(const PathReader&) = delete;

  bool ready() const { return reader_ != nullptr; }
  const std::string& typeName() const { return type_name_; }
  std::string topicName() const { return topic_->get_name(); }

  void on_data_available(dds::DataReader* reader) override {
    nav_msgs::msg::Path sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == RetCode::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      received_.push_back(sample);
      arrived_.notify_all();
    }
  }

  // The first path received within `timeout`.
  std::optional<nav_msgs::msg::Path> first(std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    if (!arrived_.wait_for(lock, timeout, [&] { return !received_.empty(); })) return std::nullopt;
    return received_.front();
  }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::Topic* topic_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  std::string type_name_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<nav_msgs::msg::Path> received_;
};

RoutePath spiral(unsigned robot_id, int poses) {
  RoutePath path;
  path.robot_id = robot_id;
  path.frame_id = "map";
  path.stamp_ns = 1'765'000'000'123'456'789;
  for (int k = 0; k < poses; ++k) {
    const double t = 0.01 * k;
    path.poses.push_back({-3.25 + t * std::cos(t), 12.5 + t * std::sin(t), std::remainder(1.7 * k, 2.0 * M_PI)});
  }
  return path;
}

// `got` is `sent` as ROS 2 writes it: the header on the path and on every pose, z 0, the
// heading as the unit quaternion (0, 0, sin(yaw/2), cos(yaw/2)).
testing::AssertionResult samePath(const RoutePath& sent, const nav_msgs::msg::Path& got) {
  const auto header = [&](const std_msgs::msg::Header& h, const std::string& where) -> testing::AssertionResult {
    if (h.frame_id() != sent.frame_id)
      return testing::AssertionFailure() << where << "frame_id: expected " << sent.frame_id << ", found " << h.frame_id();
    const std::int64_t ns = std::int64_t{h.stamp().sec()} * 1'000'000'000 + h.stamp().nanosec();
    if (ns != sent.stamp_ns || h.stamp().nanosec() >= 1'000'000'000u)
      return testing::AssertionFailure() << where << "stamp: expected " << sent.stamp_ns << " ns, found " << h.stamp().sec()
                                         << " s " << h.stamp().nanosec() << " ns";
    return testing::AssertionSuccess();
  };
  if (auto r = header(got.header(), "header."); !r) return r;
  if (got.poses().size() != sent.poses.size())
    return testing::AssertionFailure() << "poses: expected " << sent.poses.size() << ", found " << got.poses().size();
  for (std::size_t k = 0; k < sent.poses.size(); ++k) {
    const auto& g = got.poses()[k];
    const std::string where = "poses[" + std::to_string(k) + "].";
    if (auto r = header(g.header(), where + "header."); !r) return r;
    const auto& p = g.pose().position();
    const auto& q = g.pose().orientation();
    const double yaw = 2.0 * std::atan2(q.z(), q.w());
    if (p.x() != sent.poses[k].x || p.y() != sent.poses[k].y || p.z() != 0.0)
      return testing::AssertionFailure() << where << "position: expected (" << sent.poses[k].x << ", " << sent.poses[k].y
                                         << ", 0), found (" << p.x() << ", " << p.y() << ", " << p.z() << ")";
    if (q.x() != 0.0 || q.y() != 0.0 || std::abs(q.z() * q.z() + q.w() * q.w() - 1.0) > 1e-12 ||
        std::abs(std::remainder(yaw - sent.poses[k].yaw, 2.0 * M_PI)) > 1e-12)
      return testing::AssertionFailure() << where << "orientation: expected yaw " << sent.poses[k].yaw << ", found ("
                                         << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << ")";
  }
  return testing::AssertionSuccess();
}

TEST(RosPath, TypeAndTopicAreNamedAsRos2NamesThem) {
  loopback();
  PathReader reader(3);
  ASSERT_TRUE(reader.ready());
  EXPECT_EQ(reader.typeName(), "nav_msgs::msg::dds_::Path_");
  EXPECT_EQ(reader.typeName(), dodge::msg::kRoutePathTypeName);
  EXPECT_EQ(reader.topicName(), "rt/dodge/robot_3/path");
  EXPECT_EQ(dodge::msg::routePathTopic(17), "rt/dodge/robot_17/path");
}

TEST(RosPath, ARouteComesBackPoseForPoseAlsoToALateReader) {
  const auto profile = loopback();
  DdsNode robot(domainId(), "ros_path_test robot", DdsRole::robot, profile);
  PathReader early(5);
  ASSERT_TRUE(early.ready());
  const RoutePath sent = spiral(5, 40);
  robot.publish(sent);
  const auto got = early.first(kWait);
  ASSERT_TRUE(got.has_value()) << "no path on " << dodge::msg::routePathTopic(5) << " within " << kWait.count() << " s";
  EXPECT_TRUE(samePath(sent, *got));
  PathReader late(5);
  ASSERT_TRUE(late.ready());
  const auto replayed = late.first(kWait);
  ASSERT_TRUE(replayed.has_value()) << "a reader that joined later got nothing (expected transient local)";
  EXPECT_TRUE(samePath(sent, *replayed));
  EXPECT_EQ(robot.failedWrites(), "0");
}

TEST(RosPath, ARouteFarLargerThanADatagramArrivesWhole) {
  const auto profile = loopback();
  DdsNode robot(domainId(), "ros_path_test robot", DdsRole::robot, profile);
  PathReader reader(2);
  ASSERT_TRUE(reader.ready());
  const RoutePath sent = spiral(2, 20000);  // about 1.4 MB of CDR
  robot.publish(sent);
  const auto got = reader.first(kWait);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(samePath(sent, *got));
}

TEST(RosPath, ANodePublishesOneRobotsPathOnly) {
  const auto profile = loopback();
  DdsNode robot(domainId(), "ros_path_test robot", DdsRole::robot, profile);
  robot.publish(spiral(1, 3));
  EXPECT_THROW(robot.publish(spiral(2, 3)), dodge::agent::DdsError);
  DdsNode monitor(domainId(), "ros_path_test monitor", DdsRole::monitor, profile);
  EXPECT_THROW(monitor.publish(spiral(1, 3)), dodge::agent::DdsError);
}

// route-K.csv: "robot,seq,row,col,x,y" after a header; the positions.
std::vector<std::pair<double, double>> csvPositions(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
    if (fields.size() >= 2) out.emplace_back(std::stod(fields[fields.size() - 2]), std::stod(fields.back()));
  }
  return out;
}

TEST(RosPath, ADaemonPublishesTheRouteItWrote) {
  loopback();
  dodge::testing_support::TempDir dir;
  // One robot on a small terrain. It drives its 144 mini-cells for about 3.6 s: the reader must
  // be discovered before the daemon ends (transient local replays only while the writer lives),
  // which on a loaded machine can take a second or two.
  const fs::path mission = dir.write("one.yaml",
                                     "map:\n  terrain: {rows: 6, cols: 6, seed: 2}\n"
                                     "robots:\n  - id: 4\n    start: {cell: [0, 0]}\n"
                                     "execution: {speed_cells_per_s: 40}\n");
  PathReader reader(4);
  ASSERT_TRUE(reader.ready());
  dodge::testing_support::ChildProcess agent({DODGE_AGENT_BIN, "--mission", mission.string(), "--id", "4", "--domain",
                                              std::to_string(domainId()), "--out", (dir.path() / "out").string(),
                                              "--frame-id", "site"},
                                             dir.path() / "agent.log");
  const auto got = reader.first(std::chrono::seconds(60));
  ASSERT_TRUE(got.has_value()) << "no path from the daemon\n" << agent.output();
  EXPECT_EQ(agent.waitFor(std::chrono::seconds(60)), 0) << agent.output();
  EXPECT_EQ(got->header().frame_id(), "site");
  const auto csv = csvPositions(dir.path() / "out" / "route-4.csv");
  ASSERT_EQ(got->poses().size(), csv.size()) << agent.output();
  ASSERT_GT(csv.size(), 4u);
  for (std::size_t k = 0; k < csv.size(); ++k) {
    EXPECT_NEAR(got->poses()[k].pose().position().x(), csv[k].first, 1e-6) << "pose " << k;
    EXPECT_NEAR(got->poses()[k].pose().position().y(), csv[k].second, 1e-6) << "pose " << k;
  }
  // Each heading points at the next waypoint.
  for (std::size_t k = 0; k + 1 < csv.size(); ++k) {
    const auto& q = got->poses()[k].pose().orientation();
    const double yaw = 2.0 * std::atan2(q.z(), q.w());
    const double towards = std::atan2(csv[k + 1].second - csv[k].second, csv[k + 1].first - csv[k].first);
    EXPECT_NEAR(std::remainder(yaw - towards, 2.0 * M_PI), 0.0, 1e-6) << "pose " << k;
  }
}

}  // namespace
