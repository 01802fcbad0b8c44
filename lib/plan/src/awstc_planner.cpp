#include "dodge/plan/awstc_planner.hpp"

#include <cmath>
#include <limits>

#include "dodge/core/error.hpp"
#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {

using map::CellId;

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
  const map::CellGrid& grid = *problem.grid;
  const map::CellGraph graph(grid);
  const auto n = static_cast<std::size_t>(grid.size());
  const auto m = problem.starts.size();
  const int target = (grid.freeCount() + static_cast<int>(m) - 1) / static_cast<int>(m);  // ceil(F / m)

  std::vector<std::vector<char>> in_tree(m, std::vector<char>(n, 0));
  std::vector<std::vector<CellId>> tree(m);
  std::vector<int> holders(n, 0);  // trees holding each cell
  int uncovered = 0;
  double sum_row = 0.0, sum_col = 0.0;  // of the uncovered cells: the centre of inertia
  for (CellId c = 0; c < grid.size(); ++c) {
    if (!grid.isFree(c)) continue;
    ++uncovered;
    sum_row += grid.cell(c).row;
    sum_col += grid.cell(c).col;
  }
  auto add = [&](std::size_t k, CellId c) {
    const auto ci = static_cast<std::size_t>(c);
    if (in_tree[k][ci]) return;
    in_tree[k][ci] = 1;
    tree[k].push_back(c);
    if (holders[ci]++ == 0) {
      --uncovered;
      sum_row -= grid.cell(c).row;
      sum_col -= grid.cell(c).col;
    }
  };
  for (std::size_t k = 0; k < m; ++k) add(k, problem.starts[k]);

  std::vector<int> partner_dist(n);
  std::vector<CellId> queue;
  queue.reserve(n);
  std::vector<CellId> via(n);

  // Returns false when the robot may not tunnel and has no uncovered cell beside its tree.
  auto step = [&](std::size_t k, bool may_tunnel) {
    const double g_row = sum_row / uncovered, g_col = sum_col / uncovered;
    // D(c): geodesic steps to the nearest partner cell, explored only up to D_cap.
    std::fill(partner_dist.begin(), partner_dist.end(), options_.partner_cap);
    queue.clear();
    for (std::size_t j = 0; j < m; ++j) {
      if (j == k) continue;
      for (CellId c : tree[j]) {
        if (partner_dist[static_cast<std::size_t>(c)] == 0) continue;
        partner_dist[static_cast<std::size_t>(c)] = 0;
        queue.push_back(c);
      }
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const CellId c = queue[head];
      const int d = partner_dist[static_cast<std::size_t>(c)] + 1;
      if (d >= options_.partner_cap) continue;
      for (CellId nb : graph.neighbours(c)) {
        if (nb == map::kNoCell || partner_dist[static_cast<std::size_t>(nb)] <= d) continue;
        partner_dist[static_cast<std::size_t>(nb)] = d;
        queue.push_back(nb);
      }
    }
    CellId best = map::kNoCell;
    double best_weight = std::numeric_limits<double>::infinity();
    for (CellId t : tree[k]) {
      for (CellId c : graph.neighbours(t)) {
        if (c == map::kNoCell || holders[static_cast<std::size_t>(c)] > 0) continue;
        const double dr = grid.cell(c).row - g_row, dc = grid.cell(c).col - g_col;
        const double w = std::sqrt(dr * dr + dc * dc) - options_.partner_weight * partner_dist[static_cast<std::size_t>(c)];
        if (w < best_weight || (w == best_weight && c < best)) {
          best_weight = w;
          best = c;
        }
      }
    }
    if (best != map::kNoCell) {
      add(k, best);
      return true;
    }
    if (!may_tunnel) return false;
    // Enclosed: tunnel through covered cells to the nearest uncovered one (BFS from the tree).
    std::fill(via.begin(), via.end(), map::kNoCell);
    queue.clear();
    for (CellId t : tree[k]) {
      via[static_cast<std::size_t>(t)] = t;
      queue.push_back(t);
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const CellId c = queue[head];
      for (CellId nb : graph.neighbours(c)) {
        if (nb == map::kNoCell || via[static_cast<std::size_t>(nb)] != map::kNoCell) continue;
        via[static_cast<std::size_t>(nb)] = c;
        if (holders[static_cast<std::size_t>(nb)] == 0) {
          for (CellId p = nb; !in_tree[k][static_cast<std::size_t>(p)]; p = via[static_cast<std::size_t>(p)]) add(k, p);
          return true;
        }
        queue.push_back(nb);
      }
    }
    return false;  // unreachable for a valid problem: every free cell is reachable
  };

  while (uncovered > 0) {
    bool all_reached = true;
    for (std::size_t k = 0; k < m; ++k) all_reached = all_reached && static_cast<int>(tree[k].size()) >= target;
    for (std::size_t k = 0; k < m && uncovered > 0; ++k) {
      if (static_cast<int>(tree[k].size()) < target) {
        step(k, true);
      } else if (all_reached) {
        step(k, false);  // past the share: only cells beside the tree, never a tunnel
      }
    }
  }

  Partition partition;
  partition.subareas.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    for (std::size_t c = 0; c < n; ++c) {
      if (in_tree[k][c]) partition.subareas[k].cells.push_back(static_cast<CellId>(c));
    }
  }
  return partition;
}

}  // namespace dodge::plan
