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

// Depth-first search (Tarjan's low links) over the free cells reachable from `root` without the
// `removed` ones (kNoCell: none); for every cell v whose removal (with them) separates the rest,
// the parts it leaves go to `visit(v, parts)`. Returns the cells reached.
using Removed = std::array<map::CellId, 2>;

template <typename Visit>
int separations(const map::CellGraph& graph, const std::vector<int>& is_start, map::CellId root, Removed removed,
                std::vector<int>& disc, std::vector<int>& low, std::vector<int>& size, std::vector<int>& held,
                std::vector<map::CellId>& parent, std::vector<std::vector<Part>>& cut_off, std::vector<map::CellId>& order,
                Visit&& visit) {
  std::vector<std::pair<map::CellId, int>> stack;  // (cell, next neighbour direction)
  order.clear();
  int time = 0;
  const auto r = static_cast<std::size_t>(root);
  disc[r] = low[r] = time++;
  parent[r] = map::kNoCell;
  order.push_back(root);
  stack.emplace_back(root, 0);
  while (!stack.empty()) {
    auto& [v, dir] = stack.back();
    const auto vv = static_cast<std::size_t>(v);
    if (dir < 4) {
      const map::CellId u = graph.neighbours(v)[static_cast<std::size_t>(dir++)];
      if (u == map::kNoCell || u == removed[0] || u == removed[1]) continue;
      const auto uu = static_cast<std::size_t>(u);
      if (disc[uu] < 0) {
        parent[uu] = v;
        disc[uu] = low[uu] = time++;
        order.push_back(u);
        stack.emplace_back(u, 0);
      } else if (u != parent[vv]) {
        low[vv] = std::min(low[vv], disc[uu]);
      }
      continue;
    }
    held[vv] += is_start[vv];
    const map::CellId p = parent[vv];
    stack.pop_back();
    if (p == map::kNoCell) continue;
    const auto pp = static_cast<std::size_t>(p);
    low[pp] = std::min(low[pp], low[vv]);
    size[pp] += size[vv];
    held[pp] += held[vv];
    // v's subtree is a part of its own once p is gone.
    if (low[vv] >= disc[pp]) cut_off[pp].push_back({size[vv], held[vv]});
  }
  const int total = size[r];
  const int total_starts = held[r];
  std::vector<Part> parts;
  for (const map::CellId v : order) {
    const auto vv = static_cast<std::size_t>(v);
    auto& below = cut_off[vv];
    if (below.empty()) continue;
    parts = below;
    // The rest, towards the root (nothing when v is the root).
    int cells = total - 1;
    int starts = total_starts - is_start[vv];
    for (const Part& p : below) {
      cells -= p.cells;
      starts -= p.starts;
    }
    if (cells > 0) parts.push_back({cells, starts});
    if (parts.size() > 1) visit(v, parts);
    below.clear();
  }
  return total;
}

}  // namespace

double BottleneckBound::ratio() const {
  return free_cells == 0 ? 0.0 : static_cast<double>(cells) * robots / free_cells;
}

BottleneckBound bottleneckBound(const map::CellGrid& grid, std::span<const map::CellId> starts) {
  if (starts.empty()) throw std::invalid_argument("bottleneckBound: expected at least one start");
  const map::CellGraph graph(grid);
  const auto n = static_cast<std::size_t>(grid.size());
  std::vector<int> is_start(n, 0);
  for (const map::CellId s : starts) {
    if (s < 0 || static_cast<std::size_t>(s) >= n || !grid.isFree(s))
      throw std::invalid_argument("bottleneckBound: start off the grid or blocked");
    is_start[static_cast<std::size_t>(s)] = 1;
  }
  std::vector<int> disc(n, -1), low(n, 0), size(n, 1), held(n, 0);
  std::vector<map::CellId> parent(n, map::kNoCell);
  std::vector<std::vector<Part>> cut_off(n);
  std::vector<map::CellId> order;
  BottleneckBound bound;
  bound.robots = static_cast<int>(starts.size());
  const auto consider = [&](std::vector<map::CellId> cut, std::vector<Part>& parts) {
    const CutBound c = boundOf(parts, static_cast<int>(cut.size()));
    if (c.cells > bound.cells) {
      bound.cells = c.cells;
      bound.behind = c.behind;
      bound.behind_starts = c.starts;
      bound.passage = std::move(cut);
    }
  };
  // The reachable cells first, then cuts of one cell (a cut binds only above the rounding).
  const auto reset = [&](const std::vector<map::CellId>& cells) {
    for (const map::CellId v : cells) {
      const auto vv = static_cast<std::size_t>(v);
      disc[vv] = -1;
      low[vv] = 0;
      size[vv] = 1;
      held[vv] = 0;
    }
  };
  bound.free_cells = separations(graph, is_start, starts[0], Removed{map::kNoCell, map::kNoCell}, disc, low, size, held, parent, cut_off, order,
                                 [](map::CellId, std::vector<Part>&) {});
  bound.cells = (bound.free_cells + bound.robots - 1) / bound.robots;
  const std::vector<map::CellId> reached = order;
  reset(reached);
  std::vector<char> articulation(n, 0);
  separations(graph, is_start, starts[0], Removed{map::kNoCell, map::kNoCell}, disc, low, size, held, parent, cut_off, order,
              [&](map::CellId v, std::vector<Part>& parts) {
                articulation[static_cast<std::size_t>(v)] = 1;
                consider({v}, parts);
              });
  // Cuts of two cells whose first does not split the map alone: a search per cell, so only on
  // maps of at most kPairCutCells cells. Cuts of three (up to kTripleCutCells cells): the first
  // two within two steps of each other (a passage three cells wide), neither splitting the map
  // alone nor together.
  if (bound.free_cells > kPairCutCells || bound.free_cells < 4) return bound;
  std::vector<char> split_with(n, 0);  // per cell w: {u, w} splits the map (the u of the loop)
  std::vector<char> reachable(n, 0);
  for (const map::CellId v : reached) reachable[static_cast<std::size_t>(v)] = 1;
  // A cell to search from that the cut leaves (the reached cells number at least four here).
  const auto rootOutside = [&](map::CellId a, map::CellId b) {
    std::size_t i = 0;
    while (reached[i] == a || reached[i] == b) ++i;
    return reached[i];
  };
  for (const map::CellId u : reached) {
    if (articulation[static_cast<std::size_t>(u)] != 0) continue;
    const map::CellId root = rootOutside(u, map::kNoCell);
    reset(reached);
    std::vector<map::CellId> with_u;
    separations(graph, is_start, root, Removed{u, map::kNoCell}, disc, low, size, held, parent, cut_off, order,
                [&](map::CellId v, std::vector<Part>& parts) {
                  with_u.push_back(v);
                  // A pair of two such cells is met from both; count it once.
                  if (v > u || articulation[static_cast<std::size_t>(v)] != 0) consider({u, v}, parts);
                });
    if (bound.free_cells > kTripleCutCells) continue;
    for (const map::CellId v : with_u) split_with[static_cast<std::size_t>(v)] = 1;
    const map::Cell cu = grid.cell(u);
    for (int dr = -2; dr <= 2; ++dr) {
      for (int dc = -2; dc <= 2; ++dc) {
        if (std::abs(dr) + std::abs(dc) > 2 || !grid.inside({cu.row + dr, cu.col + dc})) continue;
        const map::CellId w = grid.id({cu.row + dr, cu.col + dc});
        const auto ww = static_cast<std::size_t>(w);
        if (w <= u || reachable[ww] == 0 || articulation[ww] != 0 || split_with[ww] != 0) continue;
        reset(reached);
        separations(graph, is_start, rootOutside(u, w), Removed{u, w}, disc, low, size, held, parent, cut_off, order,
                    [&](map::CellId v, std::vector<Part>& parts) { consider({u, w, v}, parts); });
      }
    }
    for (const map::CellId v : with_u) split_with[static_cast<std::size_t>(v)] = 0;
  }
  return bound;
}

}  // namespace dodge::plan
