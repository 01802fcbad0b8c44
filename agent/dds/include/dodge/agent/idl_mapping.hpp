#pragma once
// The one mapping between the in-process messages (messages.hpp) and the types fastddsgen
// generates from idl/dodge.idl (<dodge/msg/dodge.h>). Each message's fields are listed once,
// in IDL order, by forEachField; toIdl and fromIdl both walk that list, copying one way or the
// other. A field's types must match exactly (a nested message or a sequence of them is mapped
// field by field), so a changed IDL type fails to build instead of narrowing.
// tests/unit/agent/idl_mapping_test.cpp sends every field of every message through CDR and back.
//
// Only for code that links the generated types (dodge::msgs): the DDS adaptor and its tests.

#include <concepts>
#include <cstddef>
#include <type_traits>
#include <vector>

#include <dodge/msg/dodge.h>

#include "dodge/agent/messages.hpp"

namespace dodge::agent {

// The named values of messages.hpp are the IDL's.
static_assert(heartbeat_state::kJoining == msg::Heartbeat_Constants::STATE_JOINING);
static_assert(heartbeat_state::kPlanning == msg::Heartbeat_Constants::STATE_PLANNING);
static_assert(heartbeat_state::kExecuting == msg::Heartbeat_Constants::STATE_EXECUTING);
static_assert(heartbeat_state::kDone == msg::Heartbeat_Constants::STATE_DONE);
static_assert(heartbeat_state::kLeaving == msg::Heartbeat_Constants::STATE_LEAVING);
static_assert(heartbeat_state::kDeadDeclared == msg::Heartbeat_Constants::STATE_DEAD_DECLARED);
static_assert(kCellLazy == msg::NodeChoice_Constants::CELL_LAZY);

namespace detail {
// T is U, or const U.
template <typename T, typename U>
concept Is = std::same_as<std::remove_const_t<T>, U>;
}  // namespace detail

// The field lists. Each calls field(mine, theirs) once per field: `mine` the member of the
// in-process struct, `theirs` the generated type's accessor of the same field (a reference when
// `d` is mutable, the value or a const reference when it is const).

template <detail::Is<MiniCell> M, detail::Is<msg::MiniCell> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.row, d.row());
  field(m.col, d.col());
}

template <detail::Is<Heartbeat> M, detail::Is<msg::Heartbeat> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.robot_id, d.robot_id());
  field(m.incarnation, d.incarnation());
  field(m.sequence_number, d.sequence_number());
  field(m.state, d.state());
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.mini_cells_covered, d.mini_cells_covered());
}

template <detail::Is<NodeChoice> M, detail::Is<msg::NodeChoice> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.round, d.round());
  field(m.robot_id, d.robot_id());
  field(m.cell, d.cell());
}

template <detail::Is<Plan> M, detail::Is<msg::Plan> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.robot_id, d.robot_id());
  field(m.subarea_cells, d.subarea_cells());
  field(m.route, d.route());
  field(m.replica_digest, d.replica_digest());
}

template <detail::Is<Progress> M, detail::Is<msg::Progress> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.robot_id, d.robot_id());
  field(m.mini_cells_covered, d.mini_cells_covered());
  field(m.current, d.current());
}

template <detail::Is<CoverageState> M, detail::Is<msg::CoverageState> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.robot_ids, d.robot_ids());
  field(m.alive, d.alive());
  field(m.state, d.state());
  field(m.cells, d.cells());
  field(m.mini_cells_covered, d.mini_cells_covered());
  field(m.coverage_fraction, d.coverage_fraction());
  field(m.overlap, d.overlap());
  field(m.ratio, d.ratio());
  field(m.replicas_agree, d.replicas_agree());
}

template <detail::Is<ReplicaDigest> M, detail::Is<msg::ReplicaDigest> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.round, d.round());
  field(m.robot_id, d.robot_id());
  field(m.digest, d.digest());
}

template <detail::Is<ReplanAck> M, detail::Is<msg::ReplanAck> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.robot_id, d.robot_id());
  field(m.dead_ids, d.dead_ids());
  field(m.route_epoch, d.route_epoch());
  field(m.planning_complete, d.planning_complete());
  field(m.applied_turns, d.applied_turns());
  field(m.mini_cells_covered, d.mini_cells_covered());
}

template <detail::Is<ReplanCommit> M, detail::Is<msg::ReplanCommit> D, typename F>
void forEachField(M& m, D& d, F&& field) {
  field(m.mission_hash, d.mission_hash());
  field(m.epoch, d.epoch());
  field(m.coordinator_id, d.coordinator_id());
  field(m.dead_ids, d.dead_ids());
  field(m.participant_ids, d.participant_ids());
  field(m.execution, d.execution());
  field(m.keep_turns, d.keep_turns());
  field(m.cuts, d.cuts());
  field(m.dead_progress, d.dead_progress());
  field(m.parent, d.parent());
}

namespace detail {

template <typename T>
inline constexpr bool kIsVector = false;
template <typename T, typename A>
inline constexpr bool kIsVector<std::vector<T, A>> = true;

template <typename From, typename To>
void copyValue(const From& from, To& to);

// A message of one side into its counterpart of the other, through the field list.
template <typename From, typename To>
void copyMessage(const From& from, To& to) {
  if constexpr (requires { forEachField(from, to, [](const auto&, auto&) {}); }) {
    forEachField(from, to, [](const auto& mine, auto& theirs) { copyValue(mine, theirs); });
  } else {
    forEachField(to, from, [](auto& mine, const auto& theirs) { copyValue(theirs, mine); });
  }
}

// Values of one type as they are; a sequence element by element; a message field by field.
template <typename From, typename To>
void copyValue(const From& from, To& to) {
  if constexpr (std::is_same_v<From, To>) {
    to = from;
  } else if constexpr (kIsVector<From> && kIsVector<To>) {
    to.resize(from.size());
    for (std::size_t k = 0; k < from.size(); ++k) copyValue(from[k], to[k]);
  } else {
    copyMessage(from, to);
  }
}

}  // namespace detail

// The generated type `Idl` (e.g. msg::Heartbeat) holding `message`.
template <typename Idl, typename Message>
Idl toIdl(const Message& message) {
  Idl out;
  detail::copyMessage(message, out);
  return out;
}

// The in-process `Message` (e.g. Heartbeat) holding the generated `sample`.
template <typename Message, typename Idl>
Message fromIdl(const Idl& sample) {
  Message out;
  detail::copyMessage(sample, out);
  return out;
}

}  // namespace dodge::agent
