#include "dodge/plan/mfc_planner.hpp"

#include <algorithm>
#include <limits>

#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {
namespace {

using map::CellId;

// BFS from `sources` in the given order: parent toward the nearest source (ties to the earlier
// source), distance, and the visiting order.
struct BfsTree {
  std::vector<CellId> parent;
  std::vector<int> dist;
  std::vector<CellId> order;
};

BfsTree bfsTree(const map::CellGraph& graph, std::span<const CellId> sources) {
  const auto n = static_cast<std::size_t>(graph.size());
  BfsTree t{std::vector<CellId>(n, map::kNoCell), std::vector<int>(n, map::kUnreachable), {}};
  t.order.reserve(n);
  for (CellId s : sources) {
    t.dist[static_cast<std::size_t>(s)] = 0;
    t.order.push_back(s);
  }
  for (std::size_t head = 0; head < t.order.size(); ++head) {
    const CellId c = t.order[head];
    for (CellId nb : graph.neighbours(c)) {
      if (nb == map::kNoCell || t.dist[static_cast<std::size_t>(nb)] != map::kUnreachable) continue;
      t.dist[static_cast<std::size_t>(nb)] = t.dist[static_cast<std::size_t>(c)] + 1;
      t.parent[static_cast<std::size_t>(nb)] = c;
      t.order.push_back(nb);
    }
  }
  return t;
}

// Kuhn's augmenting path from component `c`; robots are tried nearest first.
bool augment(int c, const std::vector<std::vector<int>>& choices, std::vector<int>& robot_of_comp,
             std::vector<int>& comp_of_robot, std::vector<char>& seen) {
  for (int k : choices[static_cast<std::size_t>(c)]) {
    if (seen[static_cast<std::size_t>(k)]) continue;
    seen[static_cast<std::size_t>(k)] = 1;
    const int other = comp_of_robot[static_cast<std::size_t>(k)];
    if (other < 0 || augment(other, choices, robot_of_comp, comp_of_robot, seen)) {
      comp_of_robot[static_cast<std::size_t>(k)] = c;
      robot_of_comp[static_cast<std::size_t>(c)] = k;
      return true;
    }
  }
  return false;
}

}  // namespace

Partition MfcPlanner::plan(const Problem& problem) const { return solve(problem).partition; }

MfcResult MfcPlanner::solve(const Problem& problem) const {
  validateProblem(problem);
  const map::CellGrid& grid = *problem.grid;
  const map::CellGraph graph(grid);
  const auto n = static_cast<std::size_t>(grid.size());
  const auto m = problem.starts.size();
  const int free_cells = grid.freeCount();

  // Step 1: the contracted root's BFS tree, and each robot's own BFS tree for distances and paths.
  const BfsTree forest = bfsTree(graph, problem.starts);
  std::vector<BfsTree> own;
  own.reserve(m);
  for (CellId s : problem.starts) own.push_back(bfsTree(graph, std::span<const CellId>(&s, 1)));
  std::vector<int> start_of(n, -1);  // robot whose start the cell is
  for (std::size_t k = 0; k < m; ++k) start_of[static_cast<std::size_t>(problem.starts[k])] = static_cast<int>(k);
  // The robot whose forest tree holds each cell: the same for every bound.
  std::vector<int> root_of(n, -1);
  for (CellId id : forest.order) {
    const auto c = static_cast<std::size_t>(id);
    root_of[c] = start_of[c] >= 0 ? start_of[c] : root_of[static_cast<std::size_t>(forest.parent[c])];
  }

  std::vector<int> weight(n);
  std::vector<int> comp(n);              // component of a cell, -1 in a residual tree
  std::vector<int> comp_index(n, -1);    // component cut at the cell, -1 where none is
  std::vector<char> in_tree(n);
  MfcResult best;
  int best_max = std::numeric_limits<int>::max();

  for (int bound = 1; bound <= free_cells; ++bound) {
    // Step 2: cut bottom-up.
    std::fill(weight.begin(), weight.end(), 1);
    std::vector<CellId> cut_at;
    for (auto it = forest.order.rbegin(); it != forest.order.rend(); ++it) {
      const auto c = static_cast<std::size_t>(*it);
      if (start_of[c] >= 0) continue;
      if (weight[c] >= bound) {
        cut_at.push_back(*it);
        weight[c] = 0;
        if (cut_at.size() > m) break;
      } else {
        weight[static_cast<std::size_t>(forest.parent[c])] += weight[c];
      }
    }
    if (cut_at.size() > m) continue;  // more components than robots: B too small
    const int components = static_cast<int>(cut_at.size());
    for (int i = 0; i < components; ++i) comp_index[static_cast<std::size_t>(cut_at[static_cast<std::size_t>(i)])] = i;
    for (CellId id : forest.order) {
      const auto c = static_cast<std::size_t>(id);
      if (start_of[c] >= 0) {
        comp[c] = -1;
      } else {
        comp[c] = comp_index[c] >= 0 ? comp_index[c] : comp[static_cast<std::size_t>(forest.parent[c])];
      }
    }
    for (CellId c : cut_at) comp_index[static_cast<std::size_t>(c)] = -1;

    // Step 3: which robots may take which component, nearest first (ties to the lower index).
    std::vector<std::vector<int>> near_dist(static_cast<std::size_t>(components), std::vector<int>(m, std::numeric_limits<int>::max()));
    std::vector<std::vector<CellId>> near_cell(static_cast<std::size_t>(components), std::vector<CellId>(m, map::kNoCell));
    for (CellId id : forest.order) {
      const int ci = comp[static_cast<std::size_t>(id)];
      if (ci < 0) continue;
      for (std::size_t k = 0; k < m; ++k) {
        const int d = own[k].dist[static_cast<std::size_t>(id)];
        if (d < near_dist[static_cast<std::size_t>(ci)][k]) {
          near_dist[static_cast<std::size_t>(ci)][k] = d;
          near_cell[static_cast<std::size_t>(ci)][k] = id;
        }
      }
    }
    std::vector<std::vector<int>> choices(static_cast<std::size_t>(components));
    for (std::size_t ci = 0; ci < choices.size(); ++ci) {
      for (std::size_t k = 0; k < m; ++k) {
        if (near_dist[ci][k] <= bound) choices[ci].push_back(static_cast<int>(k));
      }
      std::stable_sort(choices[ci].begin(), choices[ci].end(),
                       [&](int a, int b) { return near_dist[ci][static_cast<std::size_t>(a)] < near_dist[ci][static_cast<std::size_t>(b)]; });
    }
    std::vector<int> robot_of_comp(static_cast<std::size_t>(components), -1);
    std::vector<int> comp_of_robot(m, -1);
    bool matched = true;
    for (int ci = 0; ci < components && matched; ++ci) {
      std::vector<char> seen(m, 0);
      matched = augment(ci, choices, robot_of_comp, comp_of_robot, seen);
    }
    if (!matched) continue;

    // Step 4: residual + component + connecting path.
    Partition partition;
    partition.subareas.resize(m);
    int largest = 0;
    for (std::size_t k = 0; k < m; ++k) {
      std::fill(in_tree.begin(), in_tree.end(), 0);
      const int ci = comp_of_robot[k];
      for (CellId id : forest.order) {
        const auto c = static_cast<std::size_t>(id);
        if ((comp[c] < 0 && root_of[c] == static_cast<int>(k)) || (ci >= 0 && comp[c] == ci)) in_tree[c] = 1;
      }
      if (ci >= 0) {
        for (CellId c = near_cell[static_cast<std::size_t>(ci)][k]; c != map::kNoCell; c = own[k].parent[static_cast<std::size_t>(c)]) {
          in_tree[static_cast<std::size_t>(c)] = 1;
        }
      }
      auto& cells = partition.subareas[k].cells;
      for (std::size_t c = 0; c < n; ++c) {
        if (in_tree[c]) cells.push_back(static_cast<CellId>(c));
      }
      largest = std::max(largest, static_cast<int>(cells.size()));
    }
    if (largest < best_max) {
      best_max = largest;
      best = MfcResult{std::move(partition), bound, components};
    }
    if (components == 0) break;  // every larger B cuts nothing either: the same forest
  }
  return best;
}

}  // namespace dodge::plan
