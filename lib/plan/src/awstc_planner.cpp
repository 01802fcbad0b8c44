#include "dodge/plan/awstc_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {

using map::CellId;

namespace {

// One run of the rounds: every robot's tree, how many trees hold each cell, and the centre of
// inertia of the cells no tree holds yet, with the search buffers the steps reuse.
class AwstcRun {
 public:
  AwstcRun(const Problem& problem, const AwstcOptions& options);

  // The rounds, until no free cell is left uncovered.
  void growTrees();

  // Each robot's tree as its subarea, cells ascending.
  Partition partition() const;

 private:
  void add(std::size_t k, CellId c);
  bool everyTreeHoldsItsShare() const;
  // Returns false when the robot may not tunnel and has no uncovered cell beside its tree.
  bool step(std::size_t k, bool may_tunnel);
  // D(c): geodesic steps to the nearest partner cell, explored only up to D_cap.
  void measurePartnerDistance(std::size_t k);
  // The uncovered cell beside robot k's tree of smallest weight w(c), kNoCell when none is.
  CellId lightestCandidate(std::size_t k) const;
  // Enclosed: tunnel through covered cells to the nearest uncovered one (BFS from the tree).
  bool tunnel(std::size_t k);

  const AwstcOptions& options_;
  const map::CellGrid& grid_;
  const map::CellGraph graph_;
  const std::size_t n_;
  const std::size_t m_;
  const int target_;  // ceil(F / m)

  std::vector<std::vector<char>> in_tree_;
  std::vector<std::vector<CellId>> tree_;
  std::vector<int> holders_;  // trees holding each cell
  int uncovered_ = 0;
  double sum_row_ = 0.0, sum_col_ = 0.0;  // of the uncovered cells: the centre of inertia

  std::vector<int> partner_dist_;
  std::vector<CellId> queue_;
  std::vector<CellId> via_;
};

AwstcRun::AwstcRun(const Problem& problem, const AwstcOptions& options)
    : options_(options),
      grid_(*problem.grid),
      graph_(grid_),
      n_(static_cast<std::size_t>(grid_.size())),
      m_(problem.starts.size()),
      target_((grid_.freeCount() + static_cast<int>(m_) - 1) / static_cast<int>(m_)),
      in_tree_(m_, std::vector<char>(n_, 0)),
      tree_(m_),
      holders_(n_, 0),
      partner_dist_(n_),
      via_(n_) {
  for (CellId c = 0; c < grid_.size(); ++c) {
    if (!grid_.isFree(c)) continue;
    ++uncovered_;
    sum_row_ += grid_.cell(c).row;
    sum_col_ += grid_.cell(c).col;
  }
  for (std::size_t k = 0; k < m_; ++k) add(k, problem.starts[k]);
  queue_.reserve(n_);
}

void AwstcRun::add(std::size_t k, CellId c) {
  const auto ci = static_cast<std::size_t>(c);
  if (in_tree_[k][ci]) return;
  in_tree_[k][ci] = 1;
  tree_[k].push_back(c);
  if (holders_[ci]++ == 0) {
    --uncovered_;
    sum_row_ -= grid_.cell(c).row;
    sum_col_ -= grid_.cell(c).col;
  }
}

bool AwstcRun::everyTreeHoldsItsShare() const {
  bool all_reached = true;
  for (std::size_t k = 0; k < m_; ++k) all_reached = all_reached && static_cast<int>(tree_[k].size()) >= target_;
  return all_reached;
}

void AwstcRun::growTrees() {
  while (uncovered_ > 0) {
    const bool all_reached = everyTreeHoldsItsShare();
    for (std::size_t k = 0; k < m_ && uncovered_ > 0; ++k) {
      if (static_cast<int>(tree_[k].size()) < target_) {
        step(k, true);
      } else if (all_reached) {
        step(k, false);  // past the share: only cells beside the tree, never a tunnel
      }
    }
  }
}

bool AwstcRun::step(std::size_t k, bool may_tunnel) {
  measurePartnerDistance(k);
  const CellId best = lightestCandidate(k);
  if (best != map::kNoCell) {
    add(k, best);
    return true;
  }
  if (!may_tunnel) return false;
  return tunnel(k);
}

void AwstcRun::measurePartnerDistance(std::size_t k) {
  std::fill(partner_dist_.begin(), partner_dist_.end(), options_.partner_cap);
  queue_.clear();
  for (std::size_t j = 0; j < m_; ++j) {
    if (j == k) continue;
    for (CellId c : tree_[j]) {
      if (partner_dist_[static_cast<std::size_t>(c)] == 0) continue;
      partner_dist_[static_cast<std::size_t>(c)] = 0;
      queue_.push_back(c);
    }
  }
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const CellId c = queue_[head];
    const int d = partner_dist_[static_cast<std::size_t>(c)] + 1;
    if (d >= options_.partner_cap) continue;
    for (CellId nb : graph_.neighbours(c)) {
      if (nb == map::kNoCell || partner_dist_[static_cast<std::size_t>(nb)] <= d) continue;
      partner_dist_[static_cast<std::size_t>(nb)] = d;
      queue_.push_back(nb);
    }
  }
}

CellId AwstcRun::lightestCandidate(std::size_t k) const {
  const double g_row = sum_row_ / uncovered_, g_col = sum_col_ / uncovered_;
  CellId best = map::kNoCell;
  double best_weight = std::numeric_limits<double>::infinity();
  for (CellId t : tree_[k]) {
    for (CellId c : graph_.neighbours(t)) {
      if (c == map::kNoCell || holders_[static_cast<std::size_t>(c)] > 0) continue;
      const double dr = grid_.cell(c).row - g_row, dc = grid_.cell(c).col - g_col;
      const double w = std::sqrt(dr * dr + dc * dc) - options_.partner_weight * partner_dist_[static_cast<std::size_t>(c)];
      if (w < best_weight || (w == best_weight && c < best)) {
        best_weight = w;
        best = c;
      }
    }
  }
  return best;
}

bool AwstcRun::tunnel(std::size_t k) {
  std::fill(via_.begin(), via_.end(), map::kNoCell);
  queue_.clear();
  for (CellId t : tree_[k]) {
    via_[static_cast<std::size_t>(t)] = t;
    queue_.push_back(t);
  }
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const CellId c = queue_[head];
    for (CellId nb : graph_.neighbours(c)) {
      if (nb == map::kNoCell || via_[static_cast<std::size_t>(nb)] != map::kNoCell) continue;
      via_[static_cast<std::size_t>(nb)] = c;
      if (holders_[static_cast<std::size_t>(nb)] == 0) {
        for (CellId p = nb; !in_tree_[k][static_cast<std::size_t>(p)]; p = via_[static_cast<std::size_t>(p)]) add(k, p);
        return true;
      }
      queue_.push_back(nb);
    }
  }
  return false;  // unreachable for a valid problem: every free cell is reachable
}

Partition AwstcRun::partition() const {
  Partition partition;
  partition.subareas.resize(m_);
  for (std::size_t k = 0; k < m_; ++k) {
    for (std::size_t c = 0; c < n_; ++c) {
      if (in_tree_[k][c]) partition.subareas[k].cells.push_back(static_cast<CellId>(c));
    }
  }
  return partition;
}

}  // namespace

AwstcPlanner::AwstcPlanner(AwstcOptions options) : options_(options) {
  if (!(options_.partner_weight >= 0.0) || !std::isfinite(options_.partner_weight)) {
    throw UsageError("awstc: partner_weight: expected a finite number >= 0, found " + std::to_string(options_.partner_weight));
  }
  if (options_.partner_cap < 0) {
    throw UsageError("awstc: partner_cap: expected an integer >= 0, found " + std::to_string(options_.partner_cap));
  }
}

Partition AwstcPlanner::plan(const Problem& problem) const {
  validateProblem(problem);
  AwstcRun run(problem, options_);
  run.growTrees();
  return run.partition();
}

}  // namespace dodge::plan
