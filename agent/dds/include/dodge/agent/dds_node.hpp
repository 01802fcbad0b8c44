#pragma once
// The one class that adapts Fast DDS 2.9 to dodge: a DomainParticipant with a writer and a
// reader per topic of idl/include/dodge/msg/topics.hpp, each with its named QoS profile from
// configs/dds/*.xml. It implements Transport for the robot (publish copies a mirror struct of
// messages.hpp into the generated type and writes it) and queues what its readers receive for
// the owner's thread (wait()), so the protocol and the monitor never see DDS types or threads.
// Samples written by this node itself are not queued. The copies between the two kinds of types
// are the field lists of idl_mapping.hpp.
//
// The participant takes the default participant QoS, i.e. the profile file named by
// FASTRTPS_DEFAULT_PROFILES_FILE (the only variable Fast DDS 2.9 reads): selectDdsProfile()
// sets it before the first participant exists.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/agent/fleet_security.hpp"
#include "dodge/agent/messages.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/core/error.hpp"

namespace dodge::agent {

// DDS could not be set up (participant, topic or endpoint creation failed, profile missing).
class DdsError : public Error {
 public:
  using Error::Error;
};

// Which profile file Fast DDS will read, and why.
struct DdsProfileChoice {
  std::filesystem::path file;
  bool chosen_by_user = false;  // requested by the daemon's caller, or FASTRTPS_DEFAULT_PROFILES_FILE
};

// Where the loopback-only profile is: next to an installed binary (../share/dodge/dds/), else
// in the source tree this was built from.
std::filesystem::path defaultLoopbackProfile();

// Decides the profile file and exports FASTRTPS_DEFAULT_PROFILES_FILE accordingly: `requested`
// (the profile the user asked for) if given, else the variable if already set, else the loopback-only
// profile `loopback_default`. Throws DdsError naming the file when it does not exist. Must run
// before the first participant is created in this process.
DdsProfileChoice selectDdsProfile(const std::optional<std::filesystem::path>& requested,
                                  const std::filesystem::path& loopback_default);

// The send buffer a UDP transport off loopback should get (configs/dds/lan.xml): Linux queues the
// datagrams to a peer out of range until ARP gives up, up to 208 KiB per peer, against the one
// socket a participant sends through; below this every send of the node waits while one peer is
// unreachable.
inline constexpr std::uint64_t kLanSendBuffer = 4194304;

// What to tell the user about the send buffer of a UDP transport off loopback, or "" when it is
// large enough: `requested` is the profile's sendBufferSize (0: the kernel's default,
// `wmem_default`), which Linux caps at `wmem_max` (net.core.wmem_max).
std::string sendBufferAdvice(std::uint64_t requested, std::uint64_t wmem_default, std::uint64_t wmem_max);

// One robot's route as a ROS 2 nav_msgs/msg/Path: poses in the map's world frame, each a
// position (z 0) and a heading about z.
struct RoutePath {
  struct Pose {
    double x = 0.0;
    double y = 0.0;
    double yaw = 0.0;  // radians, counter-clockwise from +x
  };
  std::uint32_t robot_id = 0;
  std::string frame_id;       // header.frame_id of the path and of every pose
  std::int64_t stamp_ns = 0;  // header.stamp (of the path and every pose), ns since the Unix epoch
  std::vector<Pose> poses;
};

// DDS Security for a node: the builtin PKI-DH authentication, Access-Permissions and
// AES-GCM-GMAC plugins with `identity`'s files (fleet_security.hpp).
struct DdsSecurity {
  std::string identity;  // robotIdentity(id) or kMonitorIdentity
  IdentityFiles files;
};

// Security for `identity` from the mission's security folder; nullopt (off) without one.
inline std::optional<DdsSecurity> ddsSecurity(const std::optional<std::filesystem::path>& dir, const std::string& identity) {
  if (!dir) return std::nullopt;
  return DdsSecurity{identity, identityFiles(*dir, identity)};
}

// What a secured node refused so far (both stay 0 on an open node).
struct SecurityRefusals {
  // Remote participants whose authentication failed (no certificate of the fleet CA, a bad
  // handshake); Fast DDS never matches them, so nothing they send arrives.
  std::uint64_t participants = 0;
  // Samples from authenticated participants that spoke for another robot: a robot id that is not
  // the one in the sender's certificate, or any robot id from the monitor. Dropped unseen.
  std::uint64_t messages = 0;
  std::string messages_by_topic;  // "0", or "3 (rt/dodge/choices 2, rt/dodge/heartbeats 1)"
};

enum class DdsRole {
  robot,    // writes heartbeats, choices, digests, plans, progress, replan acks and commits;
            // reads all of them but plans (its own replica holds every plan)
  monitor,  // writes coverage state; reads heartbeats, digests, plans, progress, replan commits
};

class DdsNode final : public Transport {
 public:
  // Joins `domain` (0..232) as `name` (the participant name peers see). When the profile was
  // not the user's choice, refuses (DdsError) a participant QoS that is not loopback-only, so
  // that a missing or wrong profile never sends discovery multicast out of the machine.
  // With `security`, checks its files first (SecurityError naming the file) and turns the
  // builtin plugins on; every received sample must then come from the participant
  // authenticated as the robot it names (SecurityRefusals).
  DdsNode(int domain, const std::string& name, DdsRole role, const DdsProfileChoice& profile,
          const std::optional<DdsSecurity>& security = std::nullopt);
  ~DdsNode() override;
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  void publish(const Heartbeat& message) override;
  void publish(const NodeChoice& message) override;
  void publish(const ReplicaDigest& message) override;
  void publish(const Plan& message) override;
  void publish(const Progress& message) override;
  void publish(const ReplanAck& message) override;
  void publish(const ReplanCommit& message) override;
  void publish(const CoverageState& message);
  // Robot role only: publishes `path` on msg::routePathTopic(path.robot_id) as a
  // nav_msgs/msg/Path (the writer is made on the first call; one robot id per node).
  void publish(const RoutePath& path);

  // A robot that computes for longer than a heartbeat period (building routes, post-passes,
  // a slow CPU) is busy, not dead: from now on a thread of this node writes the owner's latest
  // heartbeat again whenever the owner has written none for `period`, until the owner has been
  // quiet for `limit` (a hung daemon then falls silent and is declared dead). Call once.
  void keepBeating(std::chrono::milliseconds period, std::chrono::milliseconds limit);
  // Heartbeats the beacon wrote so far.
  std::uint64_t beaconBeats() const;
  // Robot role: from now on no heartbeat (but a leaving one) is written, and readyToPlan() is
  // false, until the choices topic is matched both ways with at least `peers` other
  // participants, or for at most `limit` (a peer that is dead or of another mission must not
  // keep this robot unheard); from then on every heartbeat is. Peers start planning when they
  // have heard every robot, so none starts before every robot's choices reach every other one:
  // under packet loss a lost discovery sample otherwise made the fleet wait mid-plan for its
  // repair (about 1 s). Every state is held, and the protocol waits too: a robot that has heard
  // its peers would otherwise plan (and beat so) while still unmatched itself.
  void holdJoiningHeartbeatsUntilMatched(int peers, std::chrono::milliseconds limit);
  // Heartbeats held back so far; whether the hold has ended (matched or the limit passed; true
  // without a hold), and whether every peer was matched.
  std::uint64_t heldBeats() const;
  bool holdOver() const;
  bool readyToPlan() override;
  bool matchedAllPeers() const;
  // Where the report of a failed write goes (one line, the first failure on each topic); none
  // by default. Set it before publishing, from the owner's thread.
  void setLogSink(std::function<void(std::string_view)> sink);
  // Writes that failed so far (each such sample is lost): "0", or the total and the count per
  // topic, "3 (rt/dodge/progress 3)".
  std::string failedWrites() const;

  // Waits up to `timeout` until every matched reader has acknowledged everything this node's
  // reliable writers wrote (choices, digests, plans, progress, coverage, route paths), so that what was sent
  // last is not lost when the process ends right after. Returns false on timeout.
  bool flush(std::chrono::milliseconds timeout);

  // Moves what has been received into `out` (appending), waiting up to `timeout` for the first
  // message when none is queued. Returns the number moved.
  std::size_t wait(std::vector<Message>& out, std::chrono::milliseconds timeout);

  // One line on the transports in use, for the log: "loopback only (UDPv4 127.0.0.1)" or
  // a description of a user's profile.
  const std::string& transportSummary() const;
  // Remote endpoints matched so far on the heartbeats topic (for start-up logs).
  int matchedHeartbeatWriters() const;
  // Writers matched so far on the choices topic, this node's own included (robot role; 0 for
  // the monitor).
  int matchedChoiceWriters() const;
  // What security refused so far; safe to call from the owner's thread at any time.
  SecurityRefusals securityRefusals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dodge::agent
