#include "dodge/agent/replan.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>
#include <string>

#include "dodge/map/cell_graph.hpp"
#include "dodge/plan/balance.hpp"

namespace dodge::agent {

namespace {

// A commit names only robots of the mission (checked on receipt); anything else is a bug.
int missionIndex(const config::Mission& mission, std::uint32_t id) {
  const int k = config::robotIndex(mission, id);
  if (k < 0) throw std::invalid_argument("replan: robot " + std::to_string(id) + " is not in the mission");
  return k;
}

}  // namespace

map::CellId cellAfter(const std::vector<map::MiniCell>& route, std::uint32_t steps, int cols) {
  const map::MiniCell& m = route.at(std::max<std::uint32_t>(steps, 1) - 1);
  return (m.row / 2) * cols + m.col / 2;
}

EpochProblem missionProblem(const config::Mission& mission) {
  EpochProblem p;
  p.grid = std::make_shared<const map::CellGrid>(mission.grid);
  for (const auto& r : mission.robots) {  // sorted by id
    p.ids.push_back(r.id);
    p.starts.push_back(mission.grid.id(r.cell));
  }
  p.claims.resize(p.ids.size());
  setBlocks(p, config::blockSize(mission));
  return p;
}

void setBlocks(EpochProblem& problem, int block) {
  problem.block = block;
  problem.blocks = block > 1 ? std::make_shared<const plan::BlockGrid>(*problem.grid, block) : nullptr;
}

policy::CoverageEnv epochReplica(const EpochProblem& problem, policy::EnvConfig config) {
  config.training_horizon = false;
  if (!problem.blocks) return policy::CoverageEnv(problem.grid, problem.starts, problem.ids, config);
  config.shared_starts = true;  // robots near each other may start in one block
  return policy::CoverageEnv(problem.blocks->coarseShared(), problem.blocks->blocksOf(problem.starts), problem.ids, config);
}

plan::Partition epochPartition(const EpochProblem& problem, const policy::CoverageEnv& replica, const plan::PostPass& pass) {
  plan::Partition partition = replica.partition();
  if (problem.blocks) partition = plan::projectBlocks(*problem.blocks, problem.starts, partition).partition;
  plan::runPostPass(*problem.grid, problem.starts, partition, pass);
  return partition;
}

FleetLedger::FleetLedger(const config::Mission& mission)
    : mission_(&mission),
      assignments_(mission.robots.size()),
      covered_(static_cast<std::size_t>(mission.grid.size()), 0) {}

void FleetLedger::recordPlan(const EpochProblem& problem, const std::vector<std::vector<map::CellId>>& subareas) {
  for (std::size_t k = 0; k < problem.ids.size(); ++k) {
    Assignment& a = assignments_[static_cast<std::size_t>(missionIndex(*mission_, static_cast<std::uint32_t>(problem.ids[k])))];
    a.epoch = problem.epoch;
    a.subarea = subareas[k];
    std::sort(a.subarea.begin(), a.subarea.end());
    a.route = route::buildStcRoute(mission_->grid, a.subarea, problem.starts[k]);
  }
}

void FleetLedger::markCovered(const std::vector<map::MiniCell>& route, std::uint32_t steps) {
  // A cell counts as covered once all four of its mini-cells are driven.
  std::vector<int> driven(covered_.size(), 0);
  const auto n = std::min<std::size_t>(steps, route.size());
  const int cols = mission_->grid.cols();
  for (std::size_t k = 0; k < n; ++k) {
    const map::CellId c = (route[k].row / 2) * cols + route[k].col / 2;
    if (++driven[static_cast<std::size_t>(c)] == 4) covered_[static_cast<std::size_t>(c)] = 1;
  }
}

std::vector<int> FleetLedger::neighboursOf(const std::vector<int>& dead) const {
  const map::CellGraph graph(mission_->grid);
  std::vector<std::uint8_t> near(static_cast<std::size_t>(graph.size()), 0);  // dead cells and their neighbours
  for (const int d : dead) {
    for (const map::CellId c : assignments_[static_cast<std::size_t>(d)].subarea) {
      near[static_cast<std::size_t>(c)] = 1;
      for (const map::CellId n : graph.neighbours(c)) {
        if (n != map::kNoCell) near[static_cast<std::size_t>(n)] = 1;
      }
    }
  }
  std::vector<int> out;
  for (int r = 0; r < robots(); ++r) {
    if (std::find(dead.begin(), dead.end(), r) != dead.end()) continue;
    const auto& cells = assignments_[static_cast<std::size_t>(r)].subarea;
    if (std::any_of(cells.begin(), cells.end(), [&](map::CellId c) { return near[static_cast<std::size_t>(c)] != 0; }))
      out.push_back(r);
  }
  return out;
}

namespace {

// The shortest path over the free cells of `graph` from the cells of piece `lost` to a cell of
// a reached piece, ending there; empty when there is none.
std::vector<map::CellId> bridge(const map::CellGraph& graph, const std::vector<int>& piece,
                                const std::vector<std::uint8_t>& reached_piece, int lost) {
  const auto n = static_cast<std::size_t>(graph.size());
  std::vector<map::CellId> from(n, -2);
  std::deque<map::CellId> queue;
  for (map::CellId c = 0; c < graph.size(); ++c) {
    if (piece[static_cast<std::size_t>(c)] == lost) {
      from[static_cast<std::size_t>(c)] = -1;
      queue.push_back(c);
    }
  }
  while (!queue.empty()) {
    const map::CellId c = queue.front();
    queue.pop_front();
    for (const map::CellId nb : graph.neighbours(c)) {
      if (nb == map::kNoCell || from[static_cast<std::size_t>(nb)] != -2) continue;
      from[static_cast<std::size_t>(nb)] = c;
      const int p = piece[static_cast<std::size_t>(nb)];
      if (p >= 0 && reached_piece[static_cast<std::size_t>(p)]) {
        std::vector<map::CellId> path;
        for (map::CellId at = nb; at >= 0; at = from[static_cast<std::size_t>(at)]) path.push_back(at);
        return path;
      }
      queue.push_back(nb);
    }
  }
  return {};
}

}  // namespace

std::shared_ptr<const map::CellGrid> FleetLedger::regionGrid(std::vector<std::uint8_t> in_region,
                                                             const std::vector<map::CellId>& starts) const {
  const map::CellGrid& g = mission_->grid;
  const map::CellGraph graph(g);
  const auto n = static_cast<std::size_t>(g.size());
  for (const map::CellId s : starts) in_region[static_cast<std::size_t>(s)] = 1;
  // Label the region's pieces (its cells are free cells of the map); pieces holding a start are
  // "reached"; join the first lost one to a reached one, until none is lost.
  std::vector<int> piece;
  while (true) {
    const int pieces = graph.components(in_region, piece);
    std::vector<std::uint8_t> reached_piece(static_cast<std::size_t>(pieces), 0);
    for (const map::CellId s : starts) reached_piece[static_cast<std::size_t>(piece[static_cast<std::size_t>(s)])] = 1;
    int lost = -1;
    for (int p = 0; p < pieces && lost < 0; ++p) {
      if (!reached_piece[static_cast<std::size_t>(p)]) lost = p;
    }
    if (lost < 0) break;
    const std::vector<map::CellId> path = bridge(graph, piece, reached_piece, lost);
    if (path.empty()) throw std::invalid_argument("replan: freed cells that no participant can reach");
    for (const map::CellId c : path) in_region[static_cast<std::size_t>(c)] = 1;
  }
  std::vector<std::uint8_t> blocked(n);
  for (std::size_t c = 0; c < n; ++c) blocked[c] = in_region[c] ? 0 : 1;
  return std::make_shared<const map::CellGrid>(g.rows(), g.cols(), std::move(blocked), g.geometry());
}

void FleetLedger::freeCells(const std::vector<int>& dead, const std::vector<std::uint8_t>& participant, bool execution,
                            std::vector<std::uint8_t>& region) const {
  const auto isDead = [&](int index) { return std::find(dead.begin(), dead.end(), index) != dead.end(); };
  std::vector<std::uint8_t> kept(covered_.size(), 0);
  for (int r = 0; r < robots(); ++r) {
    if (isDead(r) || participant[static_cast<std::size_t>(r)]) continue;
    for (const map::CellId c : assignments_[static_cast<std::size_t>(r)].subarea) kept[static_cast<std::size_t>(c)] = 1;
  }
  for (int r = 0; r < robots(); ++r) {
    const bool freed = isDead(r) || (execution && participant[static_cast<std::size_t>(r)]);
    if (!freed) continue;
    for (const map::CellId c : assignments_[static_cast<std::size_t>(r)].subarea) {
      if (!covered_[static_cast<std::size_t>(c)] && !kept[static_cast<std::size_t>(c)]) region[static_cast<std::size_t>(c)] = 1;
    }
  }
}

void FleetLedger::placeParticipants(const ReplanCommit& commit, EpochProblem& next) const {
  const int cols = mission_->grid.cols();
  std::vector<map::CellId> used;
  for (std::size_t k = 0; k < commit.participant_ids.size(); ++k) {
    const auto& route = assignments_[static_cast<std::size_t>(missionIndex(*mission_, commit.participant_ids[k]))].route.waypoints;
    // Where it stopped; two robots on one cell: the later one takes the last cell before it on its route.
    std::uint32_t steps = std::max<std::uint32_t>(commit.cuts[k], 1);
    map::CellId at = cellAfter(route, steps, cols);
    while (std::find(used.begin(), used.end(), at) != used.end() && steps > 1) at = cellAfter(route, --steps, cols);
    for (std::uint32_t s = commit.cuts[k]; std::find(used.begin(), used.end(), at) != used.end() && s < route.size();)
      at = cellAfter(route, ++s, cols);
    used.push_back(at);
    next.ids.push_back(static_cast<int>(commit.participant_ids[k]));
    next.starts.push_back(at);
  }
  next.claims.resize(next.ids.size());
}

void FleetLedger::keepChoices(const ReplanCommit& commit, const std::vector<int>& dead, const EpochProblem& latest,
                              const std::vector<std::pair<int, int>>& latest_log, EpochProblem& next) const {
  std::vector<int> latest_to_next(latest.ids.size(), -1);
  for (std::size_t k = 0; k < latest.ids.size(); ++k) {
    const int index = missionIndex(*mission_, static_cast<std::uint32_t>(latest.ids[k]));
    if (std::find(dead.begin(), dead.end(), index) != dead.end()) continue;
    latest_to_next[k] = static_cast<int>(next.ids.size());
    next.ids.push_back(latest.ids[k]);
    next.starts.push_back(latest.starts[k]);
    next.claims.push_back(latest.claims[k]);
  }
  const auto keep = std::min<std::size_t>(commit.keep_turns, latest_log.size());
  for (std::size_t t = 0; t < keep; ++t) {
    const auto [robot, cell] = latest_log[t];
    const int to = latest_to_next[static_cast<std::size_t>(robot)];
    if (to >= 0 && cell >= 0) next.claims[static_cast<std::size_t>(to)].push_back(cell);
  }
}

EpochProblem FleetLedger::applyCommit(const ReplanCommit& commit, const EpochProblem& latest,
                                      const std::vector<std::pair<int, int>>& latest_log) {
  std::vector<int> dead;
  for (const auto id : commit.dead_ids) dead.push_back(missionIndex(*mission_, id));
  for (std::size_t k = 0; k < dead.size() && k < commit.dead_progress.size(); ++k) {
    markCovered(assignments_[static_cast<std::size_t>(dead[k])].route.waypoints, commit.dead_progress[k]);
  }
  // Who re-plans, and (planning kind) the latest epoch's cells, which it goes on planning.
  std::vector<std::uint8_t> region(static_cast<std::size_t>(mission_->grid.size()), 0);
  std::vector<std::uint8_t> participant(assignments_.size(), 0);
  if (commit.execution) {
    for (std::size_t k = 0; k < commit.participant_ids.size(); ++k) {
      const int p = missionIndex(*mission_, commit.participant_ids[k]);
      participant[static_cast<std::size_t>(p)] = 1;
      markCovered(assignments_[static_cast<std::size_t>(p)].route.waypoints, commit.cuts.at(k));
    }
  } else {
    for (const int id : latest.ids) {
      const int index = missionIndex(*mission_, static_cast<std::uint32_t>(id));
      if (std::find(dead.begin(), dead.end(), index) == dead.end()) participant[static_cast<std::size_t>(index)] = 1;
    }
    for (map::CellId c = 0; c < latest.grid->size(); ++c) region[static_cast<std::size_t>(c)] = latest.grid->isFree(c) ? 1 : 0;
  }
  freeCells(dead, participant, commit.execution, region);
  for (const int d : dead) assignments_[static_cast<std::size_t>(d)].subarea.clear();

  EpochProblem next;
  next.epoch = commit.epoch;
  if (commit.execution) {
    placeParticipants(commit, next);
  } else {
    keepChoices(commit, dead, latest, latest_log, next);
  }
  next.grid = regionGrid(std::move(region), next.starts);
  // The kept choices of a planning re-plan are blocks of the latest epoch's size; the grid only
  // grew, so they are still free blocks.
  setBlocks(next, commit.execution ? config::blockSize(*mission_) : latest.block);
  return next;
}

}  // namespace dodge::agent
