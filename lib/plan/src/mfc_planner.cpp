#include "dodge/plan/mfc_planner.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <span>
#include <vector>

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

// Step 3's table: for each component and robot, the distance from the robot's start to the
// component's nearest cell, and that cell (the first in the forest's BFS order at that distance).
struct NearestCells {
  std::vector<std::vector<int>> dist;
  std::vector<std::vector<CellId>> cell;
};

// Step 3: which robots may take which component, nearest first (ties to the lower index), and a
// maximum matching of them: the component of each robot (-1 for none), nullopt when some component
// is left unmatched.
std::optional<std::vector<int>> matchComponents(const NearestCells& near, int bound, std::size_t m) {
  const std::size_t components = near.dist.size();
  std::vector<std::vector<int>> choices(components);
  for (std::size_t ci = 0; ci < choices.size(); ++ci) {
    for (std::size_t k = 0; k < m; ++k) {
      if (near.dist[ci][k] <= bound) choices[ci].push_back(static_cast<int>(k));
    }
    std::stable_sort(choices[ci].begin(), choices[ci].end(),
                     [&](int a, int b) { return near.dist[ci][static_cast<std::size_t>(a)] < near.dist[ci][static_cast<std::size_t>(b)]; });
  }
  std::vector<int> robot_of_comp(components, -1);
  std::vector<int> comp_of_robot(m, -1);
  bool matched = true;
  for (int ci = 0; ci < static_cast<int>(components) && matched; ++ci) {
    std::vector<char> seen(m, 0);
    matched = augment(ci, choices, robot_of_comp, comp_of_robot, seen);
  }
  if (!matched) return std::nullopt;
  return comp_of_robot;
}

// One run over every bound: the BFS trees of step 1, the same for every bound, and the buffers
// the bounds reuse.
class MfcRun {
 public:
  explicit MfcRun(const Problem& problem);

  // Every B from 1 to F; the feasible one whose largest tree is smallest (ties to the smaller B).
  MfcResult best();

 private:
  // Step 2: the cells cut off at `bound`, bottom-up; nullopt when that makes more components than
  // robots (B too small).
  std::optional<std::vector<CellId>> cut(int bound);
  // The component of every cell after cutting at `cut_at`, -1 in a residual tree.
  void labelComponents(const std::vector<CellId>& cut_at);
  NearestCells nearestCells(int components) const;
  // Step 4: residual + component + connecting path.
  Partition joinTrees(const std::vector<int>& comp_of_robot, const NearestCells& near);

  const std::size_t n_;
  const std::size_t m_;
  const int free_cells_;
  BfsTree forest_;             // the contracted root's BFS tree
  std::vector<BfsTree> own_;   // each robot's own BFS tree, for distances and paths
  std::vector<int> start_of_;  // robot whose start the cell is
  std::vector<int> root_of_;   // the robot whose forest tree holds each cell: the same for every bound

  std::vector<int> weight_;      // cells of the uncut subtree under each cell
  std::vector<int> comp_;        // component of a cell, -1 in a residual tree
  std::vector<int> comp_index_;  // component cut at the cell, -1 where none is
  std::vector<char> in_tree_;    // cells of the robot's tree being joined
};

MfcRun::MfcRun(const Problem& problem)
    : n_(static_cast<std::size_t>(problem.grid->size())),
      m_(problem.starts.size()),
      free_cells_(problem.grid->freeCount()),
      start_of_(n_, -1),
      root_of_(n_, -1),
      weight_(n_),
      comp_(n_),
      comp_index_(n_, -1),
      in_tree_(n_) {
  // Step 1: the contracted root's BFS tree, and each robot's own BFS tree for distances and paths.
  const map::CellGraph graph(*problem.grid);
  forest_ = bfsTree(graph, problem.starts);
  own_.reserve(m_);
  for (CellId s : problem.starts) own_.push_back(bfsTree(graph, std::span<const CellId>(&s, 1)));
  for (std::size_t k = 0; k < m_; ++k) start_of_[static_cast<std::size_t>(problem.starts[k])] = static_cast<int>(k);
  for (CellId id : forest_.order) {
    const auto c = static_cast<std::size_t>(id);
    root_of_[c] = start_of_[c] >= 0 ? start_of_[c] : root_of_[static_cast<std::size_t>(forest_.parent[c])];
  }
}

MfcResult MfcRun::best() {
  MfcResult best;
  int best_max = std::numeric_limits<int>::max();
  for (int bound = 1; bound <= free_cells_; ++bound) {
    const std::optional<std::vector<CellId>> cut_at = cut(bound);
    if (!cut_at) continue;
    const int components = static_cast<int>(cut_at->size());
    labelComponents(*cut_at);
    const NearestCells near = nearestCells(components);
    const std::optional<std::vector<int>> comp_of_robot = matchComponents(near, bound, m_);
    if (!comp_of_robot) continue;
    Partition partition = joinTrees(*comp_of_robot, near);
    int largest = 0;
    for (const Subarea& s : partition.subareas) largest = std::max(largest, static_cast<int>(s.cells.size()));
    if (largest < best_max) {
      best_max = largest;
      best = MfcResult{std::move(partition), bound, components};
    }
    if (components == 0) break;  // every larger B cuts nothing either: the same forest
  }
  return best;
}

std::optional<std::vector<CellId>> MfcRun::cut(int bound) {
  std::fill(weight_.begin(), weight_.end(), 1);
  std::vector<CellId> cut_at;
  for (auto it = forest_.order.rbegin(); it != forest_.order.rend(); ++it) {
    const auto c = static_cast<std::size_t>(*it);
    if (start_of_[c] >= 0) continue;
    if (weight_[c] >= bound) {
      cut_at.push_back(*it);
      weight_[c] = 0;
      if (cut_at.size() > m_) break;
    } else {
      weight_[static_cast<std::size_t>(forest_.parent[c])] += weight_[c];
    }
  }
  if (cut_at.size() > m_) return std::nullopt;
  return cut_at;
}

void MfcRun::labelComponents(const std::vector<CellId>& cut_at) {
  const int components = static_cast<int>(cut_at.size());
  for (int i = 0; i < components; ++i) comp_index_[static_cast<std::size_t>(cut_at[static_cast<std::size_t>(i)])] = i;
  for (CellId id : forest_.order) {
    const auto c = static_cast<std::size_t>(id);
    if (start_of_[c] >= 0) {
      comp_[c] = -1;
    } else {
      comp_[c] = comp_index_[c] >= 0 ? comp_index_[c] : comp_[static_cast<std::size_t>(forest_.parent[c])];
    }
  }
  for (CellId c : cut_at) comp_index_[static_cast<std::size_t>(c)] = -1;
}

NearestCells MfcRun::nearestCells(int components) const {
  NearestCells near{
      std::vector<std::vector<int>>(static_cast<std::size_t>(components), std::vector<int>(m_, std::numeric_limits<int>::max())),
      std::vector<std::vector<CellId>>(static_cast<std::size_t>(components), std::vector<CellId>(m_, map::kNoCell))};
  for (CellId id : forest_.order) {
    const int ci = comp_[static_cast<std::size_t>(id)];
    if (ci < 0) continue;
    for (std::size_t k = 0; k < m_; ++k) {
      const int d = own_[k].dist[static_cast<std::size_t>(id)];
      if (d < near.dist[static_cast<std::size_t>(ci)][k]) {
        near.dist[static_cast<std::size_t>(ci)][k] = d;
        near.cell[static_cast<std::size_t>(ci)][k] = id;
      }
    }
  }
  return near;
}

Partition MfcRun::joinTrees(const std::vector<int>& comp_of_robot, const NearestCells& near) {
  Partition partition;
  partition.subareas.resize(m_);
  for (std::size_t k = 0; k < m_; ++k) {
    std::fill(in_tree_.begin(), in_tree_.end(), 0);
    const int ci = comp_of_robot[k];
    for (CellId id : forest_.order) {
      const auto c = static_cast<std::size_t>(id);
      if ((comp_[c] < 0 && root_of_[c] == static_cast<int>(k)) || (ci >= 0 && comp_[c] == ci)) in_tree_[c] = 1;
    }
    if (ci >= 0) {
      for (CellId c = near.cell[static_cast<std::size_t>(ci)][k]; c != map::kNoCell; c = own_[k].parent[static_cast<std::size_t>(c)]) {
        in_tree_[static_cast<std::size_t>(c)] = 1;
      }
    }
    auto& cells = partition.subareas[k].cells;
    for (std::size_t c = 0; c < n_; ++c) {
      if (in_tree_[c]) cells.push_back(static_cast<CellId>(c));
    }
  }
  return partition;
}

}  // namespace

Partition MfcPlanner::plan(const Problem& problem) const { return solve(problem).partition; }

MfcResult MfcPlanner::solve(const Problem& problem) const {
  validateProblem(problem);
  return MfcRun(problem).best();
}

}  // namespace dodge::plan
