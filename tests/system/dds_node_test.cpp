// DdsNode's own behaviour between two real participants on loopback: a joining robot is not
// heard until its choices are matched with its peers (holdJoiningHeartbeatsUntilMatched). And what
// it says of a small send buffer off loopback (sendBufferAdvice), which lan.xml avoids.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <optional>
#include <thread>
#include <variant>
#include <vector>

#include "dds_domain.hpp"
#include "dodge/agent/dds_node.hpp"

namespace {

using dodge::agent::DdsNode;
using dodge::agent::DdsRole;
using dodge::agent::Heartbeat;
using dodge::agent::Message;
using namespace std::chrono_literals;
namespace heartbeat_state = dodge::agent::heartbeat_state;

// Domains 220..232 (the others are taken by the other system tests).
int domainId() {
  static const int id = dodge::testing_support::lockDdsDomain(220, 13);
  return id;
}

DdsNode robot(int id) {
  return DdsNode(domainId(), "robot " + std::to_string(id), DdsRole::robot,
                 dodge::agent::selectDdsProfile(std::nullopt, dodge::agent::defaultLoopbackProfile()));
}

// Beats as robot `from` every 20 ms for up to `within`; true once `to` has received one.
bool heardWithin(DdsNode& from, DdsNode& to, std::uint32_t id, std::uint8_t state, std::chrono::milliseconds within) {
  std::vector<Message> inbox;
  const auto end = std::chrono::steady_clock::now() + within;
  std::uint64_t sequence = 0;
  while (std::chrono::steady_clock::now() < end) {
    from.publish(Heartbeat{.robot_id = id, .incarnation = 7, .sequence_number = ++sequence, .state = state});
    inbox.clear();
    to.wait(inbox, 20ms);
    for (const Message& m : inbox) {
      if (const auto* beat = std::get_if<Heartbeat>(&m); beat != nullptr && beat->robot_id == id) return true;
    }
  }
  return false;
}

TEST(DdsNode, AJoiningRobotIsHeardOnlyOnceItsChoicesAreMatchedWithItsPeers) {
  DdsNode a = robot(0);
  // Two peers expected, one there: a's beats are held for the whole limit, joining ones and
  // planning ones alike (a robot that has heard its peers plans before they hear it)...
  a.holdJoiningHeartbeatsUntilMatched(2, 2000ms);
  DdsNode b = robot(1);
  EXPECT_FALSE(heardWithin(a, b, 0, heartbeat_state::kJoining, 600ms));
  EXPECT_FALSE(heardWithin(a, b, 0, heartbeat_state::kPlanning, 600ms));
  EXPECT_GT(a.heldBeats(), 0U);
  EXPECT_FALSE(a.holdOver());
  EXPECT_FALSE(a.matchedAllPeers());
  // ...but a leaving one is not (it is the last word of a robot that stops).
  EXPECT_TRUE(heardWithin(a, b, 0, heartbeat_state::kLeaving, 2000ms));
  // After the limit every beat goes out, though a peer is missing.
  std::this_thread::sleep_for(1000ms);
  EXPECT_TRUE(heardWithin(a, b, 0, heartbeat_state::kJoining, 2000ms));
  EXPECT_TRUE(a.holdOver());
  EXPECT_FALSE(a.matchedAllPeers());
}

TEST(DdsNode, TheHoldEndsWhenEveryPeerIsMatched) {
  DdsNode a = robot(0);
  a.holdJoiningHeartbeatsUntilMatched(1, 60s);
  DdsNode b = robot(1);
  EXPECT_TRUE(heardWithin(a, b, 0, heartbeat_state::kPlanning, 5000ms));
  EXPECT_TRUE(a.holdOver());
  EXPECT_TRUE(a.matchedAllPeers());
}

TEST(SendBufferAdvice, NothingWhenTheKernelGrantsWhatLanXmlAsks) {
  using dodge::agent::kLanSendBuffer;
  EXPECT_EQ(dodge::agent::sendBufferAdvice(kLanSendBuffer, 212992, kLanSendBuffer), "");
  EXPECT_EQ(dodge::agent::sendBufferAdvice(0, kLanSendBuffer, 212992), "") << "a large default is enough";
}

TEST(SendBufferAdvice, NamesTheSizeGrantedAndWhatCapsIt) {
  using dodge::agent::kLanSendBuffer;
  const std::string capped = dodge::agent::sendBufferAdvice(kLanSendBuffer, 212992, 212992);
  EXPECT_NE(capped.find("send buffer 212992 bytes (sendBufferSize 4194304 capped by net.core.wmem_max)"), std::string::npos)
      << capped;
  EXPECT_NE(capped.find("sysctl net.core.wmem_max=4194304"), std::string::npos) << capped;
  const std::string by_default = dodge::agent::sendBufferAdvice(0, 212992, kLanSendBuffer);
  EXPECT_NE(by_default.find("send buffer 212992 bytes (the kernel's default, net.core.wmem_default)"), std::string::npos)
      << by_default;
  const std::string asked = dodge::agent::sendBufferAdvice(65536, 212992, kLanSendBuffer);
  EXPECT_NE(asked.find("send buffer 65536 bytes (the profile's sendBufferSize)"), std::string::npos) << asked;
}

// The profile for real fleets asks for the buffer the advice names.
TEST(SendBufferAdvice, LanXmlAsksForIt) {
  std::ifstream in(DODGE_CONFIGS_DIR "/dds/lan.xml");
  ASSERT_TRUE(in) << "configs/dds/lan.xml: cannot be read";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("<sendBufferSize>" + std::to_string(dodge::agent::kLanSendBuffer) + "</sendBufferSize>"),
            std::string::npos)
      << "configs/dds/lan.xml: its UDPv4 transport has no sendBufferSize of " << dodge::agent::kLanSendBuffer;
}

}  // namespace
