#pragma once
// The monitor's picture of the fleet, built only from what robots publish (Heartbeat, Plan,
// Progress) and time: who is alive, what each robot planned, how far it has driven, and the
// fleet's coverage, overlap and balance. No DDS in here: dodge-monitor feeds it the messages it
// receives and publishes coverageState().
//
// Messages arrive over the network, so each is checked before it touches anything; a bad one is
// counted by reason, logged the first time its reason is seen, and dropped. Delivery may repeat
// or reorder messages: a repeated plan, an older progress or an older heartbeat is ignored
// without counting it as bad.
//
// Progress comes at the robots' driving rate (tens of messages a second per robot), so the
// driven mini-cells are kept as a count grid updated by each advance, and the plan metrics are
// recomputed only when a plan changes.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/agent/messages.hpp"
#include "dodge/agent/reason_counter.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/map/cell_grid.hpp"

namespace dodge::monitor {

using Clock = std::chrono::steady_clock;

// Why a message was dropped.
enum class MonitorRejection {
  unknown_robot,     // robot_id is not in the mission
  other_mission,     // mission_hash differs from ours
  bad_heartbeat,     // a state no robot sends about itself
  stale_epoch,       // a plan or progress of an epoch older than the robot's current plan
  bad_plan,          // subarea or route breaks a rule of a well-formed STC plan
  conflicting_plan,  // a different plan for the epoch the robot already has a plan of
  bad_progress,      // mini_cells_covered off the route, or `current` not where it says
};
inline constexpr int kMonitorRejectionKinds = 7;
std::string_view toString(MonitorRejection reason);  // "unknown robot", ...
std::string jsonKey(MonitorRejection reason);        // "unknown_robot", ...

// "joining", "planning", "executing", "done", "leaving", "dead", or "state N" for others.
std::string_view stateName(std::uint8_t state);

// What the monitor knows of one robot.
struct RobotView {
  int id = 0;
  map::Cell start;
  // From heartbeats.
  bool heard = false;
  Clock::time_point last_heard{};
  std::uint8_t state = agent::heartbeat_state::kJoining;  // the last heartbeat's
  std::uint64_t incarnation = 0;
  std::uint64_t previous_incarnation = 0;  // the one before the last restart, if any
  std::uint64_t sequence_number = 0;
  int restarts = 0;  // incarnation changes seen
  // From plans and progress.
  bool has_plan = false;
  agent::Plan plan;              // the newest accepted plan (epoch, cells, route, digest)
  std::uint32_t covered = 0;     // route[0 .. covered) driven, from the newest progress
  agent::MiniCell current;       // route[covered - 1] once covered > 0
  // The newest progress of an epoch whose plan has not arrived yet: plans and progress travel
  // on different topics, so a progress may overtake its plan. Checked and applied with the plan.
  std::optional<agent::Progress> early;
  // From re-planning commits (replan.hpp): declared dead by the fleet, when the monitor learned
  // it, and how long after the robot's last heartbeat here that was (detection latency).
  bool dead = false;
  Clock::time_point declared{};
  double detection_s = 0.0;
  bool came_back = false;  // heard again after it was declared dead (it takes no cells)
  // Mini-cells driven on routes an accepted newer plan replaced (the timeline counts all).
  std::uint32_t driven_before = 0;
  // Per mini-cell of plan.route: 1 where someone had driven it already when the plan arrived (a
  // re-plan's way over covered ground to the robot's new cells). FleetView::transitMiniCells.
  std::vector<std::uint8_t> pre_driven;
};

// What happened when, for the report's timeline.
struct TimelineEvent {
  enum class Kind { heard, planned, declared_dead, replan_committed, new_route, finished };
  Clock::time_point at{};
  int robot = 0;  // the robot's id (for replan_committed: the coordinator's)
  Kind kind = Kind::heard;
  std::uint32_t epoch = 0;
};
std::string_view toString(TimelineEvent::Kind kind);  // "heard", "planned", "declared dead", ...

// Mini-cells a robot has driven, all its routes together, at a moment (at most one sample per
// robot every 100 ms, and each route's end).
struct DriveSample {
  Clock::time_point at{};
  std::size_t robot_index = 0;
  std::uint32_t driven = 0;
};

// One re-planning epoch as the monitor saw it.
struct ReplanView {
  agent::ReplanCommit commit;
  Clock::time_point committed{};
  // From the commit to the last participant's new plan; nullopt until all have come.
  std::optional<double> replan_s;
  // Not on the winning branch of commits: a coordinator that could not hear the others (the
  // losing side of a partition) committed it, and the fleet follows another.
  bool superseded = false;
};

// What the monitor's secured DDS node refused (agent::SecurityRefusals), for the report.
struct SecurityView {
  bool on = false;                           // the mission has a security section
  std::uint64_t refused_participants = 0;    // authentication failed
  std::uint64_t refused_messages = 0;        // spoke for another robot than the writer's certificate
  std::string refused_messages_by_topic = "0";
};

class FleetView {
 public:
  // `mission` must outlive the view. Robots are those of the mission, in its (id) order.
  FleetView(const config::Mission& mission, std::uint64_t mission_hash);

  void onHeartbeat(const agent::Heartbeat& message, Clock::time_point now);
  void onPlan(const agent::Plan& message, Clock::time_point now);
  void onProgress(const agent::Progress& message, Clock::time_point now);
  void onCommit(const agent::ReplanCommit& message, Clock::time_point now);
  const std::vector<ReplanView>& replans() const { return replans_; }
  const std::vector<TimelineEvent>& events() const { return events_; }
  const std::vector<DriveSample>& driveSamples() const { return samples_; }

  const config::Mission& mission() const { return *mission_; }
  std::uint64_t missionHash() const { return mission_hash_; }
  const std::vector<RobotView>& robots() const { return robots_; }

  // Heard within timing.dead_after_ms before `now`.
  bool alive(const RobotView& robot, Clock::time_point now) const;
  // The state CoverageState reports: the last heartbeat's, except kDeadDeclared for a robot
  // that went silent without saying it was leaving.
  std::uint8_t reportedState(const RobotView& robot, Clock::time_point now) const;
  int aliveCount(Clock::time_point now) const;
  int plannedCount() const;
  // When the first message was accepted (the start of the mission as the monitor saw it).
  std::optional<Clock::time_point> firstAccepted() const { return first_accepted_; }
  // When the latest message was accepted.
  std::optional<Clock::time_point> lastAccepted() const { return last_accepted_; }

  // Coverage: the union of every robot's driven prefix of its current route, in mini-cells. A
  // plan replaced by a newer epoch takes its driven prefix with it (its progress restarts).
  int coverableMiniCells() const { return 4 * mission_->grid.freeCount(); }
  int coveredMiniCells() const { return covered_mini_cells_; }
  double coverageFraction() const;
  bool complete() const { return covered_mini_cells_ == coverableMiniCells(); }
  // How many robots drove mini-cell `m` along their current routes (0 outside the grid).
  int driveCount(map::MiniCell m) const;
  // Mini-cells driven twice or more (a re-plan after a death, a partition's two sides): the
  // fleet's double coverage. Each is either transit (below) or a cell that a robot the fleet
  // had declared dead drove after the fleet last heard its progress, while another drove it too.
  int multiplyDrivenMiniCells() const;
  // Of `robot`'s current route, the driven mini-cells that were covered already when its plan
  // arrived: its way over covered ground (a re-plan's transit to its new cells).
  int transitMiniCells(const RobotView& robot) const;
  // transitMiniCells over every robot.
  int transitMiniCells() const;
  // The index of the robot that drove mini-cell `m` first, on any of its routes; -1 for none.
  int firstDriver(map::MiniCell m) const;
  // Every robot has said it is done, or has driven its whole route.
  bool allFinished() const;

  // Of the current plans (plan::computeMetrics): r_o of eq. (4) in cells, and Max / Ideal Max,
  // which is 0 until every robot has a plan.
  int overlap() const { return overlap_; }
  double ratio() const { return ratio_; }
  // The newest epoch of any accepted plan (0 before any).
  std::uint32_t epoch() const { return newest_epoch_; }
  // Every robot of the mission has a plan of the newest epoch, all with one replica digest.
  bool replicasAgree() const { return replicas_agree_; }

  agent::CoverageState coverageState(Clock::time_point now) const;

  std::uint64_t rejected(MonitorRejection reason) const { return rejected_[reason]; }
  std::uint64_t rejectedTotal() const { return rejected_.total(); }
  const agent::ReasonCounter<MonitorRejection, kMonitorRejectionKinds>& rejections() const { return rejected_; }
  int restarts() const;  // over all robots

  // The monitor's node sets what security refused; the report shows it.
  void setSecurity(SecurityView security) { security_ = std::move(security); }
  const SecurityView& security() const { return security_; }

  // Where log lines go (each starts with "monitor: "); none by default.
  void setLogSink(std::function<void(std::string_view)> sink) { log_ = std::move(sink); }

 private:
  // The robot's index for a message that passed the common checks, or -1 (counted) otherwise.
  int admit(std::uint64_t mission_hash, std::uint32_t robot_id, const char* what);
  void reject(MonitorRejection reason, const std::string& detail);
  // Empty when `plan` is a well-formed plan of robot `index`, else what is wrong with it.
  std::string planProblem(const agent::Plan& plan, int index) const;
  std::string progressProblem(const agent::Progress& progress, const RobotView& robot) const;
  void notePlanChange(Clock::time_point now);
  // Robots' dead flags and replans_' superseded flags from the winning branch of commits.
  void followWinningBranch(Clock::time_point now);
  // Adds (+1) or removes (-1) route[from .. to) of `robot` in the drive counts.
  void drive(const RobotView& robot, std::uint32_t from, std::uint32_t to, int delta);
  std::size_t miniIndex(agent::MiniCell m) const;
  void accepted(Clock::time_point now);

  const config::Mission* mission_;
  std::uint64_t mission_hash_;
  std::vector<RobotView> robots_;
  std::vector<std::uint8_t> drive_counts_;  // per mini-cell, row-major: robots that drove it
  std::vector<int> first_driver_;           // per mini-cell: robot index, -1 before anyone drove it
  int covered_mini_cells_ = 0;              // mini-cells with a non-zero drive count
  int overlap_ = 0;
  double ratio_ = 0.0;
  std::uint32_t newest_epoch_ = 0;
  bool replicas_agree_ = false;
  std::optional<Clock::time_point> first_accepted_;
  std::optional<Clock::time_point> last_accepted_;
  agent::ReasonCounter<MonitorRejection, kMonitorRejectionKinds> rejected_;
  std::function<void(std::string_view)> log_;
  SecurityView security_;
  std::vector<ReplanView> replans_;
  std::vector<TimelineEvent> events_;
  std::vector<DriveSample> samples_;
  std::vector<Clock::time_point> last_sample_;  // per robot index
};

}  // namespace dodge::monitor
