#pragma once
// Plain mirrors of the idl/dodge.idl messages the planning protocol exchanges, field for field
// with the IDL's names and types, so the protocol, the executor and the monitor's fleet view need
// no DDS headers. The DDS adaptor (dds_node.hpp) copies between these and the generated types
// through the field lists of idl_mapping.hpp.

#include <cstdint>
#include <variant>
#include <vector>

namespace dodge::agent {

// Heartbeat_Constants::STATE_* of the IDL.
namespace heartbeat_state {
inline constexpr std::uint8_t kJoining = 0;
inline constexpr std::uint8_t kPlanning = 1;
inline constexpr std::uint8_t kExecuting = 2;
inline constexpr std::uint8_t kDone = 3;
inline constexpr std::uint8_t kLeaving = 4;
inline constexpr std::uint8_t kDeadDeclared = 5;
}  // namespace heartbeat_state

// NodeChoice_Constants::CELL_LAZY: the robot passes this round (the paper's lazy node).
inline constexpr std::int32_t kCellLazy = -1;

struct Heartbeat {
  std::uint32_t robot_id = 0;
  std::uint64_t incarnation = 0;      // changes on every restart
  std::uint64_t sequence_number = 0;  // +1 per heartbeat within one incarnation
  std::uint8_t state = heartbeat_state::kJoining;
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::uint32_t mini_cells_covered = 0;
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

// In round `round` (1-based, t of Algorithm 1) of epoch `epoch`, robot `robot_id` takes `cell`
// (row * cols + col in the mission's cell grid) or passes (kCellLazy).
struct NodeChoice {
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t robot_id = 0;
  std::int32_t cell = kCellLazy;
  friend bool operator==(const NodeChoice&, const NodeChoice&) = default;
};

// The sender's replica digest right after its own choice of `round`.
struct ReplicaDigest {
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::uint32_t round = 0;
  std::uint32_t robot_id = 0;
  std::uint64_t digest = 0;
  friend bool operator==(const ReplicaDigest&, const ReplicaDigest&) = default;
};

// A mini-cell by row and column in the mission grid's mini-cell grid (2x2 per cell).
struct MiniCell {
  std::int32_t row = 0;
  std::int32_t col = 0;
  friend bool operator==(const MiniCell&, const MiniCell&) = default;
};

// A robot's result of epoch `epoch`: its subarea and STC route, and the digest of the whole
// replica it planned on (replicaDigest), so that the monitor sees whether every robot planned on
// the same partition.
struct Plan {
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::uint32_t robot_id = 0;
  std::vector<std::int32_t> subarea_cells;  // cell indices, ascending
  std::vector<MiniCell> route;              // mini-cells in driving order, starting at the start
  std::uint64_t replica_digest = 0;
  friend bool operator==(const Plan&, const Plan&) = default;
};

// Where a robot is along the route of its Plan of the same epoch.
struct Progress {
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::uint32_t robot_id = 0;
  std::uint32_t mini_cells_covered = 0;  // route[0 .. mini_cells_covered) are driven
  MiniCell current;                      // route[mini_cells_covered - 1]
  friend bool operator==(const Progress&, const Progress&) = default;
};

// The monitor's summary of the fleet; the per-robot vectors are parallel (index i is robot
// robot_ids[i]).
struct CoverageState {
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::vector<std::uint32_t> robot_ids;
  std::vector<bool> alive;
  std::vector<std::uint8_t> state;
  std::vector<std::uint32_t> cells;
  std::vector<std::uint32_t> mini_cells_covered;
  double coverage_fraction = 0.0;
  std::uint32_t overlap = 0;
  double ratio = 0.0;
  bool replicas_agree = false;
  friend bool operator==(const CoverageState&, const CoverageState&) = default;
};

// A robot stopped for re-planning epoch `epoch` after the deaths in `dead_ids` (replan.hpp).
struct ReplanAck {
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::uint32_t robot_id = 0;
  std::vector<std::uint32_t> dead_ids;  // ascending
  std::uint32_t route_epoch = 0;
  bool planning_complete = false;
  std::uint32_t applied_turns = 0;
  std::uint32_t mini_cells_covered = 0;
  friend bool operator==(const ReplanAck&, const ReplanAck&) = default;
};

// The coordinator's decision for epoch `epoch` (replan.hpp); cuts parallel to participant_ids,
// dead_progress to dead_ids.
struct ReplanCommit {
  std::uint64_t mission_hash = 0;
  std::uint32_t epoch = 0;
  std::uint32_t coordinator_id = 0;
  std::vector<std::uint32_t> dead_ids;
  std::vector<std::uint32_t> participant_ids;
  bool execution = false;
  std::uint32_t keep_turns = 0;
  std::vector<std::uint32_t> cuts;
  std::vector<std::uint32_t> dead_progress;
  // commitDigest of the commit this one follows (of epoch - 1); 0 for epoch 1. Commits form a
  // tree: two coordinators that could not hear each other (a partition) commit siblings, and
  // their later commits follow their own branches (replan.hpp, "Partitions").
  std::uint64_t parent = 0;
  friend bool operator==(const ReplanCommit&, const ReplanCommit&) = default;
};

// A digest of every field of `commit` (FNV-1a over them in order), never 0: what a later
// commit names as its parent.
std::uint64_t commitDigest(const ReplanCommit& commit);

// Of two commits for one epoch, the one every robot (and the monitor) keeps: the smaller dead
// set (more robots kept), then the lower coordinator (replan.hpp, "Conflicts", "Partitions").
bool commitWins(const ReplanCommit& a, const ReplanCommit& b);

// Any message a robot receives, as queued by a transport for the robot's one thread.
using Message = std::variant<Heartbeat, NodeChoice, ReplicaDigest, Plan, Progress, ReplanAck, ReplanCommit>;

}  // namespace dodge::agent
