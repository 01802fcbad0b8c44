#include "dodge/plan/bottleneck.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dodge/map/cell_graph.hpp"

namespace dodge::plan {
namespace {

// One part of the map once a cut is removed: its free cells and the starts among them.
struct Part {
  int cells = 0;
  int starts = 0;
};

// The bound a cut of k cells puts on `parts`, components of the free cells without the cut:
// every robot holding one of their cells or a cut cell starts in them or holds a cut cell, so at
// most (starts in the chosen parts) + k robots share those cells and the cut's. The chosen parts
// are those that raise (cells + k) / (starts + k): all start-free ones, then the others by
// cells per start while that ratio grows (the best subset for such a ratio is such a prefix).
// Returns {bound in cells, cells behind, starts behind}.
struct CutBound {
  int cells = 0;
  int behind = 0;
  int starts = 0;
};

CutBound boundOf(std::vector<Part>& parts, int k) {
  CutBound out;
  std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) {
    // a.cells / a.starts > b.cells / b.starts, start-free parts first.
    return static_cast<long long>(a.cells) * b.starts > static_cast<long long>(b.cells) * a.starts;
  });
  long long cells = 0;
  long long starts = 0;
  for (const Part& p : parts) {
    // (cells + p.cells + k) / (starts + p.starts + k) > (cells + k) / (starts + k)?
    if (p.starts > 0 && cells > 0 &&
        (cells + p.cells + k) * (starts + k) <= (cells + k) * (starts + p.starts + k)) {
      break;
    }
    cells += p.cells;
    starts += p.starts;
  }
  if (cells == 0) return out;
  out.cells = static_cast<int>((cells + k + starts + k - 1) / (starts + k));
  out.behind = static_cast<int>(cells);
  out.starts = static_cast<int>(starts);
  return out;
}

// Depth-first searches (Tarjan's low links) over the free cells, with their scratch kept from one
// search to the next: each search resets only the cells the one before it reached.
class CutSearch {
 public:
  using Removed = std::array<map::CellId, 2>;

  CutSearch(const map::CellGrid& grid, const std::vector<int>& is_start)
      : graph_(grid), is_start_(&is_start), disc_(is_start.size(), -1), low_(is_start.size(), 0),
        size_(is_start.size(), 1), held_(is_start.size(), 0), parent_(is_start.size(), map::kNoCell),
        cut_off_(is_start.size()) {}

  // Over the cells reachable from `root` without the `removed` ones (kNoCell: none); for every
  // cell v whose removal (with them) separates the rest, the parts it leaves go to
  // `visit(v, parts)`. Returns the cells reached; reached() lists them.
  template <typename Visit>
  int run(map::CellId root, Removed removed, Visit&& visit) {
    for (const map::CellId v : order_) {
      const auto vv = static_cast<std::size_t>(v);
      disc_[vv] = -1;
      low_[vv] = 0;
      size_[vv] = 1;
      held_[vv] = 0;
    }
    order_.clear();
    int time = 0;
    const auto r = static_cast<std::size_t>(root);
    disc_[r] = low_[r] = time++;
    parent_[r] = map::kNoCell;
    order_.push_back(root);
    stack_.emplace_back(root, 0);
    while (!stack_.empty()) {
      auto& [v, dir] = stack_.back();
      const auto vv = static_cast<std::size_t>(v);
      if (dir < 4) {
        const map::CellId u = graph_.neighbours(v)[static_cast<std::size_t>(dir++)];
        if (u == map::kNoCell || u == removed[0] || u == removed[1]) continue;
        const auto uu = static_cast<std::size_t>(u);
        if (disc_[uu] < 0) {
          parent_[uu] = v;
          disc_[uu] = low_[uu] = time++;
          order_.push_back(u);
          stack_.emplace_back(u, 0);
        } else if (u != parent_[vv]) {
          low_[vv] = std::min(low_[vv], disc_[uu]);
        }
        continue;
      }
      held_[vv] += (*is_start_)[vv];
      const map::CellId p = parent_[vv];
      stack_.pop_back();
      if (p == map::kNoCell) continue;
      const auto pp = static_cast<std::size_t>(p);
      low_[pp] = std::min(low_[pp], low_[vv]);
      size_[pp] += size_[vv];
      held_[pp] += held_[vv];
      // v's subtree is a part of its own once p is gone.
      if (low_[vv] >= disc_[pp]) cut_off_[pp].push_back({size_[vv], held_[vv]});
    }
    const int total = size_[r];
    const int total_starts = held_[r];
    for (const map::CellId v : order_) {
      const auto vv = static_cast<std::size_t>(v);
      auto& below = cut_off_[vv];
      if (below.empty()) continue;
      parts_ = below;
      // The rest, towards the root (nothing when v is the root).
      int cells = total - 1;
      int starts = total_starts - (*is_start_)[vv];
      for (const Part& p : below) {
        cells -= p.cells;
        starts -= p.starts;
      }
      if (cells > 0) parts_.push_back({cells, starts});
      if (parts_.size() > 1) visit(v, parts_);
      below.clear();
    }
    return total;
  }

  const std::vector<map::CellId>& reached() const { return order_; }

 private:
  map::CellGraph graph_;
  const std::vector<int>* is_start_;
  std::vector<int> disc_, low_, size_, held_;
  std::vector<map::CellId> parent_;
  std::vector<std::vector<Part>> cut_off_;  // per cell: the parts its removal cuts off below it
  std::vector<map::CellId> order_;          // the cells reached, in discovery order
  std::vector<std::pair<map::CellId, int>> stack_;  // (cell, next neighbour direction)
  std::vector<Part> parts_;
};

}  // namespace

double BottleneckBound::ratio() const {
  return free_cells == 0 ? 0.0 : static_cast<double>(cells) * robots / free_cells;
}

BottleneckBound bottleneckBound(const map::CellGrid& grid, std::span<const map::CellId> starts) {
  if (starts.empty()) throw std::invalid_argument("bottleneckBound: expected at least one start");
  const auto n = static_cast<std::size_t>(grid.size());
  std::vector<int> is_start(n, 0);
  for (const map::CellId s : starts) {
    if (s < 0 || static_cast<std::size_t>(s) >= n || !grid.isFree(s))
      throw std::invalid_argument("bottleneckBound: start off the grid or blocked");
    is_start[static_cast<std::size_t>(s)] = 1;
  }
  CutSearch search(grid, is_start);
  using Removed = CutSearch::Removed;
  // The strongest cut met; it binds only when above the rounding, known after the first search.
  CutBound best;
  std::array<map::CellId, 3> best_cut{};
  int best_k = 0;
  const auto consider = [&](std::array<map::CellId, 3> cut, int k, std::vector<Part>& parts) {
    const CutBound c = boundOf(parts, k);
    if (c.cells > best.cells) {
      best = c;
      best_cut = cut;
      best_k = k;
    }
  };
  // Cuts of one cell.
  std::vector<char> articulation(n, 0);
  const int free_cells = search.run(starts[0], Removed{map::kNoCell, map::kNoCell}, [&](map::CellId v, std::vector<Part>& parts) {
    articulation[static_cast<std::size_t>(v)] = 1;
    consider({v}, 1, parts);
  });
  const std::vector<map::CellId> reached = search.reached();
  // Cuts of two cells whose first does not split the map alone: a search per cell, so only on
  // maps of at most kPairCutCells cells. Cuts of three (up to kTripleCutCells cells): the first
  // two within two steps of each other (a passage three cells wide), neither splitting the map
  // alone nor together.
  if (free_cells <= kPairCutCells && free_cells >= 4) {
    std::vector<char> split_with(n, 0);  // per cell w: {u, w} splits the map (the u of the loop)
    std::vector<char> reachable(n, 0);
    for (const map::CellId v : reached) reachable[static_cast<std::size_t>(v)] = 1;
    // A cell to search from that the cut leaves (the reached cells number at least four here).
    const auto rootOutside = [&](map::CellId a, map::CellId b) {
      std::size_t i = 0;
      while (reached[i] == a || reached[i] == b) ++i;
      return reached[i];
    };
    std::vector<map::CellId> with_u;
    for (const map::CellId u : reached) {
      if (articulation[static_cast<std::size_t>(u)] != 0) continue;
      with_u.clear();
      search.run(rootOutside(u, map::kNoCell), Removed{u, map::kNoCell}, [&](map::CellId v, std::vector<Part>& parts) {
        with_u.push_back(v);
        // A pair of two such cells is met from both; count it once.
        if (v > u || articulation[static_cast<std::size_t>(v)] != 0) consider({u, v}, 2, parts);
      });
      if (free_cells > kTripleCutCells) continue;
      for (const map::CellId v : with_u) split_with[static_cast<std::size_t>(v)] = 1;
      const map::Cell cu = grid.cell(u);
      for (int dr = -2; dr <= 2; ++dr) {
        for (int dc = -2; dc <= 2; ++dc) {
          if (std::abs(dr) + std::abs(dc) > 2 || !grid.inside({cu.row + dr, cu.col + dc})) continue;
          const map::CellId w = grid.id({cu.row + dr, cu.col + dc});
          const auto ww = static_cast<std::size_t>(w);
          if (w <= u || reachable[ww] == 0 || articulation[ww] != 0 || split_with[ww] != 0) continue;
          search.run(rootOutside(u, w), Removed{u, w},
                     [&](map::CellId v, std::vector<Part>& parts) { consider({u, w, v}, 3, parts); });
        }
      }
      for (const map::CellId v : with_u) split_with[static_cast<std::size_t>(v)] = 0;
    }
  }
  BottleneckBound bound;
  bound.free_cells = free_cells;
  bound.robots = static_cast<int>(starts.size());
  bound.cells = (free_cells + bound.robots - 1) / bound.robots;
  if (best.cells > bound.cells) {
    bound.cells = best.cells;
    bound.behind = best.behind;
    bound.behind_starts = best.starts;
    bound.passage.assign(best_cut.begin(), best_cut.begin() + best_k);
  }
  return bound;
}

}  // namespace dodge::plan
