#include "dodge/route/stc.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "dodge/core/rng.hpp"
#include "dodge/map/cell_graph.hpp"

namespace dodge::route {

namespace {

// Sides of a cell, in the 4-neighbour order of cell_graph.hpp: up, right, down, left.
constexpr int kUp = 0;
constexpr int kRight = 1;
constexpr int kDown = 2;
constexpr int kLeft = 3;
constexpr int kNone = -1;

// Mini-cells of a cell, clockwise in the image: top-left, top-right, bottom-right, bottom-left.
constexpr int kTL = 0;
constexpr int kTR = 1;
constexpr int kBR = 2;
constexpr int kBL = 3;

// Seeds the random connector orders; a constant so routes are the same on every run.
constexpr std::uint64_t kRandomShapeSeed = 0x57C0'2001'0000'0000ULL;
// Shapes 0..3 are Kruskal scans, 4 the depth-first tree, the rest random connector orders.
constexpr int kDepthFirstShape = 4;
constexpr int kFixedShapes = 5;
// No closed rectilinear tour turns fewer times: once reached, later shapes cannot win.
constexpr int kFewestTurns = 4;

std::size_t at(int i) { return static_cast<std::size_t>(i); }

std::string cellText(const map::CellGrid& grid, map::CellId id) { return map::cellText(grid.cell(id)); }

// A tree edge seen from its first cell: the neighbour lies on `side` of `cell` (local ids).
struct SideEdge {
  int cell = 0;
  int side = 0;
};

// The validated subarea in local ids 0..k-1, ordered by cell id (row-major).
struct LocalSubarea {
  std::vector<map::CellId> cells;
  std::vector<map::Cell> coords;
  std::vector<std::array<int, 4>> neighbours;  // local ids per side, kNone outside the subarea
  std::vector<int> local_of;                   // grid-sized: cell id -> local id, kNone
  int start = 0;

  int size() const { return static_cast<int>(cells.size()); }
};

// Marks each cell's position in `subarea` in s.local_of, checking that it is on the grid, free
// and listed once, and that `start` is one of them.
void markCells(const map::CellGrid& grid, std::span<const map::CellId> subarea, map::CellId start, const std::string& who,
               LocalSubarea& s) {
  if (subarea.empty()) throw std::invalid_argument(who + ": subarea is empty: expected at least one cell");
  const auto gridText = [&] {
    return std::to_string(grid.rows()) + " x " + std::to_string(grid.cols()) + " = " + std::to_string(grid.size());
  };
  s.local_of.assign(at(grid.size()), kNone);
  for (std::size_t e = 0; e < subarea.size(); ++e) {
    const map::CellId id = subarea[e];
    const auto where = [&] { return who + ": subarea[" + std::to_string(e) + "]: "; };  // only on error
    if (id < 0 || id >= grid.size()) {
      throw std::invalid_argument(where() + "cell id " + std::to_string(id) + " is outside the grid (" +
                                  gridText() + " cells)");
    }
    if (grid.blocked(id)) throw std::invalid_argument(where() + "cell " + cellText(grid, id) + " is blocked");
    if (s.local_of[at(id)] != kNone) {
      throw std::invalid_argument(where() + "cell " + cellText(grid, id) + " is listed twice (also subarea[" +
                                  std::to_string(s.local_of[at(id)]) + "])");
    }
    s.local_of[at(id)] = static_cast<int>(e);
  }
  if (start < 0 || start >= grid.size()) {
    throw std::invalid_argument(who + ": start: cell id " + std::to_string(start) + " is outside the grid (" +
                                gridText() + " cells)");
  }
  if (s.local_of[at(start)] == kNone) {
    throw std::invalid_argument(who + ": start: cell " + cellText(grid, start) + " is not in the subarea");
  }
}

// Fails unless the subarea is one 4-connected component (map::CellGraph::components), naming
// the first cell, in row-major order, that the start cannot reach.
void requireConnected(const map::CellGrid& grid, const LocalSubarea& s, map::CellId start, const std::string& who) {
  std::vector<std::uint8_t> allowed(at(grid.size()), 0);
  for (const map::CellId c : s.cells) allowed[at(c)] = 1;
  std::vector<int> label;
  const int components = map::CellGraph(grid).components(allowed, label);
  if (components == 1) return;
  const auto unreached = std::find_if(s.cells.begin(), s.cells.end(), [&](map::CellId c) { return label[at(c)] != label[at(start)]; });
  throw std::invalid_argument(who + ": subarea is not 4-connected (" + std::to_string(components) + " components): cell " +
                              cellText(grid, *unreached) + " cannot be reached from start cell " + cellText(grid, start));
}

// Checks every rule of the header and builds the local view. `who` prefixes messages.
LocalSubarea loadSubarea(const map::CellGrid& grid, std::span<const map::CellId> subarea, map::CellId start,
                         const std::string& who) {
  LocalSubarea s;
  markCells(grid, subarea, start, who, s);
  // Local ids in row-major order make the route independent of the caller's order.
  s.cells.assign(subarea.begin(), subarea.end());
  std::sort(s.cells.begin(), s.cells.end());
  const int k = s.size();
  s.coords.resize(at(k));
  for (int i = 0; i < k; ++i) {
    s.local_of[at(s.cells[at(i)])] = i;
    s.coords[at(i)] = grid.cell(s.cells[at(i)]);
  }
  s.start = s.local_of[at(start)];
  s.neighbours.resize(at(k));
  for (int i = 0; i < k; ++i) {
    for (int d = 0; d < 4; ++d) {
      const map::Cell n{s.coords[at(i)].row + map::kDRow[at(d)], s.coords[at(i)].col + map::kDCol[at(d)]};
      s.neighbours[at(i)][at(d)] = grid.inside(n) ? s.local_of[at(grid.id(n))] : kNone;
    }
  }
  requireConnected(grid, s, start, who);
  return s;
}

// Union-find with path halving and union by size; storage reused across tree shapes.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(at(n)), size_(at(n)) {}
  void reset() {
    std::iota(parent_.begin(), parent_.end(), 0);
    std::fill(size_.begin(), size_.end(), 1);
  }
  int find(int x) {
    while (parent_[at(x)] != x) {
      parent_[at(x)] = parent_[at(parent_[at(x)])];
      x = parent_[at(x)];
    }
    return x;
  }
  // False when a and b were already joined.
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (size_[at(a)] < size_[at(b)]) std::swap(a, b);
    parent_[at(b)] = a;
    size_[at(a)] += size_[at(b)];
    return true;
  }

 private:
  std::vector<int> parent_;
  std::vector<int> size_;
};

// Everything one STC call needs, allocated once; the tree shapes and walks only reuse it.
class StcWorkspace {
 public:
  explicit StcWorkspace(const LocalSubarea& s)
      : s_(s),
        sets_(s.size()),
        tree_(at(s.size()), 0),
        dfs_next_(at(s.size()), 0),
        link_(at(4 * s.size()), 0),
        best_link_(at(4 * s.size()), 0) {
    const int k = s.size();
    dfs_stack_.reserve(at(k));
    for (int i = 0; i < k; ++i) {
      if (s.neighbours[at(i)][kRight] != kNone) rows_.push_back({i, kRight});
      if (s.neighbours[at(i)][kDown] != kNone) cols_.push_back({i, kDown});
    }
    // Column-major scan for the columns-first shapes, so they are the transpose of rows-first.
    cols_horizontal_ = rows_;
    std::stable_sort(cols_horizontal_.begin(), cols_horizontal_.end(), [&](SideEdge x, SideEdge y) {
      const map::Cell a = s.coords[at(x.cell)];
      const map::Cell b = s.coords[at(y.cell)];
      return a.col != b.col ? a.col < b.col : a.row < b.row;
    });
  }

  // Builds tree shape `shape` (see StcOptions) and its tour links.
  void buildShape(int shape) {
    std::fill(tree_.begin(), tree_.end(), std::uint8_t{0});
    if (shape == kDepthFirstShape) {
      buildDepthFirst();
    } else {
      // Shapes 0..3: fixed scans; the rest: random connector orders, rows / columns first in turn.
      const bool rows_first = shape < kFixedShapes ? (shape % 2 == 0) : ((shape - kFixedShapes) % 2 == 0);
      const std::vector<SideEdge>& primary = rows_first ? rows_ : cols_;
      const std::vector<SideEdge>& scan = rows_first ? cols_ : cols_horizontal_;
      if (shape < kFixedShapes) {
        buildKruskal(primary, scan, /*descending=*/shape >= 2);
      } else {
        shuffled_.assign(scan.begin(), scan.end());
        Rng rng(kRandomShapeSeed + static_cast<std::uint64_t>(shape));
        rng.shuffle(std::span<SideEdge>(shuffled_));
        buildKruskal(primary, shuffled_, false);
      }
    }
    buildLinks();
  }

  // Uses the given tree (side edges in local ids, already checked to span) for its tour links.
  void buildTree(std::span<const SideEdge> edges) {
    std::fill(tree_.begin(), tree_.end(), std::uint8_t{0});
    for (SideEdge e : edges) addEdge(e);
    buildLinks();
  }

  // Turns of the current shape's tour.
  int turns() const {
    return walk(link_, second_, [](int, int) {});
  }
  // Keeps the current shape's tour as the best one.
  void keepAsBest() {
    std::swap(link_, best_link_);
    best_second_ = second_;
  }
  // Writes the best tour kept as mini-cells (4 x cells of them).
  void writeBest(std::vector<map::MiniCell>& out) const {
    out.resize(at(4 * s_.size()));
    walk(best_link_, best_second_, [&](int step, int m) { out[at(step)] = miniCell(m); });
  }

 private:
  void addEdge(SideEdge e) {
    tree_[at(e.cell)] = static_cast<std::uint8_t>(tree_[at(e.cell)] | (1U << e.side));
    const int other = s_.neighbours[at(e.cell)][at(e.side)];
    tree_[at(other)] = static_cast<std::uint8_t>(tree_[at(other)] | (1U << ((e.side + 2) % 4)));
  }

  // Kruskal: edges in one direction never close a cycle (they form straight runs), so all of
  // them go in; connectors then join the runs in scan order.
  void buildKruskal(const std::vector<SideEdge>& primary, const std::vector<SideEdge>& connectors, bool descending) {
    sets_.reset();
    int edges = 0;
    for (SideEdge e : primary) {
      sets_.unite(e.cell, s_.neighbours[at(e.cell)][at(e.side)]);
      addEdge(e);
      ++edges;
    }
    const std::size_t n = connectors.size();
    for (std::size_t j = 0; j < n && edges < s_.size() - 1; ++j) {
      const SideEdge e = connectors[descending ? n - 1 - j : j];
      if (sets_.unite(e.cell, s_.neighbours[at(e.cell)][at(e.side)])) {
        addEdge(e);
        ++edges;
      }
    }
  }

  // Depth-first tree from the start, neighbours in up, right, down, left order.
  void buildDepthFirst() {
    std::fill(dfs_next_.begin(), dfs_next_.end(), kNone);  // kNone: not visited yet
    dfs_stack_.clear();
    dfs_next_[at(s_.start)] = 0;
    dfs_stack_.push_back(s_.start);
    while (!dfs_stack_.empty()) {
      const int u = dfs_stack_.back();
      const auto& nb = s_.neighbours[at(u)];
      int& d = dfs_next_[at(u)];
      while (d < 4 && (nb[at(d)] == kNone || dfs_next_[at(nb[at(d)])] != kNone)) ++d;
      if (d == 4) {
        dfs_stack_.pop_back();
        continue;
      }
      const int v = nb[at(d)];
      addEdge({u, d});
      ++d;
      dfs_next_[at(v)] = 0;
      dfs_stack_.push_back(v);
    }
  }

  // The tour as a graph on mini-cells (id 4 x cell + corner). Inside a cell the four mini-cells
  // form a ring TL-TR-BR-BL; a tree edge across a side replaces the ring link along that side by
  // two links crossing into the neighbour, which makes the tour one cycle around the tree
  // (Gabriely & Rimon's circumnavigation). Each mini-cell has two tour neighbours; link_ stores
  // their XOR, so the walk finds the next one from the previous without a branch.
  void buildLinks() {
    for (int i = 0; i < s_.size(); ++i) {
      const int base = 4 * i;
      for (int q = 0; q < 4; ++q) {
        const auto [p, r] = sideNeighbours(base + q);
        link_[at(base + q)] = p ^ r;
      }
    }
    // The tour leaves the start's top-left mini-cell along its top side (clockwise in the image).
    second_ = sideNeighbours(4 * s_.start + kTL).first;
  }

  // The two tour neighbours of mini-cell m from tree_: first across its top or bottom side,
  // second across its left or right side.
  std::pair<int, int> sideNeighbours(int m) const {
    const int i = m / 4;
    const unsigned mask = tree_[at(i)];
    const auto& nb = s_.neighbours[at(i)];
    const auto across = [&](int side, int their_q, int own_q) {
      return (mask & (1U << side)) != 0 ? 4 * nb[at(side)] + their_q : 4 * i + own_q;
    };
    switch (m % 4) {
      case kTL: return {across(kUp, kBL, kTR), across(kLeft, kTR, kBL)};
      case kTR: return {across(kUp, kBR, kTL), across(kRight, kTL, kBR)};
      case kBR: return {across(kDown, kTR, kBL), across(kRight, kBL, kTR)};
      default: return {across(kDown, kTL, kBR), across(kLeft, kBR, kTL)};
    }
  }

  map::MiniCell miniCell(int m) const {
    const map::Cell c = s_.coords[at(m >> 2)];
    const int q = m & 3;  // TL 0, TR 1, BR 2, BL 3: row bit q >> 1, column bit q ^ (q >> 1)
    return {2 * c.row + (q >> 1), 2 * c.col + ((q ^ (q >> 1)) & 1)};
  }

  // Walks the tour in `links` from the start cell's top-left mini-cell to `second`, calling
  // visit(step, mini-cell) for each of the 4k steps. Returns the turns on the closed tour, as
  // countTurns counts them.
  template <typename Visit>
  int walk(const std::vector<int>& links, int second, Visit&& visit) const {
    const int n = 4 * s_.size();
    const int first = 4 * s_.start + kTL;
    const auto heading = [&](int a, int b) {  // 3 x row change + column change: unique per move
      const map::MiniCell pa = miniCell(a);
      const map::MiniCell pb = miniCell(b);
      return 3 * (pb.row - pa.row) + (pb.col - pa.col);
    };
    int prev = first;
    int cur = second;
    visit(0, first);
    const int first_heading = heading(first, cur);
    int last_heading = first_heading;
    int turns = 0;
    for (int step = 1; step < n; ++step) {
      visit(step, cur);
      const int next = links[at(cur)] ^ prev;
      const int h = heading(cur, next);
      turns += h != last_heading ? 1 : 0;
      last_heading = h;
      prev = cur;
      cur = next;
    }
    if (cur != first) throw std::logic_error("STC: circumnavigation did not close; the tree does not span");
    return turns + (first_heading != last_heading ? 1 : 0);
  }

  const LocalSubarea& s_;
  DisjointSets sets_;
  std::vector<std::uint8_t> tree_;         // side mask per cell: bit d = tree edge across side d
  std::vector<SideEdge> rows_;             // horizontal edges, row-major
  std::vector<SideEdge> cols_;             // vertical edges, row-major
  std::vector<SideEdge> cols_horizontal_;  // horizontal edges, column-major
  std::vector<SideEdge> shuffled_;         // connectors of a random shape
  std::vector<int> dfs_stack_;
  std::vector<int> dfs_next_;
  std::vector<int> link_;       // XOR of the two tour neighbours per mini-cell, current shape
  std::vector<int> best_link_;  // the same for the best shape kept
  int second_ = 0;              // the mini-cell after the start's top-left one, current shape
  int best_second_ = 0;
};

}  // namespace

Route buildStcRoute(const map::CellGrid& grid, std::span<const map::CellId> subarea, map::CellId start,
                    const StcOptions& options) {
  if (options.tree_shapes < 1) {
    throw std::invalid_argument("buildStcRoute: options.tree_shapes: expected at least 1, found " +
                                std::to_string(options.tree_shapes));
  }
  const LocalSubarea s = loadSubarea(grid, subarea, start, "buildStcRoute");
  StcWorkspace work(s);
  Route best;
  best.turns = std::numeric_limits<int>::max();
  for (int shape = 0; shape < options.tree_shapes; ++shape) {
    work.buildShape(shape);
    const int turns = work.turns();
    if (turns < best.turns) {
      best.turns = turns;
      work.keepAsBest();
    }
    if (best.turns == kFewestTurns) break;
  }
  work.writeBest(best.waypoints);
  return best;
}

Route circumnavigateTree(const map::CellGrid& grid, std::span<const map::CellId> subarea,
                         std::span<const CellEdge> tree, map::CellId start) {
  const std::string who = "circumnavigateTree";
  const LocalSubarea s = loadSubarea(grid, subarea, start, who);
  if (static_cast<int>(tree.size()) != s.size() - 1) {
    throw std::invalid_argument(who + ": tree: expected " + std::to_string(s.size() - 1) +
                                " edges (cells - 1), found " + std::to_string(tree.size()));
  }
  DisjointSets sets(s.size());
  sets.reset();
  std::vector<SideEdge> edges;
  edges.reserve(tree.size());
  for (std::size_t e = 0; e < tree.size(); ++e) {
    const auto where = [&] { return who + ": tree[" + std::to_string(e) + "]: "; };  // only on error
    const auto local = [&](map::CellId id) {
      if (id < 0 || id >= grid.size()) {
        throw std::invalid_argument(where() + "cell id " + std::to_string(id) + " is outside the grid");
      }
      const int l = s.local_of[at(id)];
      if (l == kNone) throw std::invalid_argument(where() + "cell " + cellText(grid, id) + " is not in the subarea");
      return l;
    };
    const int a = local(tree[e].a);
    const int b = local(tree[e].b);
    const auto& nb = s.neighbours[at(a)];
    const auto side = std::find(nb.begin(), nb.end(), b);
    if (side == nb.end()) {
      throw std::invalid_argument(where() + "cells " + cellText(grid, tree[e].a) + " and " + cellText(grid, tree[e].b) +
                                  " are not 4-neighbours");
    }
    if (!sets.unite(a, b)) {
      throw std::invalid_argument(where() + "edge " + cellText(grid, tree[e].a) + "-" + cellText(grid, tree[e].b) +
                                  " closes a cycle");
    }
    edges.push_back({a, static_cast<int>(side - nb.begin())});
  }
  StcWorkspace work(s);
  work.buildTree(edges);
  Route route;
  route.turns = work.turns();
  work.keepAsBest();
  work.writeBest(route.waypoints);
  return route;
}

int countTurns(std::span<const map::MiniCell> tour) {
  const std::size_t n = tour.size();
  if (n < 2) return 0;
  const auto sign = [](int v) { return (v > 0) - (v < 0); };
  const auto heading = [&](const map::MiniCell& a, const map::MiniCell& b) {
    return 3 * sign(b.row - a.row) + sign(b.col - a.col);
  };
  const int wrap = heading(tour[n - 1], tour[0]);
  int previous = wrap;
  int turns = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const int h = heading(tour[i], tour[i + 1]);
    turns += h != previous ? 1 : 0;
    previous = h;
  }
  return turns + (wrap != previous ? 1 : 0);
}

}  // namespace dodge::route
