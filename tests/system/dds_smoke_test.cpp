// Smoke test of dodge's DDS plumbing (Fast DDS 2.9, types generated from idl/dodge.idl):
// - the default participant QoS really comes from configs/dds/loopback.xml, checked before
//   any participant exists, so a missing FASTRTPS_DEFAULT_PROFILES_FILE fails here instead of
//   sending Fast DDS's default discovery multicast out of the machine;
// - two participants exchange a NodeChoice on rt/dodge/choices with the log profile, and a
//   participant that joins later gets it replayed (TRANSIENT_LOCAL while the writer lives);
// - a Plan larger than one UDP datagram arrives whole;
// - peers announce loopback or shared-memory locators only;
// - the profile has no shared memory (no SHM transport, data sharing off on every endpoint);
// - lan.xml parses and carries the same writer / reader QoS as loopback.xml.
// Intraprocess delivery is switched off so samples leave the process's memory as between
// daemons. Each case runs twice: as profiled (UDPv4 127.0.0.1 alone, the path daemons on
// different hosts take too) and with shared memory added (an SHM transport and data sharing
// on, what a user who opts into them gets between endpoints on one host).

#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "dds_domain.hpp"

#include <dodge/msg/dodgePubSubTypes.h>
#include <dodge/msg/topics.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLParser.h>
#include <fastrtps/xmlparser/XMLTree.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "fastdds_asan.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using RetCode = eprosima::fastrtps::types::ReturnCode_t;

constexpr std::chrono::seconds kWait{5};
constexpr const char* kProfileEnv = "FASTRTPS_DEFAULT_PROFILES_FILE";

// Domains 100..199 (fleet_test takes 1..99).
int domainId() {
  static const int id = dodge::testing_support::lockDdsDomain(100, 100);
  return id;
}

double millisSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

bool isLoopback(const eprosima::fastrtps::rtps::Locator_t& loc) {
  return loc.kind == LOCATOR_KIND_UDPv4 && loc.address[12] == 127;
}

std::string describe(const eprosima::fastrtps::rtps::Locator_t& loc) {
  std::ostringstream out;
  out << loc;
  return out.str();
}

// Every locator of `list` is UDPv4 on 127.0.0.0/8 (and the list is not empty).
testing::AssertionResult allLoopback(const eprosima::fastrtps::rtps::LocatorList_t& list, const char* what) {
  if (list.empty()) return testing::AssertionFailure() << what << ": expected 127.0.0.1 locators, found none";
  for (const auto& loc : list) {
    if (!isLoopback(loc))
      return testing::AssertionFailure() << what << ": expected 127.0.0.0/8, found " << describe(loc);
  }
  return testing::AssertionSuccess();
}

// The default participant QoS is configs/dds/loopback.xml's profile, not Fast DDS's builtin
// defaults (which use every interface and multicast discovery).
testing::AssertionResult loopbackOnly(const dds::DomainParticipantQos& qos) {
  const char* hint =
      "\nhint: FASTRTPS_DEFAULT_PROFILES_FILE must name configs/dds/loopback.xml (Fast DDS 2.9 ignores "
      "FASTDDS_DEFAULT_PROFILES_FILE)";
  if (qos.transport().use_builtin_transports)
    return testing::AssertionFailure() << "useBuiltinTransports: expected false, found true" << hint;
  const auto& transports = qos.transport().user_transports;
  if (transports.size() != 1)
    return testing::AssertionFailure() << "userTransports: expected 1 (UDPv4, no shared memory), found "
                                       << transports.size() << hint;
  bool udp = false;
  for (const auto& t : transports) {
    if (t->max_initial_peers_range() < 32)
      return testing::AssertionFailure() << "maxInitialPeersRange: expected >= 32, found "
                                         << t->max_initial_peers_range();
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      if (u->interfaceWhiteList != std::vector<std::string>{"127.0.0.1"})
        return testing::AssertionFailure() << "UDPv4 interfaceWhiteList: expected exactly 127.0.0.1";
      udp = true;
    }
  }
  if (!udp) return testing::AssertionFailure() << "userTransports: expected one UDPv4" << hint;
  const auto& builtin = qos.wire_protocol().builtin;
  if (auto r = allLoopback(builtin.initialPeersList, "initialPeersList"); !r) return r << hint;
  if (auto r = allLoopback(builtin.metatrafficUnicastLocatorList, "metatrafficUnicastLocatorList"); !r)
    return r << hint;
  if (!builtin.metatrafficMulticastLocatorList.empty() || !qos.wire_protocol().default_multicast_locator_list.empty())
    return testing::AssertionFailure() << "multicast locators: expected none";
  if (builtin.discovery_config.leaseDuration != eprosima::fastrtps::Duration_t(3, 0))
    return testing::AssertionFailure() << "leaseDuration: expected 3 s, found "
                                       << builtin.discovery_config.leaseDuration;
  return testing::AssertionSuccess();
}

// Records what every discovered remote participant announced that is not loopback or SHM.
class DiscoveryRecorder : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant* /*self*/,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard lock(mutex_);
    ++discovered_;
    const auto check = [&](const auto& locators, const char* what, bool multicast) {
      for (const auto& loc : locators) {
        if (multicast || (loc.kind != LOCATOR_KIND_SHM && !isLoopback(loc)))
          violations_ << info.info.m_guid << " announced " << what << " " << describe(loc) << "\n";
      }
    };
    check(info.info.metatraffic_locators.unicast, "metatraffic unicast", false);
    check(info.info.metatraffic_locators.multicast, "metatraffic multicast", true);
    check(info.info.default_locators.unicast, "default unicast", false);
    check(info.info.default_locators.multicast, "default multicast", true);
  }
  int discovered() const {
    std::lock_guard lock(mutex_);
    return discovered_;
  }
  std::string violations() const {
    std::lock_guard lock(mutex_);
    return violations_.str();
  }

 private:
  mutable std::mutex mutex_;
  int discovered_ = 0;
  std::ostringstream violations_;
};

enum class Transports { kProfile, kWithSharedMemory };

void PrintTo(Transports t, std::ostream* out) {
  *out << (t == Transports::kWithSharedMemory ? "with shared memory" : "as profiled");
}

// One participant with a publisher, a subscriber and the dodge types it needs; deletes all of
// it (and so releases its ports and shared-memory segments) on destruction. With
// Transports::kWithSharedMemory its endpoints turn data sharing back on (automatic: Fast DDS
// uses it between endpoints on one host when the type allows), which the profile turns off.
class Node {
 public:
  Node(const dds::DomainParticipantQos& qos, Transports transports, dds::DomainParticipantListener* listener)
      : transports_(transports) {
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(domainId(), qos, listener,
                                                                                     dds::StatusMask::none());
    if (participant_ == nullptr) return;
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~Node() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  bool ok() const { return participant_ != nullptr && publisher_ != nullptr && subscriber_ != nullptr; }

  // An endpoint with the topic's named profile from the XML (nullptr if anything fails).
  dds::DataWriter* writer(const dodge::msg::TopicSpec& spec, dds::TypeSupport type) {
    dds::Topic* t = topic(spec, std::move(type));
    dds::DataWriterQos qos;
    if (t == nullptr || publisher_->get_datawriter_qos_from_profile(spec.writer_profile, qos) != RetCode::RETCODE_OK)
      return nullptr;
    if (transports_ == Transports::kWithSharedMemory) qos.data_sharing().automatic();
    return publisher_->create_datawriter(t, qos);
  }
  dds::DataReader* reader(const dodge::msg::TopicSpec& spec, dds::TypeSupport type) {
    dds::Topic* t = topic(spec, std::move(type));
    dds::DataReaderQos qos;
    if (t == nullptr || subscriber_->get_datareader_qos_from_profile(spec.reader_profile, qos) != RetCode::RETCODE_OK)
      return nullptr;
    if (transports_ == Transports::kWithSharedMemory) qos.data_sharing().automatic();
    return subscriber_->create_datareader(t, qos);
  }

 private:
  dds::Topic* topic(const dodge::msg::TopicSpec& spec, dds::TypeSupport type) {
    if (type.register_type(participant_) != RetCode::RETCODE_OK) return nullptr;
    return participant_->create_topic(spec.name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  }

  Transports transports_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
};

// Both ends must have matched before a timed write: a sample that arrives before the reader
// knows its writer is dropped and only repaired after the reader's first ACKNACK (Fast DDS's
// initialAcknackDelay, 70 ms).
testing::AssertionResult waitMatched(dds::DataWriter* writer, dds::DataReader* reader) {
  const auto deadline = Clock::now() + kWait;
  dds::PublicationMatchedStatus pub;
  dds::SubscriptionMatchedStatus sub;
  while (Clock::now() < deadline) {
    writer->get_publication_matched_status(pub);
    reader->get_subscription_matched_status(sub);
    if (pub.current_count >= 1 && sub.current_count >= 1) return testing::AssertionSuccess();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return testing::AssertionFailure() << "on " << writer->get_topic()->get_name() << " within " << kWait.count()
                                     << " s (domain " << domainId() << "): writer matched " << pub.current_count
                                     << " readers, reader matched " << sub.current_count
                                     << " writers (expected 1 each)";
}

// Takes the next sample into `out`, waiting up to kWait for it.
template <typename T>
testing::AssertionResult takeWithin(dds::DataReader* reader, T& out, const char* who) {
  const auto deadline = Clock::now() + kWait;
  dds::SampleInfo info;
  while (Clock::now() < deadline) {
    const auto left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (!reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(left > 0 ? left : 0))) break;
    if (reader->take_next_sample(&out, &info) == RetCode::RETCODE_OK && info.valid_data)
      return testing::AssertionSuccess();
  }
  return testing::AssertionFailure() << who << ": no sample on " << reader->get_topicdescription()->get_name()
                                     << " within " << kWait.count() << " s (domain " << domainId() << ")";
}

// The /dev/shm files of Fast DDS (transport segments, data-sharing pools) that this process
// has mapped right now. On the test's own domain nobody else maps them.
std::set<fs::path> mappedShmFiles() {
  std::set<fs::path> files;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/fast");
    if (at != std::string::npos) files.insert(line.substr(at, line.find(' ', at) - at));
  }
  return files;
}

// Fast DDS removes its shared-memory files when its participants are deleted; after a crash
// they stay. Removes what is left of this test's own: the segments it had mapped (with their
// "_el" lock files) and the port files of its domain (named after ports of the domain's range
// 7400 + 250 * domain .. +249). Other processes' files are never touched.
int removeLeftoverShmFiles(const std::set<fs::path>& mapped) {
  std::error_code ec;
  int removed = 0;
  const auto remove = [&](const fs::path& path) {
    if (!fs::exists(path, ec)) return;
    ++removed;
    std::cout << "[ cleanup  ] removing " << path.string() << "\n";
    fs::remove(path, ec);
  };
  for (const auto& path : mapped) {
    remove(path);
    remove(fs::path(path.string() + "_el"));
  }
  // Port files: fastrtps_port<N>, fastrtps_port<N>_el, sem.fastrtps_port<N>_mutex.
  const int first = 7400 + 250 * domainId();
  for (const auto& entry : fs::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    const std::string_view prefix = "fastrtps_port";
    const auto at = name.find(prefix);
    if (at != 0 && !(at == 4 && name.starts_with("sem."))) continue;
    int port = 0;
    const char* digits = name.data() + at + prefix.size();
    const auto [end, err] = std::from_chars(digits, name.data() + name.size(), port);
    if (err != std::errc() || end == digits) continue;
    if (port >= first && port < first + 250) remove(entry.path());
  }
  return removed;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string qosBlock(const std::string& path) {
  const std::string text = readFile(path);
  const auto begin = text.find("<!-- qos:begin");
  const auto end = text.find("<!-- qos:end -->");
  if (begin == std::string::npos || end == std::string::npos || end < begin) return {};
  return text.substr(begin, end - begin);
}

class DdsSmoke : public testing::TestWithParam<Transports> {
 protected:
  void SetUp() override {
    const char* env = std::getenv(kProfileEnv);
    ASSERT_NE(env, nullptr) << kProfileEnv << " is not set: refusing to create participants with Fast DDS's "
                            << "multicast defaults\nhint: set it to " << DODGE_DDS_LOOPBACK_PROFILE;
    ASSERT_EQ(fs::path(env), fs::path(DODGE_DDS_LOOPBACK_PROFILE)) << kProfileEnv;
    auto* factory = dds::DomainParticipantFactory::get_instance();
    ASSERT_EQ(factory->load_profiles(), RetCode::RETCODE_OK) << "loading " << env;
    ASSERT_TRUE(loopbackOnly(factory->get_default_participant_qos()));

    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);

    qos_ = factory->get_default_participant_qos();
    if (GetParam() == Transports::kWithSharedMemory) {
      qos_.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
    }
    std::cout << "[ domain   ] " << domainId() << " (pid " << getpid() << "), transports "
              << (GetParam() == Transports::kWithSharedMemory ? "UDPv4 127.0.0.1 plus SHM, data sharing automatic"
                                                              : "as in the profile (UDPv4 127.0.0.1 only, no data sharing)")
              << "\n";
  }
  void TearDown() override {
    const auto mapped = mappedShmFiles();
    nodes_.clear();
    const int removed = removeLeftoverShmFiles(mapped);
    std::cout << "[ cleanup  ] " << mapped.size() << " shared-memory files were mapped, " << removed
              << " left behind by Fast DDS removed\n";
  }

  Node& addNode(dds::DomainParticipantListener* listener = nullptr) {
    nodes_.push_back(std::make_unique<Node>(qos_, GetParam(), listener));
    return *nodes_.back();
  }

  dds::DomainParticipantQos qos_;
  DiscoveryRecorder recorder_;  // outlives nodes_ (declared before it)
  std::vector<std::unique_ptr<Node>> nodes_;
};

TEST_P(DdsSmoke, ChoiceReachesReaderAndLateJoiner) {
  using dodge::msg::kChoicesTopic;
  const auto t0 = Clock::now();
  Node& a = addNode();
  Node& b = addNode(&recorder_);
  ASSERT_TRUE(a.ok() && b.ok()) << "creating participants on domain " << domainId();
  dds::DataWriter* writer = a.writer(kChoicesTopic, dds::TypeSupport(new dodge::msg::NodeChoicePubSubType()));
  dds::DataReader* reader = b.reader(kChoicesTopic, dds::TypeSupport(new dodge::msg::NodeChoicePubSubType()));
  ASSERT_NE(writer, nullptr) << "writer with profile " << kChoicesTopic.writer_profile;
  ASSERT_NE(reader, nullptr) << "reader with profile " << kChoicesTopic.reader_profile;

  // The writer's QoS is the XML profile's, not the defaults.
  const dds::DataWriterQos& wq = writer->get_qos();
  EXPECT_EQ(wq.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(wq.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(wq.history().kind, dds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(wq.resource_limits().max_samples, 20000);
  EXPECT_EQ(wq.reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 5000000));
  EXPECT_EQ(wq.data_sharing().kind(), GetParam() == Transports::kProfile ? dds::OFF : dds::AUTO);
  EXPECT_EQ(reader->get_qos().history().kind, dds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(reader->get_qos().resource_limits().max_samples, 20000);

  ASSERT_TRUE(waitMatched(writer, reader));
  const double discovery_ms = millisSince(t0);

  dodge::msg::NodeChoice sent;
  sent.mission_hash(0x0123456789abcdefULL);
  sent.epoch(2);
  sent.round(17);
  sent.robot_id(3);
  sent.cell(dodge::msg::NodeChoice_Constants::CELL_LAZY);
  const auto t1 = Clock::now();
  ASSERT_TRUE(writer->write(&sent));
  dodge::msg::NodeChoice got;
  ASSERT_TRUE(takeWithin(reader, got, "first reader"));
  const double delivery_ms = millisSince(t1);
  EXPECT_EQ(got, sent);

  // A participant that joins after the write still gets the choice: the writer replays its
  // history to late joiners while it lives.
  const auto t2 = Clock::now();
  Node& late = addNode();
  ASSERT_TRUE(late.ok());
  dds::DataReader* late_reader = late.reader(kChoicesTopic, dds::TypeSupport(new dodge::msg::NodeChoicePubSubType()));
  ASSERT_NE(late_reader, nullptr);
  dodge::msg::NodeChoice replayed;
  ASSERT_TRUE(takeWithin(late_reader, replayed, "late-joining reader"));
  const double late_ms = millisSince(t2);
  EXPECT_EQ(replayed, sent);

  EXPECT_GE(recorder_.discovered(), 1);
  EXPECT_EQ(recorder_.violations(), "") << "peers must announce only 127.0.0.0/8 or SHM locators";
  std::cout << "[ timing   ] discovery + match " << discovery_ms << " ms, write -> take " << delivery_ms
            << " ms, late joiner create -> replayed " << late_ms << " ms\n";
}

TEST_P(DdsSmoke, PlanLargerThanADatagramArrivesWhole) {
  using dodge::msg::kPlansTopic;
  Node& a = addNode();
  Node& b = addNode();
  ASSERT_TRUE(a.ok() && b.ok()) << "creating participants on domain " << domainId();
  dds::DataWriter* writer = a.writer(kPlansTopic, dds::TypeSupport(new dodge::msg::PlanPubSubType()));
  dds::DataReader* reader = b.reader(kPlansTopic, dds::TypeSupport(new dodge::msg::PlanPubSubType()));
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(waitMatched(writer, reader));

  // One robot covering a whole 49x49 map: 2401 cells, 9604 mini-cells, ~87 KB serialized.
  dodge::msg::Plan sent;
  sent.mission_hash(42);
  sent.robot_id(0);
  for (int id = 0; id < 49 * 49; ++id) sent.subarea_cells().push_back(id);
  for (int i = 0; i < 4 * 49 * 49; ++i) {
    dodge::msg::MiniCell m;
    m.row(i / 98);
    m.col(i % 98);
    sent.route().push_back(m);
  }
  ASSERT_TRUE(writer->write(&sent));
  dodge::msg::Plan got;
  ASSERT_TRUE(takeWithin(reader, got, "plan reader"));
  EXPECT_EQ(got.subarea_cells().size(), sent.subarea_cells().size());
  EXPECT_EQ(got, sent);
}

INSTANTIATE_TEST_SUITE_P(Transports, DdsSmoke, testing::Values(Transports::kProfile, Transports::kWithSharedMemory),
                         [](const testing::TestParamInfo<Transports>& p) {
                           return p.param == Transports::kProfile ? std::string("AsProfiled") : std::string("WithSharedMemory");
                         });

// lan.xml ships the same writer and reader QoS as loopback.xml (XML cannot include a file).
TEST(DdsProfiles, LanAndLoopbackShareTheQosBlock) {
  const std::string loopback = qosBlock(DODGE_CONFIGS_DIR "/dds/loopback.xml");
  const std::string lan = qosBlock(DODGE_CONFIGS_DIR "/dds/lan.xml");
  ASSERT_FALSE(loopback.empty()) << "configs/dds/loopback.xml: no <!-- qos:begin ... <!-- qos:end --> block";
  ASSERT_FALSE(lan.empty()) << "configs/dds/lan.xml: no <!-- qos:begin ... <!-- qos:end --> block";
  EXPECT_EQ(lan, loopback) << "configs/dds/lan.xml and loopback.xml: the QoS blocks differ";
}

// lan.xml is never loaded by a test participant (it would send multicast), so at least parse it
// with Fast DDS's own parser; that builds a tree and registers nothing. (loopback.xml is
// loaded for real by every DdsSmoke case.)
TEST(DdsProfiles, LanXmlParses) {
  eprosima::fastrtps::xmlparser::up_base_node_t root;
  EXPECT_EQ(eprosima::fastrtps::xmlparser::XMLParser::loadXML(DODGE_CONFIGS_DIR "/dds/lan.xml", root),
            eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK)
      << "configs/dds/lan.xml: Fast DDS's parser rejects it (its log above says where)";
}

}  // namespace
