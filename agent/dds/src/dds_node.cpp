#include "dodge/agent/dds_node.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string_view>
#include <thread>
#include <utility>

#include <dodge/msg/dodgePubSubTypes.h>
#include <dodge/msg/topics.hpp>
#include <dodge/ros/nav_msgsPubSubTypes.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "dodge/agent/idl_mapping.hpp"
#include "dodge/agent/reason_counter.hpp"

namespace dodge::agent {

namespace dds = eprosima::fastdds::dds;
using RetCode = eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char* kProfileVariable = "FASTRTPS_DEFAULT_PROFILES_FILE";

// --- the loopback-only check ---------------------------------------------------------------

bool isLoopback(const eprosima::fastrtps::rtps::Locator_t& loc) {
  return loc.kind == LOCATOR_KIND_UDPv4 && loc.address[12] == 127;
}

// What makes `qos` more than loopback-only, or "" when it is loopback-only: no builtin
// transports, only UDPv4 bound to 127.0.0.0/8 and SHM, unicast discovery on 127.0.0.0/8.
std::string loopbackViolation(const dds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return "builtin transports (every interface, multicast discovery)";
  for (const auto& t : qos.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      if (u->interfaceWhiteList.empty()) return "a UDPv4 transport without an interface whitelist";
      for (const auto& address : u->interfaceWhiteList) {
        if (!address.starts_with("127.")) return "a UDPv4 transport on " + address;
      }
    } else if (!std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
      return "a transport that is neither UDPv4 nor SHM";
    }
  }
  const auto& builtin = qos.wire_protocol().builtin;
  if (!builtin.metatrafficMulticastLocatorList.empty() || !qos.wire_protocol().default_multicast_locator_list.empty())
    return "multicast locators";
  if (builtin.metatrafficUnicastLocatorList.empty()) return "no discovery unicast locator (Fast DDS adds multicast)";
  for (const auto& loc : builtin.metatrafficUnicastLocatorList) {
    if (!isLoopback(loc)) return "a discovery locator off loopback";
  }
  for (const auto& loc : builtin.initialPeersList) {
    if (!isLoopback(loc)) return "an initial peer off loopback";
  }
  return {};
}

// The transports of a loopback-only `qos`, for the log: "UDPv4 127.0.0.1" and ", SHM" when a
// user's profile adds shared memory.
std::string loopbackTransports(const dds::DomainParticipantQos& qos) {
  std::string udp;
  bool shm = false;
  for (const auto& t : qos.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      for (const auto& address : u->interfaceWhiteList) udp += (udp.empty() ? "UDPv4 " : ", ") + address;
    } else {
      shm = true;
    }
  }
  return udp + (shm ? ", SHM" : "");
}

// A number from a /proc/sys file, or nothing when it cannot be read (another kernel, a sandbox).
std::optional<std::uint64_t> kernelSetting(const char* path) {
  std::ifstream in(path);
  std::uint64_t value = 0;
  if (in >> value) return value;
  return std::nullopt;
}

// The advice for the first UDPv4 transport of an off-loopback `qos` whose send buffer is small.
std::string sendBufferNote(const dds::DomainParticipantQos& qos) {
  const auto wmem_default = kernelSetting("/proc/sys/net/core/wmem_default");
  const auto wmem_max = kernelSetting("/proc/sys/net/core/wmem_max");
  if (!wmem_default || !wmem_max) return {};
  for (const auto& t : qos.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      const std::string advice = sendBufferAdvice(u->sendBufferSize, *wmem_default, *wmem_max);
      if (!advice.empty()) return advice;
    }
  }
  return {};
}

// --- endpoints --------------------------------------------------------------------------------

class Inbox {
 public:
  void push(Message message) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(message));
    }
    ready_.notify_one();
  }
  std::size_t wait(std::vector<Message>& out, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [&] { return !queue_.empty(); });
    const std::size_t n = queue_.size();
    for (auto& m : queue_) out.push_back(std::move(m));
    queue_.clear();
    return n;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<Message> queue_;
};

using eprosima::fastrtps::rtps::GuidPrefix_t;

// The robot a message speaks for: the id it carries as its sender.
std::uint32_t senderOf(const Heartbeat& m) { return m.robot_id; }
std::uint32_t senderOf(const NodeChoice& m) { return m.robot_id; }
std::uint32_t senderOf(const ReplicaDigest& m) { return m.robot_id; }
std::uint32_t senderOf(const Plan& m) { return m.robot_id; }
std::uint32_t senderOf(const Progress& m) { return m.robot_id; }
std::uint32_t senderOf(const ReplanAck& m) { return m.robot_id; }
std::uint32_t senderOf(const ReplanCommit& m) { return m.coordinator_id; }

// Who each authenticated remote participant is (security on). Fast DDS reports a participant
// only after PKI-DH authenticated it, and its GUID prefix is derived from its certificate's
// subject (the handshake checks both), so the prefix on a sample names its certificate.
class Authenticated {
 public:
  void add(const GuidPrefix_t& participant, std::optional<std::uint32_t> robot) {
    std::lock_guard lock(mutex_);
    who_[participant] = robot;
  }
  // A failed authentication: counted once per participant (Fast DDS retries the handshake).
  void refuseParticipant(const GuidPrefix_t& participant) {
    std::lock_guard lock(mutex_);
    refused_.insert(participant);
  }
  // True when a sample that `writer`'s participant wrote may carry `sender`; counts it otherwise.
  bool allows(const GuidPrefix_t& writer, std::uint32_t sender, const char* topic) {
    std::lock_guard lock(mutex_);
    const auto it = who_.find(writer);
    if (it != who_.end() && it->second == sender) return true;
    ++by_topic_[topic];
    return false;
  }
  SecurityRefusals refusals() const {
    std::lock_guard lock(mutex_);
    SecurityRefusals out;
    out.participants = refused_.size();
    std::string topics;
    for (const auto& [topic, n] : by_topic_) {
      out.messages += n;
      topics += (topics.empty() ? "" : ", ") + topic + " " + std::to_string(n);
    }
    out.messages_by_topic = std::to_string(out.messages) + (topics.empty() ? "" : " (" + topics + ")");
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::map<GuidPrefix_t, std::optional<std::uint32_t>> who_;  // nullopt: authenticated, not a robot
  std::set<GuidPrefix_t> refused_;
  std::map<std::string, std::uint64_t> by_topic_;
};

// Feeds Authenticated from Fast DDS's participant events.
class SecurityListener final : public dds::DomainParticipantListener {
 public:
  explicit SecurityListener(Authenticated& authenticated) : authenticated_(&authenticated) {}
  void on_participant_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    if (info.status != Status::DISCOVERED_PARTICIPANT) return;
    std::optional<std::uint32_t> robot;
    for (const auto& property : info.info.identity_token_.properties()) {
      if (property.name() == "dds.cert.sn") robot = robotIdOfSubject(property.value());
    }
    authenticated_->add(info.info.m_guid.guidPrefix, robot);
  }
  void onParticipantAuthentication(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) {
      authenticated_->refuseParticipant(info.guid.guidPrefix);
    }
  }

 private:
  Authenticated* authenticated_;
};

// Takes every sample as it arrives, drops this participant's own, queues it as a Message. On a
// secured node, also drops (and counts) a sample whose sender is not its writer's identity.
template <typename DdsType, typename Message>
class QueueingListener final : public dds::DataReaderListener {
 public:
  QueueingListener(Inbox& inbox, GuidPrefix_t own, const char* topic, Authenticated* authenticated)
      : inbox_(&inbox), own_(own), topic_(topic), authenticated_(authenticated) {}
  void on_data_available(dds::DataReader* reader) override {
    DdsType sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == RetCode::RETCODE_OK) {
      const GuidPrefix_t& writer = info.sample_identity.writer_guid().guidPrefix;
      if (!info.valid_data || writer == own_) continue;
      Message message = fromIdl<Message>(sample);
      if (authenticated_ != nullptr && !authenticated_->allows(writer, senderOf(message), topic_)) continue;
      inbox_->push(std::move(message));
    }
  }

 private:
  Inbox* inbox_;
  GuidPrefix_t own_;
  const char* topic_;
  Authenticated* authenticated_;  // null: security off
};

// The participant properties that turn the builtin security plugins on with `files`.
void addSecurityProperties(dds::DomainParticipantQos& qos, const IdentityFiles& files) {
  const auto file = [](const std::filesystem::path& p) { return "file://" + std::filesystem::absolute(p).string(); };
  auto& properties = qos.properties().properties();
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(files.ca));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(files.certificate));
  properties.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(files.private_key));
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(files.ca));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(files.governance));
  properties.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(files.permissions));
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// The topics a node may write, one writer each.
enum class Writer { heartbeats, choices, digests, plans, progress, coverage, acks, commits, route_path };
constexpr std::size_t kWriterKinds = 9;

// The route path's topic is named by the robot's id (msg::routePathTopic); this spec names it
// in reports and carries its profiles.
constexpr msg::TopicSpec kRoutePathSpec{"rt/dodge/robot_K/path", msg::kRoutePathWriterProfile,
                                        msg::kRoutePathReaderProfile};

const msg::TopicSpec& topicOf(Writer writer) {
  switch (writer) {
    case Writer::heartbeats: return msg::kHeartbeatsTopic;
    case Writer::choices: return msg::kChoicesTopic;
    case Writer::digests: return msg::kDigestsTopic;
    case Writer::plans: return msg::kPlansTopic;
    case Writer::progress: return msg::kProgressTopic;
    case Writer::coverage: return msg::kCoverageTopic;
    case Writer::acks: return msg::kReplanAcksTopic;
    case Writer::commits: return msg::kReplanCommitsTopic;
    case Writer::route_path: return kRoutePathSpec;
  }
  return msg::kHeartbeatsTopic;
}

// The topic's name: how a failed write is reported (ReasonCounter).
std::string_view toString(Writer writer) { return topicOf(writer).name; }

// `path` as ROS 2 writes a nav_msgs/msg/Path: the path's header repeated on every pose, the
// heading as a quaternion about z.
nav_msgs::msg::Path toRosPath(const RoutePath& path) {
  builtin_interfaces::msg::Time stamp;
  constexpr std::int64_t kNsPerSecond = 1'000'000'000;
  std::int64_t sec = path.stamp_ns / kNsPerSecond;
  std::int64_t ns = path.stamp_ns % kNsPerSecond;
  if (ns < 0) {
    ns += kNsPerSecond;
    --sec;
  }
  stamp.sec(static_cast<std::int32_t>(sec));
  stamp.nanosec(static_cast<std::uint32_t>(ns));
  std_msgs::msg::Header header;
  header.stamp(stamp);
  header.frame_id(path.frame_id);
  nav_msgs::msg::Path out;
  out.header(header);
  out.poses().reserve(path.poses.size());
  for (const RoutePath::Pose& p : path.poses) {
    geometry_msgs::msg::PoseStamped stamped;
    stamped.header(header);
    stamped.pose().position().x(p.x);
    stamped.pose().position().y(p.y);
    stamped.pose().position().z(0.0);
    stamped.pose().orientation().x(0.0);
    stamped.pose().orientation().y(0.0);
    stamped.pose().orientation().z(std::sin(p.yaw / 2.0));
    stamped.pose().orientation().w(std::cos(p.yaw / 2.0));
    out.poses().push_back(std::move(stamped));
  }
  return out;
}

}  // namespace

std::filesystem::path defaultLoopbackProfile() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "dodge" / "dds" / "loopback.xml";
    if (std::filesystem::is_regular_file(installed, ec)) return installed;
  }
  return std::filesystem::path(DODGE_SOURCE_DIR) / "configs" / "dds" / "loopback.xml";
}

DdsProfileChoice selectDdsProfile(const std::optional<std::filesystem::path>& requested,
                                  const std::filesystem::path& loopback_default) {
  DdsProfileChoice choice;
  const char* from_env = std::getenv(kProfileVariable);
  if (requested) {
    choice = {*requested, true};
  } else if (from_env != nullptr && *from_env != '\0') {
    choice = {from_env, true};
  } else {
    choice = {loopback_default, false};
  }
  const std::string what = requested ? "the requested profile" : from_env != nullptr && *from_env != '\0' ? kProfileVariable : "the default profile";
  if (!std::filesystem::is_regular_file(choice.file)) {
    throw DdsError(what + ": expected a Fast DDS XML profile file, found no file at " + choice.file.string());
  }
  choice.file = std::filesystem::absolute(choice.file);
  setenv(kProfileVariable, choice.file.c_str(), 1);
  return choice;
}

struct DdsNode::Impl {
  Inbox inbox;
  // Declared before the participant: its listener outlives it.
  std::unique_ptr<Authenticated> authenticated;  // null: security off
  std::unique_ptr<SecurityListener> participant_listener;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners;
  std::array<dds::DataWriter*, kWriterKinds> writers{};  // by Writer; null where the role writes none
  dds::DataReader* heartbeat_reader = nullptr;
  dds::DataReader* choice_reader = nullptr;
  std::string summary;
  ReasonCounter<Writer, kWriterKinds> failed_writes;
  std::function<void(std::string_view)> log;
  DdsRole role = DdsRole::robot;
  std::optional<std::uint32_t> path_robot;  // whose route path writers[route_path] writes

  // The busy-robot beacon (keepBeating): the owner's latest heartbeat and when it was written.
  std::mutex beat_mutex;
  std::condition_variable beat_wake;
  std::optional<msg::Heartbeat> last_beat;
  std::chrono::steady_clock::time_point last_beat_at{};
  bool beacon_stop = false;
  std::atomic<std::uint64_t> beacon_beats{0};
  std::thread beacon;
  // holdJoiningHeartbeatsUntilMatched: the peers to wait for (0: no hold), and whether they are.
  int hold_for_peers = 0;
  std::chrono::milliseconds hold_limit{0};
  std::chrono::steady_clock::time_point hold_began{};
  std::atomic<bool> matched_all{false};
  std::atomic<bool> hold_over{false};  // matched, or the limit passed: beats go out from then on
  std::atomic<std::uint64_t> held_beats{0};

  // True while the hold lasts: not matched, and the limit not passed since it began.
  bool holding() {
    if (hold_for_peers == 0 || hold_over.load()) return false;
    if (!choicesMatched() && std::chrono::steady_clock::now() - hold_began < hold_limit) return true;
    hold_over = true;
    return false;
  }

  // The choices topic is matched both ways with `hold_for_peers` others (this node's own writer
  // and reader match each other too).
  bool choicesMatched() {
    if (matched_all.load()) return true;
    dds::PublicationMatchedStatus written;
    writers[static_cast<std::size_t>(Writer::choices)]->get_publication_matched_status(written);
    dds::SubscriptionMatchedStatus read;
    choice_reader->get_subscription_matched_status(read);
    if (written.current_count >= hold_for_peers + 1 && read.current_count >= hold_for_peers + 1) matched_all = true;
    return matched_all.load();
  }

  ~Impl() {
    if (beacon.joinable()) {
      {
        std::lock_guard lock(beat_mutex);
        beacon_stop = true;
      }
      beat_wake.notify_all();
      beacon.join();
    }
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  dds::Topic* topic(const msg::TopicSpec& spec, dds::TypeSupport type) {
    if (auto* existing = participant->find_topic(spec.name, eprosima::fastrtps::Duration_t(0, 0))) return existing;
    if (type.register_type(participant) != RetCode::RETCODE_OK) throw DdsError(std::string("dds: cannot register the type of ") + spec.name);
    dds::Topic* t = participant->create_topic(spec.name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw DdsError(std::string("dds: cannot create topic ") + spec.name);
    return t;
  }

  void addWriter(Writer which, dds::TypeSupport type) { addWriter(which, std::move(type), topicOf(which).name); }

  void addWriter(Writer which, dds::TypeSupport type, const std::string& topic_name) {
    const msg::TopicSpec& spec = topicOf(which);
    dds::Topic* t = topic(msg::TopicSpec{topic_name.c_str(), spec.writer_profile, spec.reader_profile}, std::move(type));
    dds::DataWriterQos qos;
    if (publisher->get_datawriter_qos_from_profile(spec.writer_profile, qos) != RetCode::RETCODE_OK) {
      throw DdsError(std::string("dds: data_writer profile '") + spec.writer_profile + "': expected it in " +
                     std::getenv(kProfileVariable) + ", found nothing");
    }
    dds::DataWriter* w = publisher->create_datawriter(t, qos);
    if (w == nullptr) throw DdsError("dds: cannot create a writer on " + topic_name);
    writers[static_cast<std::size_t>(which)] = w;
  }

  template <typename DdsType, typename Message>
  dds::DataReader* reader(const msg::TopicSpec& spec, dds::TypeSupport type) {
    dds::Topic* t = topic(spec, std::move(type));
    dds::DataReaderQos qos;
    if (subscriber->get_datareader_qos_from_profile(spec.reader_profile, qos) != RetCode::RETCODE_OK) {
      throw DdsError(std::string("dds: data_reader profile '") + spec.reader_profile + "': expected it in " +
                     std::getenv(kProfileVariable) + ", found nothing");
    }
    listeners.push_back(std::make_unique<QueueingListener<DdsType, Message>>(inbox, participant->guid().guidPrefix, spec.name,
                                                                             authenticated.get()));
    dds::DataReader* r = subscriber->create_datareader(t, qos, listeners.back().get(), dds::StatusMask::data_available());
    if (r == nullptr) throw DdsError(std::string("dds: cannot create a reader on ") + spec.name);
    return r;
  }

  template <typename DdsType, typename Message>
  void write(Writer which, const Message& message) {
    dds::DataWriter* w = writers[static_cast<std::size_t>(which)];
    if (w == nullptr) return;
    DdsType sample = toIdl<DdsType>(message);
    writeSample(which, sample);
  }

  template <typename DdsType>
  void writeSample(Writer which, DdsType& sample) {
    dds::DataWriter* w = writers[static_cast<std::size_t>(which)];
    if (w->write(&sample)) return;
    // A failed write is the network's loss, which the protocol tolerates (transport.hpp): counted,
    // and logged the first time on each topic.
    if (failed_writes.count(which) && log) {
      log(std::string("dds: a write on ") + topicOf(which).name +
          " failed and the sample is lost; further failures on this topic are only counted");
    }
  }
};

DdsNode::DdsNode(int domain, const std::string& name, DdsRole role, const DdsProfileChoice& profile,
                 const std::optional<DdsSecurity>& security)
    : impl_(std::make_unique<Impl>()) {
  impl_->role = role;
  if (domain < 0 || domain > 232) {
    throw DdsError("dds: domain id: expected 0..232, found " + std::to_string(domain));
  }
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // The profile file is read on first use, which get_default_participant_qos() is not.
  if (factory->load_profiles() != RetCode::RETCODE_OK) {
    throw DdsError("dds: " + profile.file.string() + ": Fast DDS could not load it as an XML profile file");
  }
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  const std::string violation = loopbackViolation(qos);
  if (!violation.empty() && !profile.chosen_by_user) {
    throw DdsError("dds: " + profile.file.string() + ": expected a loopback-only participant profile (is_default_profile), found " +
                   violation + "\nhint: configs/dds/loopback.xml is the default; choose another profile file for another network");
  }
  impl_->summary = violation.empty() ? "loopback only (" + loopbackTransports(qos) + "), profile " + profile.file.string()
                                     : "profile " + profile.file.string() + ": " + violation;
  if (!violation.empty()) {
    if (const std::string note = sendBufferNote(qos); !note.empty()) impl_->summary += "; " + note;
  }
  qos.name(name);
  if (security) {
    checkIdentityFiles(security->files, security->identity);
    addSecurityProperties(qos, security->files);
    impl_->authenticated = std::make_unique<Authenticated>();
    impl_->participant_listener = std::make_unique<SecurityListener>(*impl_->authenticated);
    impl_->summary += "; DDS Security on as " + security->identity;
  }
  impl_->participant = impl_->participant_listener
                           ? factory->create_participant(domain, qos, impl_->participant_listener.get(), dds::StatusMask::none())
                           : factory->create_participant(domain, qos);
  if (impl_->participant == nullptr) {
    throw DdsError("dds: cannot create a participant on domain " + std::to_string(domain) +
                   (security ? " with DDS Security (Fast DDS refused the security files or plugins)" : ""));
  }
  impl_->publisher = impl_->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (impl_->publisher == nullptr || impl_->subscriber == nullptr) throw DdsError("dds: cannot create a publisher or subscriber");

  const dds::TypeSupport heartbeat(new msg::HeartbeatPubSubType());
  const dds::TypeSupport choice(new msg::NodeChoicePubSubType());
  const dds::TypeSupport digest(new msg::ReplicaDigestPubSubType());
  const dds::TypeSupport plan(new msg::PlanPubSubType());
  const dds::TypeSupport progress(new msg::ProgressPubSubType());
  Impl& d = *impl_;
  d.heartbeat_reader = d.reader<msg::Heartbeat, Heartbeat>(msg::kHeartbeatsTopic, heartbeat);
  d.reader<msg::ReplicaDigest, ReplicaDigest>(msg::kDigestsTopic, digest);
  d.reader<msg::Progress, Progress>(msg::kProgressTopic, progress);
  const dds::TypeSupport ack(new msg::ReplanAckPubSubType());
  const dds::TypeSupport commit(new msg::ReplanCommitPubSubType());
  d.reader<msg::ReplanCommit, ReplanCommit>(msg::kReplanCommitsTopic, commit);
  if (role == DdsRole::robot) {
    d.reader<msg::ReplanAck, ReplanAck>(msg::kReplanAcksTopic, ack);
    d.addWriter(Writer::acks, ack);
    d.addWriter(Writer::commits, commit);
    d.choice_reader = d.reader<msg::NodeChoice, NodeChoice>(msg::kChoicesTopic, choice);
    d.addWriter(Writer::heartbeats, heartbeat);
    d.addWriter(Writer::choices, choice);
    d.addWriter(Writer::digests, digest);
    d.addWriter(Writer::plans, plan);
    d.addWriter(Writer::progress, progress);
  } else {
    // Plans are for the monitor's view; a robot takes every plan from its own replica.
    d.reader<msg::Plan, Plan>(msg::kPlansTopic, plan);
    d.addWriter(Writer::coverage, dds::TypeSupport(new msg::CoverageStatePubSubType()));
  }
}

DdsNode::~DdsNode() = default;

void DdsNode::publish(const Heartbeat& message) {
  Impl& d = *impl_;
  // Every state but leaving is held, not only joining: a robot that began planning while its own
  // endpoints were unmatched would let the fleet start (the protocol also waits, readyToPlan).
  if (message.state != heartbeat_state::kLeaving && d.holding()) {
    ++d.held_beats;
    return;
  }
  impl_->write<msg::Heartbeat>(Writer::heartbeats, message);
  std::lock_guard lock(impl_->beat_mutex);
  impl_->last_beat = toIdl<msg::Heartbeat>(message);
  impl_->last_beat_at = std::chrono::steady_clock::now();
}

void DdsNode::keepBeating(std::chrono::milliseconds period, std::chrono::milliseconds limit) {
  Impl& d = *impl_;
  if (d.beacon.joinable() || d.writers[static_cast<std::size_t>(Writer::heartbeats)] == nullptr) return;
  d.beacon = std::thread([&d, period, limit] {
    std::unique_lock lock(d.beat_mutex);
    while (!d.beat_wake.wait_for(lock, period / 2, [&] { return d.beacon_stop; })) {
      const auto quiet = std::chrono::steady_clock::now() - d.last_beat_at;
      if (!d.last_beat || quiet < period || quiet > limit) continue;
      // The owner's own beat, again: peers read liveness from any heartbeat, and its content is
      // what the owner last said. DataWriter::write is thread-safe; a lost one is replaced next time.
      d.writers[static_cast<std::size_t>(Writer::heartbeats)]->write(&*d.last_beat);
      d.beacon_beats.fetch_add(1, std::memory_order_relaxed);
    }
  });
}

void DdsNode::holdJoiningHeartbeatsUntilMatched(int peers, std::chrono::milliseconds limit) {
  if (impl_->role != DdsRole::robot) throw DdsError("dds: only a robot's node holds its heartbeats");
  impl_->hold_for_peers = std::max(0, peers);
  impl_->hold_limit = limit;
  impl_->hold_began = std::chrono::steady_clock::now();
}

std::uint64_t DdsNode::heldBeats() const { return impl_->held_beats.load(); }
bool DdsNode::holdOver() const { return !impl_->holding(); }
bool DdsNode::readyToPlan() { return holdOver(); }
bool DdsNode::matchedAllPeers() const { return impl_->hold_for_peers == 0 || impl_->matched_all.load(); }

std::uint64_t DdsNode::beaconBeats() const { return impl_->beacon_beats.load(std::memory_order_relaxed); }
void DdsNode::publish(const NodeChoice& message) { impl_->write<msg::NodeChoice>(Writer::choices, message); }
void DdsNode::publish(const ReplicaDigest& message) { impl_->write<msg::ReplicaDigest>(Writer::digests, message); }
void DdsNode::publish(const Plan& message) { impl_->write<msg::Plan>(Writer::plans, message); }
void DdsNode::publish(const Progress& message) { impl_->write<msg::Progress>(Writer::progress, message); }
void DdsNode::publish(const ReplanAck& message) { impl_->write<msg::ReplanAck>(Writer::acks, message); }
void DdsNode::publish(const ReplanCommit& message) { impl_->write<msg::ReplanCommit>(Writer::commits, message); }
void DdsNode::publish(const CoverageState& message) { impl_->write<msg::CoverageState>(Writer::coverage, message); }

void DdsNode::publish(const RoutePath& path) {
  Impl& d = *impl_;
  if (d.role != DdsRole::robot) throw DdsError("dds: only a robot's node publishes a route path");
  if (!d.path_robot) {
    d.addWriter(Writer::route_path, dds::TypeSupport(new nav_msgs::msg::PathPubSubType()), msg::routePathTopic(path.robot_id));
    d.path_robot = path.robot_id;
  } else if (*d.path_robot != path.robot_id) {
    throw DdsError("dds: route path of robot " + std::to_string(path.robot_id) + ": this node publishes robot " +
                   std::to_string(*d.path_robot) + "'s");
  }
  nav_msgs::msg::Path sample = toRosPath(path);
  d.writeSample(Writer::route_path, sample);
}

void DdsNode::setLogSink(std::function<void(std::string_view)> sink) { impl_->log = std::move(sink); }

std::string DdsNode::failedWrites() const { return impl_->failed_writes.summary(); }

bool DdsNode::flush(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  for (const Writer reliable : {Writer::choices, Writer::digests, Writer::plans, Writer::progress, Writer::coverage,
                                Writer::acks, Writer::commits, Writer::route_path}) {
    dds::DataWriter* w = impl_->writers[static_cast<std::size_t>(reliable)];
    if (w == nullptr) continue;
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const eprosima::fastrtps::Duration_t wait(std::max(0.0, left));
    all = w->wait_for_acknowledgments(wait) == RetCode::RETCODE_OK && all;
  }
  return all;
}

std::size_t DdsNode::wait(std::vector<Message>& out, std::chrono::milliseconds timeout) {
  return impl_->inbox.wait(out, timeout);
}

std::string sendBufferAdvice(std::uint64_t requested, std::uint64_t wmem_default, std::uint64_t wmem_max) {
  const std::uint64_t granted = requested == 0 ? wmem_default : std::min(requested, wmem_max);
  if (granted >= kLanSendBuffer) return {};
  const std::string why = requested == 0 ? "the kernel's default, net.core.wmem_default"
                          : requested > wmem_max
                              ? "sendBufferSize " + std::to_string(requested) + " capped by net.core.wmem_max"
                              : "the profile's sendBufferSize";
  return "send buffer " + std::to_string(granted) + " bytes (" + why + "): below " + std::to_string(kLanSendBuffer) +
         " a peer out of range holds up every send of this node for up to 3 s; set sendBufferSize " +
         std::to_string(kLanSendBuffer) + " and sysctl net.core.wmem_max=" + std::to_string(kLanSendBuffer) +
         " (README \"The fleet on a network\")";
}

const std::string& DdsNode::transportSummary() const { return impl_->summary; }

int DdsNode::matchedChoiceWriters() const {
  if (impl_->choice_reader == nullptr) return 0;
  dds::SubscriptionMatchedStatus status;
  impl_->choice_reader->get_subscription_matched_status(status);
  return status.current_count;
}

SecurityRefusals DdsNode::securityRefusals() const {
  return impl_->authenticated ? impl_->authenticated->refusals() : SecurityRefusals{0, 0, "0"};
}

int DdsNode::matchedHeartbeatWriters() const {
  dds::SubscriptionMatchedStatus status;
  impl_->heartbeat_reader->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace dodge::agent
