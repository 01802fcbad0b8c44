#include "dodge/monitor/fleet_view.hpp"

#include <algorithm>
#include <cstdlib>

#include "dodge/plan/metrics.hpp"

namespace dodge::monitor {

namespace hs = agent::heartbeat_state;

std::string_view toString(MonitorRejection reason) {
  switch (reason) {
    case MonitorRejection::unknown_robot: return "unknown robot";
    case MonitorRejection::other_mission: return "other mission";
    case MonitorRejection::bad_heartbeat: return "bad heartbeat";
    case MonitorRejection::stale_epoch: return "stale epoch";
    case MonitorRejection::bad_plan: return "bad plan";
    case MonitorRejection::conflicting_plan: return "conflicting plan";
    case MonitorRejection::bad_progress: return "bad progress";
  }
  return "?";
}

std::string jsonKey(MonitorRejection reason) {
  std::string key(toString(reason));
  std::replace(key.begin(), key.end(), ' ', '_');
  return key;
}

std::string_view toString(TimelineEvent::Kind kind) {
  switch (kind) {
    case TimelineEvent::Kind::heard: return "heard";
    case TimelineEvent::Kind::planned: return "planned";
    case TimelineEvent::Kind::declared_dead: return "declared dead";
    case TimelineEvent::Kind::replan_committed: return "re-plan committed";
    case TimelineEvent::Kind::new_route: return "new route";
    case TimelineEvent::Kind::finished: return "finished";
  }
  return "event";
}

std::string_view stateName(std::uint8_t state) {
  switch (state) {
    case hs::kJoining: return "joining";
    case hs::kPlanning: return "planning";
    case hs::kExecuting: return "executing";
    case hs::kDone: return "done";
    case hs::kLeaving: return "leaving";
    case hs::kDeadDeclared: return "dead";
    default: return "unknown state";
  }
}

namespace {

std::string str(agent::MiniCell m) { return "(" + std::to_string(m.row) + ", " + std::to_string(m.col) + ")"; }

map::CellId cellOf(const map::CellGrid& grid, agent::MiniCell m) { return grid.id(map::Cell{m.row / 2, m.col / 2}); }

bool adjacent(agent::MiniCell a, agent::MiniCell b) { return std::abs(a.row - b.row) + std::abs(a.col - b.col) == 1; }

// Empty when every subarea cell is a free cell of the grid, ascending and distinct.
std::string subareaProblem(const map::CellGrid& grid, const std::vector<std::int32_t>& cells) {
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const std::int32_t c = cells[k];
    const std::string at = "subarea_cells[" + std::to_string(k) + "] = " + std::to_string(c);
    if (c < 0 || c >= grid.size()) return at + ": not a cell of the grid (0.." + std::to_string(grid.size() - 1) + ")";
    if (grid.blocked(c)) return at + ": a blocked cell";
    if (k > 0 && c <= cells[k - 1]) return at + ": not above the cell before it (cells must ascend)";
  }
  return {};
}

// Empty when `route` is a walk over every mini-cell of the subarea (`in_subarea` per cell)
// exactly once, by 4-neighbour steps, beginning in cell `start`.
std::string routeProblem(const map::CellGrid& grid, const std::vector<agent::MiniCell>& route,
                         const std::vector<bool>& in_subarea, map::CellId start) {
  std::vector<bool> seen(static_cast<std::size_t>(grid.miniRows() * grid.miniCols()), false);
  for (std::size_t k = 0; k < route.size(); ++k) {
    const agent::MiniCell m = route[k];
    const std::string at = "route[" + std::to_string(k) + "] = " + str(m);
    if (m.row < 0 || m.row >= grid.miniRows() || m.col < 0 || m.col >= grid.miniCols()) {
      return at + ": not a mini-cell of the grid";
    }
    if (!in_subarea[static_cast<std::size_t>(cellOf(grid, m))]) return at + ": outside the subarea";
    const auto index = static_cast<std::size_t>(m.row * grid.miniCols() + m.col);
    if (seen[index]) return at + ": visited twice";
    seen[index] = true;
    if (k > 0 && !adjacent(route[k - 1], m)) return at + ": not a 4-neighbour of route[" + std::to_string(k - 1) + "]";
  }
  if (!route.empty() && start >= 0 && cellOf(grid, route[0]) != start) {
    const map::Cell s = grid.cell(start);
    return "route[0] = " + str(route[0]) + ": not in the start cell (" + std::to_string(s.row) + ", " +
           std::to_string(s.col) + ")";
  }
  return {};
}

}  // namespace

FleetView::FleetView(const config::Mission& mission, std::uint64_t mission_hash)
    : mission_(&mission),
      mission_hash_(mission_hash),
      drive_counts_(static_cast<std::size_t>(mission.grid.miniRows() * mission.grid.miniCols()), 0),
      first_driver_(drive_counts_.size(), -1) {
  for (const auto& r : mission.robots) {
    RobotView view;
    view.id = r.id;
    view.start = r.cell;
    robots_.push_back(view);
  }
  last_sample_.assign(robots_.size(), Clock::time_point{});
}

int FleetView::restarts() const {
  int total = 0;
  for (const auto& r : robots_) total += r.restarts;
  return total;
}

void FleetView::reject(MonitorRejection reason, const std::string& detail) {
  if (rejected_.count(reason) && log_) log_("monitor: dropped (" + std::string(toString(reason)) + "): " + detail);
}

void FleetView::accepted(Clock::time_point now) {
  if (!first_accepted_) first_accepted_ = now;
  last_accepted_ = now;
}

int FleetView::admit(std::uint64_t mission_hash, std::uint32_t robot_id, const char* what) {
  const auto from = [&] { return std::string(what) + " from robot " + std::to_string(robot_id); };
  if (mission_hash != mission_hash_) {
    reject(MonitorRejection::other_mission, from() + ": mission hash " + std::to_string(mission_hash) + ", expected " +
                                                std::to_string(mission_hash_));
    return -1;
  }
  const int index = config::robotIndex(*mission_, robot_id);
  if (index < 0) reject(MonitorRejection::unknown_robot, from() + ": not a robot of " + mission_->source);
  return index;
}

void FleetView::onHeartbeat(const agent::Heartbeat& message, Clock::time_point now) {
  const int index = admit(message.mission_hash, message.robot_id, "heartbeat");
  if (index < 0) return;
  if (message.state > hs::kLeaving) {
    reject(MonitorRejection::bad_heartbeat, "heartbeat from robot " + std::to_string(message.robot_id) + ": state " +
                                                std::to_string(message.state) + ", expected 0..4");
    return;
  }
  RobotView& robot = robots_[static_cast<std::size_t>(index)];
  // The same beat again is a busy robot's beacon (DdsNode::keepBeating: its loop is in a long
  // computation): it is alive now and says nothing new, so only its liveness is taken.
  const bool repeated =
      robot.heard && message.incarnation == robot.incarnation && message.sequence_number == robot.sequence_number;
  if (robot.heard && message.incarnation != robot.incarnation) {
    // A late beat of the incarnation before a restart is old news, not another restart.
    if (robot.restarts > 0 && message.incarnation == robot.previous_incarnation) return;
    robot.previous_incarnation = robot.incarnation;
    ++robot.restarts;
  } else if (robot.heard && message.sequence_number < robot.sequence_number) {
    return;  // overtaken by a newer one
  }
  // Heard after it was declared dead (a stopped process resumed, or a restarted one), even if
  // only to say that it leaves.
  if (robot.dead && !robot.came_back && now > robot.declared) {
    robot.came_back = true;
    if (log_) log_("monitor: robot " + std::to_string(robot.id) + " was declared dead and is heard again: it takes no cells");
  }
  if (!robot.heard) events_.push_back({now, robot.id, TimelineEvent::Kind::heard, message.epoch});
  robot.heard = true;
  robot.incarnation = message.incarnation;
  robot.sequence_number = message.sequence_number;
  if (!repeated) robot.state = message.state;
  robot.last_heard = now;
  accepted(now);
}

std::string FleetView::planProblem(const agent::Plan& plan, int index) const {
  const map::CellGrid& grid = mission_->grid;
  if (std::string p = subareaProblem(grid, plan.subarea_cells); !p.empty()) return p;
  if (plan.route.size() != 4 * plan.subarea_cells.size()) {
    return "route of " + std::to_string(plan.route.size()) + " mini-cells, expected 4 x " +
           std::to_string(plan.subarea_cells.size()) + " cells = " + std::to_string(4 * plan.subarea_cells.size());
  }
  if (plan.route.empty()) return "empty subarea";
  std::vector<bool> in_subarea(static_cast<std::size_t>(grid.size()), false);
  for (const std::int32_t c : plan.subarea_cells) in_subarea[static_cast<std::size_t>(c)] = true;
  // A re-planned route starts where the robot stood when re-planning began.
  const map::CellId start = plan.epoch == 0 ? grid.id(robots_[static_cast<std::size_t>(index)].start) : -1;
  return routeProblem(grid, plan.route, in_subarea, start);
}

void FleetView::onPlan(const agent::Plan& message, Clock::time_point now) {
  const int index = admit(message.mission_hash, message.robot_id, "plan");
  if (index < 0) return;
  RobotView& robot = robots_[static_cast<std::size_t>(index)];
  const auto from = [&] {
    return "plan from robot " + std::to_string(message.robot_id) + " epoch " + std::to_string(message.epoch);
  };
  if (robot.has_plan && message.epoch < robot.plan.epoch) {
    reject(MonitorRejection::stale_epoch, from() + ": its plan of epoch " + std::to_string(robot.plan.epoch) + " is newer");
    return;
  }
  if (robot.has_plan && message == robot.plan) return;  // re-delivered
  if (const std::string problem = planProblem(message, index); !problem.empty()) {
    reject(MonitorRejection::bad_plan, from() + ": " + problem);
    return;
  }
  if (robot.has_plan && message.epoch == robot.plan.epoch) {
    reject(MonitorRejection::conflicting_plan, from() + ": differs from the plan of that epoch already taken in");
    return;
  }
  // What the robot drove on its earlier route stays covered: drive counts only grow.
  if (robot.has_plan) robot.driven_before += robot.covered;
  events_.push_back({now, robot.id, message.epoch == 0 ? TimelineEvent::Kind::planned : TimelineEvent::Kind::new_route,
                     message.epoch});
  robot.has_plan = true;
  robot.plan = message;
  robot.pre_driven.resize(message.route.size());
  for (std::size_t k = 0; k < message.route.size(); ++k) robot.pre_driven[k] = drive_counts_[miniIndex(message.route[k])] > 0;
  robot.covered = 0;
  robot.current = {};
  notePlanChange(now);
  accepted(now);
  if (robot.early && robot.early->epoch <= message.epoch) {
    const agent::Progress early = *robot.early;
    robot.early.reset();
    onProgress(early, now);
  }
}

std::string FleetView::progressProblem(const agent::Progress& progress, const RobotView& robot) const {
  const auto length = robot.plan.route.size();
  if (progress.mini_cells_covered < 1 || progress.mini_cells_covered > length) {
    return "mini_cells_covered " + std::to_string(progress.mini_cells_covered) + ", expected 1.." +
           std::to_string(length) + " (the route's length)";
  }
  const agent::MiniCell expected = robot.plan.route[progress.mini_cells_covered - 1];
  if (!(progress.current == expected)) {
    return "current " + str(progress.current) + ", but route[" + std::to_string(progress.mini_cells_covered - 1) +
           "] is " + str(expected);
  }
  return {};
}

void FleetView::onProgress(const agent::Progress& message, Clock::time_point now) {
  const int index = admit(message.mission_hash, message.robot_id, "progress");
  if (index < 0) return;
  RobotView& robot = robots_[static_cast<std::size_t>(index)];
  const auto from = [&] {
    return "progress from robot " + std::to_string(message.robot_id) + " epoch " + std::to_string(message.epoch);
  };
  if (!robot.has_plan || message.epoch > robot.plan.epoch) {
    const bool newer = !robot.early || message.epoch > robot.early->epoch ||
                       (message.epoch == robot.early->epoch && message.mini_cells_covered > robot.early->mini_cells_covered);
    if (newer) robot.early = message;
    return;
  }
  if (message.epoch < robot.plan.epoch) {
    reject(MonitorRejection::stale_epoch, from() + ": its plan of epoch " + std::to_string(robot.plan.epoch) + " is newer");
    return;
  }
  if (const std::string problem = progressProblem(message, robot); !problem.empty()) {
    reject(MonitorRejection::bad_progress, from() + ": " + problem);
    return;
  }
  if (message.mini_cells_covered <= robot.covered) return;  // overtaken by a newer one
  drive(robot, robot.covered, message.mini_cells_covered, +1);
  robot.covered = message.mini_cells_covered;
  robot.current = message.current;
  const bool finished = robot.covered == robot.plan.route.size();
  if (finished) events_.push_back({now, robot.id, TimelineEvent::Kind::finished, robot.plan.epoch});
  auto& last = last_sample_[static_cast<std::size_t>(index)];
  if (finished || samples_.empty() || now - last >= std::chrono::milliseconds(100)) {
    samples_.push_back({now, static_cast<std::size_t>(index), robot.driven_before + robot.covered});
    last = now;
  }
  accepted(now);
}

std::size_t FleetView::miniIndex(agent::MiniCell m) const {
  return static_cast<std::size_t>(m.row * mission_->grid.miniCols() + m.col);
}

void FleetView::drive(const RobotView& robot, std::uint32_t from, std::uint32_t to, int delta) {
  for (std::uint32_t k = from; k < to; ++k) {
    const std::size_t at = miniIndex(robot.plan.route[k]);
    auto& count = drive_counts_[at];
    if (delta > 0 && first_driver_[at] < 0) first_driver_[at] = static_cast<int>(&robot - robots_.data());
    if (delta > 0 && count++ == 0) ++covered_mini_cells_;
    if (delta < 0 && --count == 0) --covered_mini_cells_;
  }
}

int FleetView::firstDriver(map::MiniCell m) const {
  const map::CellGrid& g = mission_->grid;
  if (m.row < 0 || m.row >= g.miniRows() || m.col < 0 || m.col >= g.miniCols()) return -1;
  return first_driver_[miniIndex(agent::MiniCell{m.row, m.col})];
}

int FleetView::driveCount(map::MiniCell m) const {
  const map::CellGrid& g = mission_->grid;
  if (m.row < 0 || m.row >= g.miniRows() || m.col < 0 || m.col >= g.miniCols()) return 0;
  return drive_counts_[miniIndex(agent::MiniCell{m.row, m.col})];
}

// Plans change a few times per mission, so the partition metrics are recomputed here whole.
// Dead robots' plans are left out: their cells went to others.
void FleetView::notePlanChange(Clock::time_point now) {
  plan::Partition partition;
  newest_epoch_ = 0;
  bool all_planned = true;
  for (const auto& r : robots_) {
    if (r.dead) continue;
    partition.subareas.push_back({std::vector<map::CellId>(r.plan.subarea_cells.begin(), r.plan.subarea_cells.end())});
    if (r.has_plan) newest_epoch_ = std::max(newest_epoch_, r.plan.epoch);
    all_planned = all_planned && r.has_plan;
  }
  const plan::Metrics metrics = plan::computeMetrics(mission_->grid, partition);  // cells checked by planProblem
  overlap_ = metrics.overlap_cells;
  // Re-planned subareas cover only what was left, so the balance is that of the first plan.
  ratio_ = all_planned && replans_.empty() ? metrics.ratio : (replans_.empty() ? 0.0 : ratio_);
  // Robots that planned in the same epoch planned on the same replica.
  replicas_agree_ = all_planned;
  for (const auto& a : robots_) {
    for (const auto& b : robots_) {
      if (a.dead || b.dead || !a.has_plan || !b.has_plan || a.plan.epoch != b.plan.epoch) continue;
      replicas_agree_ = replicas_agree_ && a.plan.replica_digest == b.plan.replica_digest;
    }
  }
  for (auto& replan : replans_) {
    if (replan.replan_s) continue;
    bool all = true;
    for (const auto id : replan.commit.participant_ids) {
      const int k = config::robotIndex(*mission_, id);
      const RobotView& r = robots_[static_cast<std::size_t>(k)];
      all = all && (r.dead || (r.has_plan && r.plan.epoch >= replan.commit.epoch));
    }
    if (all) replan.replan_s = std::chrono::duration<double>(now - replan.committed).count();
  }
}

bool FleetView::alive(const RobotView& robot, Clock::time_point now) const {
  return !robot.dead && robot.heard && now - robot.last_heard < std::chrono::milliseconds(mission_->timing.dead_after_ms);
}

std::uint8_t FleetView::reportedState(const RobotView& robot, Clock::time_point now) const {
  if (robot.dead) return hs::kDeadDeclared;
  if (robot.heard && !alive(robot, now) && robot.state != hs::kLeaving) return hs::kDeadDeclared;
  return robot.state;
}

int FleetView::aliveCount(Clock::time_point now) const {
  return static_cast<int>(std::count_if(robots_.begin(), robots_.end(), [&](const RobotView& r) { return alive(r, now); }));
}

int FleetView::plannedCount() const {
  return static_cast<int>(std::count_if(robots_.begin(), robots_.end(), [](const RobotView& r) { return r.has_plan; }));
}

double FleetView::coverageFraction() const {
  const int coverable = coverableMiniCells();
  return coverable > 0 ? static_cast<double>(covered_mini_cells_) / coverable : 0.0;
}

bool FleetView::allFinished() const {
  return std::all_of(robots_.begin(), robots_.end(), [](const RobotView& r) {
    return r.dead || (r.heard && r.state == hs::kDone) || (r.has_plan && r.covered == r.plan.route.size());
  });
}

void FleetView::onCommit(const agent::ReplanCommit& message, Clock::time_point now) {
  if (message.mission_hash != mission_hash_) {
    reject(MonitorRejection::other_mission, "replan commit epoch " + std::to_string(message.epoch) + ": mission hash " +
                                                std::to_string(message.mission_hash));
    return;
  }
  for (const auto& r : replans_) {
    if (r.commit == message) return;  // re-delivered
  }
  std::vector<int> dead;
  for (const auto id : message.dead_ids) {
    const int k = config::robotIndex(*mission_, id);
    if (k < 0) {
      reject(MonitorRejection::unknown_robot, "replan commit epoch " + std::to_string(message.epoch) + ": dead robot " +
                                                  std::to_string(id) + " is not in the mission");
      return;
    }
    dead.push_back(k);
  }
  replans_.push_back({message, now, std::nullopt});
  events_.push_back({now, static_cast<int>(message.coordinator_id), TimelineEvent::Kind::replan_committed, message.epoch});
  followWinningBranch(now);
  notePlanChange(now);
  accepted(now);
}

void FleetView::followWinningBranch(Clock::time_point now) {
  // From the mission's plan (parent 0), the child that wins (agent::commitWins) at each epoch,
  // as every robot keeps it (replan.hpp, "Partitions"); the rest are superseded.
  for (auto& r : replans_) r.superseded = true;
  std::vector<std::uint8_t> dead(robots_.size(), 0);
  std::vector<std::uint32_t> dead_epoch(robots_.size(), 0);
  std::uint64_t parent = 0;
  while (true) {
    ReplanView* best = nullptr;
    for (auto& r : replans_) {
      if (r.commit.parent == parent && (best == nullptr || agent::commitWins(r.commit, best->commit))) best = &r;
    }
    if (best == nullptr) break;
    best->superseded = false;
    for (const auto id : best->commit.dead_ids) {
      const int k = config::robotIndex(*mission_, id);
      if (k >= 0 && dead[static_cast<std::size_t>(k)] == 0) {
        dead[static_cast<std::size_t>(k)] = 1;
        dead_epoch[static_cast<std::size_t>(k)] = best->commit.epoch;
      }
    }
    parent = agent::commitDigest(best->commit);
  }
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    RobotView& r = robots_[k];
    if (dead[k] != 0 && !r.dead) {
      r.dead = true;
      r.declared = now;
      events_.push_back({now, r.id, TimelineEvent::Kind::declared_dead, dead_epoch[k]});
      r.detection_s = r.heard ? std::chrono::duration<double>(now - r.last_heard).count() : 0.0;
      if (log_) {
        log_("monitor: robot " + std::to_string(r.id) + " declared dead (epoch " + std::to_string(dead_epoch[k]) + ", " +
             std::to_string(r.detection_s) + " s after its last heartbeat)");
      }
    } else if (dead[k] == 0 && r.dead) {
      // Only a superseded branch (the losing side of a partition) had declared it dead.
      r.dead = false;
      if (log_) log_("monitor: robot " + std::to_string(r.id) + " is alive after all: the commit that declared it dead lost");
    }
  }
}

int FleetView::multiplyDrivenMiniCells() const {
  return static_cast<int>(std::count_if(drive_counts_.begin(), drive_counts_.end(), [](std::uint8_t c) { return c >= 2; }));
}

int FleetView::transitMiniCells(const RobotView& robot) const {
  const auto end = robot.pre_driven.begin() + std::min<std::size_t>(robot.covered, robot.pre_driven.size());
  return static_cast<int>(std::count(robot.pre_driven.begin(), end, std::uint8_t{1}));
}

int FleetView::transitMiniCells() const {
  int sum = 0;
  for (const RobotView& r : robots_) sum += transitMiniCells(r);
  return sum;
}


agent::CoverageState FleetView::coverageState(Clock::time_point now) const {
  agent::CoverageState s;
  s.mission_hash = mission_hash_;
  s.epoch = newest_epoch_;
  for (const auto& r : robots_) {
    s.robot_ids.push_back(static_cast<std::uint32_t>(r.id));
    s.alive.push_back(alive(r, now));
    s.state.push_back(reportedState(r, now));
    s.cells.push_back(static_cast<std::uint32_t>(r.plan.subarea_cells.size()));
    s.mini_cells_covered.push_back(r.covered);
  }
  s.coverage_fraction = coverageFraction();
  s.overlap = static_cast<std::uint32_t>(overlap_);
  s.ratio = ratio_;
  s.replicas_agree = replicas_agree_;
  return s;
}

}  // namespace dodge::monitor
