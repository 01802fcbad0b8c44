// The mapping between the in-process messages and the generated IDL types: every field of every
// message survives struct -> IDL type -> CDR bytes (the generated PubSubType, as DDS sends them)
// -> IDL type -> struct.
#include "dodge/agent/idl_mapping.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <type_traits>

#include <dodge/msg/dodgePubSubTypes.h>
#include <fastrtps/rtps/common/SerializedPayload.h>

namespace dodge::agent {
namespace {

// A value of any type: probes how many members an aggregate has (T{AnyValue, ...} compiles for
// up to that many initializers).
struct AnyValue {
  template <typename T>
  operator T() const {
    return T{};
  }
};

template <typename T, typename... Given>
constexpr std::size_t memberCount() {
  if constexpr (requires { T{Given{}..., AnyValue{}}; }) {
    return memberCount<T, Given..., AnyValue>();
  } else {
    return sizeof...(Given);
  }
}

// One sample of each message with no field at its default value, so that a field the mapping
// drops comes back different.
Heartbeat heartbeat() { return {.robot_id = 3, .incarnation = 0x1234567890ULL, .sequence_number = 77,
                                .state = heartbeat_state::kExecuting, .mission_hash = 0xfeedfacecafeULL, .epoch = 2,
                                .mini_cells_covered = 41}; }
NodeChoice choice() { return {.mission_hash = 0xabcdef01ULL, .epoch = 4, .round = 9, .robot_id = 5, .cell = 312}; }
ReplicaDigest digest() {
  return {.mission_hash = 0x1111222233334444ULL, .epoch = 1, .round = 17, .robot_id = 6, .digest = 0x9999888877776666ULL};
}
Plan plan() {
  return {.mission_hash = 0x5555ULL, .epoch = 3, .robot_id = 7, .subarea_cells = {4, 5, 11},
          .route = {{8, 10}, {8, 11}, {9, 11}, {9, 10}}, .replica_digest = 0x7777ULL};
}
Progress progress() {
  return {.mission_hash = 0x6666ULL, .epoch = 5, .robot_id = 2, .mini_cells_covered = 13, .current = {21, -4}};
}
CoverageState coverage() {
  return {.mission_hash = 0x8888ULL, .epoch = 6, .robot_ids = {0, 4, 9}, .alive = {true, false, true},
          .state = {heartbeat_state::kDone, heartbeat_state::kDeadDeclared, heartbeat_state::kPlanning},
          .cells = {10, 12, 14}, .mini_cells_covered = {40, 3, 56}, .coverage_fraction = 0.625, .overlap = 2,
          .ratio = 1.125, .replicas_agree = true};
}
ReplanAck ack() {
  return {.mission_hash = 0x4242ULL, .epoch = 2, .robot_id = 1, .dead_ids = {3, 8}, .route_epoch = 1,
          .planning_complete = true, .applied_turns = 57, .mini_cells_covered = 19};
}
ReplanCommit commit() {
  return {.mission_hash = 0x4343ULL, .epoch = 3, .coordinator_id = 1, .dead_ids = {3, 8}, .participant_ids = {1, 2, 5},
          .execution = true, .keep_turns = 31, .cuts = {7, 0, 12}, .dead_progress = {4, 9},
                          .parent = 0x1234567890abcdefULL};
}

// `message` through the generated type and its CDR bytes, and back.
template <typename PubSubType, typename Idl, typename Message>
Message throughCdr(const Message& message) {
  PubSubType type;
  Idl sample = toIdl<Idl>(message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  Idl received;
  EXPECT_TRUE(type.deserialize(&payload, &received));
  EXPECT_EQ(received, sample);
  return fromIdl<Message>(received);
}

template <typename PubSubType, typename Idl, typename Message>
void expectRoundTrip(const Message& sample) {
  // The field list names every member of the struct, once each.
  Idl scratch;
  Message probe = sample;
  std::size_t listed = 0;
  forEachField(probe, scratch, [&](auto& mine, auto&) {
    ++listed;
    // The sample's value of this field is not the default one (else dropping it would go unseen).
    const auto kept = mine;
    mine = std::remove_cvref_t<decltype(mine)>{};
    EXPECT_NE(probe, sample) << "field " << listed << " of the sample holds its default value";
    mine = kept;
  });
  EXPECT_EQ(listed, memberCount<Message>()) << "forEachField lists " << listed << " of the struct's members";
  // Every member compared (the structs' defaulted operator==).
  EXPECT_EQ((throughCdr<PubSubType, Idl>(sample)), sample);
}

TEST(IdlMapping, HeartbeatRoundTripsThroughCdr) { expectRoundTrip<msg::HeartbeatPubSubType, msg::Heartbeat>(heartbeat()); }
TEST(IdlMapping, NodeChoiceRoundTripsThroughCdr) { expectRoundTrip<msg::NodeChoicePubSubType, msg::NodeChoice>(choice()); }
TEST(IdlMapping, ReplicaDigestRoundTripsThroughCdr) {
  expectRoundTrip<msg::ReplicaDigestPubSubType, msg::ReplicaDigest>(digest());
}
TEST(IdlMapping, PlanRoundTripsThroughCdr) { expectRoundTrip<msg::PlanPubSubType, msg::Plan>(plan()); }
TEST(IdlMapping, ProgressRoundTripsThroughCdr) { expectRoundTrip<msg::ProgressPubSubType, msg::Progress>(progress()); }
TEST(IdlMapping, CoverageStateRoundTripsThroughCdr) {
  expectRoundTrip<msg::CoverageStatePubSubType, msg::CoverageState>(coverage());
}
TEST(IdlMapping, ReplanAckRoundTripsThroughCdr) { expectRoundTrip<msg::ReplanAckPubSubType, msg::ReplanAck>(ack()); }
TEST(IdlMapping, ReplanCommitRoundTripsThroughCdr) {
  expectRoundTrip<msg::ReplanCommitPubSubType, msg::ReplanCommit>(commit());
}

// The nested type of routes and progress has its own field list.
TEST(IdlMapping, MiniCellRoundTripsThroughCdr) { expectRoundTrip<msg::MiniCellPubSubType, msg::MiniCell>(MiniCell{-3, 17}); }

}  // namespace
}  // namespace dodge::agent
