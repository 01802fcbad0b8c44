#include "dodge/policy/environment.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "dodge/core/error.hpp"

namespace dodge::policy {

const char* toString(TurnOrder order) { return order == TurnOrder::kFewestFreeFirst ? "fewest-free" : "ids"; }

TurnOrder parseTurnOrder(const std::string& text, const std::string& field) {
  if (text == "ids") return TurnOrder::kIds;
  if (text == "fewest-free") return TurnOrder::kFewestFreeFirst;
  throw UsageError(field + ": expected ids or fewest-free, found '" + text + "'");
}

int lookaheadFor(const EnvConfig& c, int rows, int cols) {
  if (c.lookahead_side <= 0) return c.lookahead;
  return std::max(1, (std::max(rows, cols) + c.lookahead_side / 2) / c.lookahead_side);
}

CoverageEnv::CoverageEnv(const map::CellGrid& grid, std::vector<map::CellId> starts, std::vector<int> ids,
                         EnvConfig config)
    : grid_(&grid), graph_(grid), config_(config), starts_(std::move(starts)), ids_(std::move(ids)) {
  config_.lookahead = lookaheadFor(config_, grid.rows(), grid.cols());
  config_.lookahead_side = 0;
  if (config_.shared_starts) {
    std::vector<map::CellId> distinct = starts_;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    plan::validateProblem({&grid, std::move(distinct), 1});
  } else {
    plan::validateProblem({&grid, starts_, 1});
  }
  if (ids_.size() != starts_.size()) {
    throw PlanningError("environment: " + std::to_string(starts_.size()) + " starts but " + std::to_string(ids_.size()) + " ids");
  }
  const bool wide = config_.wide_teams && static_cast<int>(ids_.size()) > config_.max_robots;
  std::vector<int> sorted_ids = ids_;
  std::sort(sorted_ids.begin(), sorted_ids.end());
  if (const auto twice = std::adjacent_find(sorted_ids.begin(), sorted_ids.end()); twice != sorted_ids.end()) {
    throw PlanningError("environment: robot id " + std::to_string(*twice) + " is repeated");
  }
  for (std::size_t k = 0; k < ids_.size(); ++k) {
    const int id = ids_[k];
    if (id < 0 || (!wide && id >= config_.max_robots)) {
      throw PlanningError("environment: robot " + std::to_string(k) + ": id " + std::to_string(id) +
                          " is outside [0, " + std::to_string(config_.max_robots) + ") (C_l, the policy's capacity)");
    }
  }
  const auto m = starts_.size();
  const auto n = static_cast<std::size_t>(cells());
  order_.resize(m);
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return ids_[static_cast<std::size_t>(a)] < ids_[static_cast<std::size_t>(b)]; });

  // w of eq. (3): sum of 1 / (geodesic distance + 1) over robots, scaled so the largest is 1.
  apf_.assign(n, 0.0F);
  if (config_.use_apf) {
    std::vector<double> sum(n, 0.0);
    std::vector<int> dist;
    std::vector<map::CellId> queue;
    for (map::CellId s : starts_) {
      graph_.distances(std::span<const map::CellId>(&s, 1), {}, dist, queue);
      for (std::size_t c = 0; c < n; ++c) {
        if (dist[c] != map::kUnreachable) sum[c] += 1.0 / (dist[c] + 1.0);
      }
    }
    const double top = *std::max_element(sum.begin(), sum.end());
    for (std::size_t c = 0; c < n; ++c) apf_[c] = top > 0.0 ? static_cast<float>(sum[c] / top) : 0.0F;
  }

  if (wide) assignSlots();
  member_.assign(m * n, 0);
  holders_.assign(n, 0);
  chosen_.assign(m, {});
  uncovered_ = grid.freeCount();
  for (std::size_t k = 0; k < m; ++k) applyCell(static_cast<int>(k), starts_[k]);
  const int remaining = grid.freeCount() - static_cast<int>(m);
  horizon_ = (remaining + static_cast<int>(m) - 1) / static_cast<int>(m);
  done_ = config_.training_horizon ? horizon_ == 0 : fullCoverage();
  bfs_depth_.assign(n, -1);
  seen_.assign(n, 0);
  orderRestOfRound();
}

CoverageEnv::CoverageEnv(std::shared_ptr<const map::CellGrid> grid, std::vector<map::CellId> starts, std::vector<int> ids,
                         EnvConfig config)
    : CoverageEnv(*grid, std::move(starts), std::move(ids), config) {
  owned_grid_ = std::move(grid);
}

void CoverageEnv::assignSlots() {
  const auto m = starts_.size();
  const auto cl = static_cast<std::size_t>(config_.max_robots);
  slot_.assign(m * m, -1);
  std::vector<std::pair<long long, std::size_t>> near(m);
  std::vector<std::size_t> seen;
  for (std::size_t r = 0; r < m; ++r) {
    const map::Cell a = grid_->cell(starts_[r]);
    for (std::size_t k = 0; k < m; ++k) {
      const map::Cell b = grid_->cell(starts_[k]);
      const long long dr = a.row - b.row, dc = a.col - b.col;
      near[k] = {k == r ? -1 : dr * dr + dc * dc, k};  // itself first
    }
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(cl), near.end());
    seen.clear();
    for (std::size_t j = 0; j < cl; ++j) seen.push_back(near[j].second);
    std::sort(seen.begin(), seen.end(), [&](std::size_t x, std::size_t y) { return ids_[x] < ids_[y]; });
    for (std::size_t j = 0; j < cl; ++j) slot_[r * m + seen[j]] = static_cast<int>(j);
  }
}

void CoverageEnv::nodeFeatures(int robot, int node, std::span<float> out) const {
  std::fill(out.begin(), out.end(), 0.0F);
  if (node == lazyNode()) return;  // the lazy node's features are all zero
  const map::Cell c = grid_->cell(node);
  const map::Cell g = grid_->cell(start(robot));
  const float scale = 1.0F / static_cast<float>(std::max(grid_->rows(), grid_->cols()));
  out[0] = static_cast<float>(c.col - g.col) * scale;
  out[1] = static_cast<float>(c.row - g.row) * scale;
  out[2] = apf_[static_cast<std::size_t>(node)];
  if (grid_->blocked(node)) {
    out[static_cast<std::size_t>(kPositionFeatures + config_.max_robots)] = 1.0F;
    return;
  }
  if (holders_[static_cast<std::size_t>(node)] == 0) return;
  const auto m = static_cast<std::size_t>(robots());
  for (int k = 0; k < robots(); ++k) {
    if (!holds(k, node)) continue;
    const int slot = slot_.empty() ? id(k) : slot_[static_cast<std::size_t>(robot) * m + static_cast<std::size_t>(k)];
    out[static_cast<std::size_t>(kPositionFeatures + (slot < 0 ? config_.max_robots : slot))] = 1.0F;
  }
}

void CoverageEnv::features(int robot, std::span<float> out) const {
  const auto f = static_cast<std::size_t>(featureDim());
  if (out.size() != static_cast<std::size_t>(nodes()) * f) throw std::invalid_argument("features: buffer is not nodes x featureDim");
  for (int node = 0; node < nodes(); ++node) nodeFeatures(robot, node, out.subspan(static_cast<std::size_t>(node) * f, f));
}

void CoverageEnv::candidates(int robot, std::vector<int>& out) const {
  out.clear();
  for (map::CellId c = 0; c < cells(); ++c) {
    if (!grid_->isFree(c) || holds(robot, c)) continue;
    for (map::CellId nb : graph_.neighbours(c)) {
      if (nb != map::kNoCell && holds(robot, nb)) {
        out.push_back(c);
        break;
      }
    }
  }
}

void CoverageEnv::potentialNodes(int robot, int cell, std::vector<int>& out) const {
  out.clear();
  std::size_t head = 0;
  bfs_queue_.clear();
  bfs_queue_.push_back(cell);
  bfs_depth_[static_cast<std::size_t>(cell)] = 0;
  while (head < bfs_queue_.size()) {
    const int u = bfs_queue_[head++];
    const int du = bfs_depth_[static_cast<std::size_t>(u)];
    if (du == config_.lookahead) continue;
    for (map::CellId v : graph_.neighbours(u)) {
      if (v == map::kNoCell || holds(robot, v) || bfs_depth_[static_cast<std::size_t>(v)] != -1) continue;
      bfs_depth_[static_cast<std::size_t>(v)] = du + 1;
      bfs_queue_.push_back(v);
      out.push_back(v);
    }
  }
  for (int v : bfs_queue_) bfs_depth_[static_cast<std::size_t>(v)] = -1;
}

int CoverageEnv::freeCandidates(int robot) const {
  // Scans the robot's own cells' neighbours rather than the grid: a turn costs O(cells) for the
  // whole team.
  if (++stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0U);
    stamp_ = 1;
  }
  int count = 0;
  for (const int c : chosen_[static_cast<std::size_t>(robot)]) {
    for (map::CellId nb : graph_.neighbours(c)) {
      if (nb == map::kNoCell || holders_[static_cast<std::size_t>(nb)] != 0 || !grid_->isFree(nb)) continue;
      unsigned& mark = seen_[static_cast<std::size_t>(nb)];
      if (mark == stamp_) continue;
      mark = stamp_;
      ++count;
    }
  }
  return count;
}

void CoverageEnv::orderRestOfRound() {
  if (config_.turn_order != TurnOrder::kFewestFreeFirst || done_) return;
  order_key_.resize(order_.size());
  for (std::size_t k = static_cast<std::size_t>(turn_); k < order_.size(); ++k) {
    const int r = order_[k];
    const int free = freeCandidates(r);
    order_key_[static_cast<std::size_t>(r)] = free == 0 ? cells() + 1 : free;
  }
  std::sort(order_.begin() + turn_, order_.end(), [&](int a, int b) {
    const int ka = order_key_[static_cast<std::size_t>(a)], kb = order_key_[static_cast<std::size_t>(b)];
    return ka != kb ? ka < kb : ids_[static_cast<std::size_t>(a)] < ids_[static_cast<std::size_t>(b)];
  });
}

void CoverageEnv::applyCell(int robot, map::CellId cell) {
  auto& flag = member_[static_cast<std::size_t>(robot) * static_cast<std::size_t>(cells()) + static_cast<std::size_t>(cell)];
  flag = 1;
  int& h = holders_[static_cast<std::size_t>(cell)];
  if (h == 0) --uncovered_;
  overlap_ += h;  // the new holder pairs with each earlier one
  ++h;
  chosen_[static_cast<std::size_t>(robot)].push_back(cell);
}

bool CoverageEnv::isCandidate(int robot, int node) const {
  if (node < 0 || node >= cells() || !grid_->isFree(node) || holds(robot, node)) return false;
  for (map::CellId nb : graph_.neighbours(node)) {
    if (nb != map::kNoCell && holds(robot, nb)) return true;
  }
  return false;
}

void CoverageEnv::step(int node) {
  if (done_) throw std::invalid_argument("step: the episode has ended");
  const int robot = currentRobot();
  if (node != lazyNode()) {
    if (!isCandidate(robot, node)) {
      throw std::invalid_argument("step: robot " + std::to_string(id(robot)) + ": node " + std::to_string(node) +
                                  " is not one of its candidates");
    }
    applyCell(robot, node);
  }
  advanceTurn();
}

void CoverageEnv::claim(int robot, map::CellId cell) {
  if (robot < 0 || robot >= robots() || !isCandidate(robot, cell)) {
    throw std::invalid_argument("claim: robot index " + std::to_string(robot) + ": cell " + std::to_string(cell) +
                                " is not one of its candidates");
  }
  applyCell(robot, cell);
  if (!config_.training_horizon && fullCoverage()) done_ = true;
  orderRestOfRound();
}

void CoverageEnv::advanceTurn() {
  if (!config_.training_horizon && fullCoverage()) {
    done_ = true;
    return;
  }
  if (++turn_ == robots()) {
    turn_ = 0;
    ++round_;
    if (config_.training_horizon && round_ > horizon_) done_ = true;
  }
  orderRestOfRound();
}

plan::Partition CoverageEnv::partition() const {
  plan::Partition p;
  p.subareas.resize(starts_.size());
  for (int k = 0; k < robots(); ++k) {
    auto& cells_k = p.subareas[static_cast<std::size_t>(k)].cells;
    cells_k = chosen_[static_cast<std::size_t>(k)];
    std::sort(cells_k.begin(), cells_k.end());
  }
  return p;
}

}  // namespace dodge::policy
