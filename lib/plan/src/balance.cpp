#include "dodge/plan/balance.hpp"

#include <algorithm>
#include <numeric>
#include <optional>
#include <utility>
#include <tuple>

#include "cut_cells.hpp"
#include "dodge/map/cell_graph.hpp"
#include "dodge/plan/overlap_trim.hpp"

namespace dodge::plan {
namespace {

class Balancer {
 public:
  Balancer(const map::CellGrid& grid, std::span<const map::CellId> starts, std::vector<Subarea>& subareas)
      : graph_(grid),
        starts_(starts),
        subareas_(subareas),
        n_(static_cast<std::size_t>(grid.size())),
        held_(subareas.size() * n_, 0),
        holders_(n_, 0),
        cut_(subareas.size() * n_, 0),
        fresh_(subareas.size(), 0),
        cuts_(graph_),
        order_(subareas.size()) {
    for (std::size_t r = 0; r < subareas_.size(); ++r) {
      for (const map::CellId c : subareas_[r].cells) {
        held_[r * n_ + static_cast<std::size_t>(c)] = 1;
        ++holders_[static_cast<std::size_t>(c)];
      }
    }
    // Holder counts never change here (only cells held once move), so a shared cell's holders
    // are fixed and a cell held once has one owner, updated by move().
    owner_.assign(n_, kNone);
    shared_start_.assign(n_ + 1, 0);
    for (std::size_t c = 0; c < n_; ++c) shared_start_[c + 1] = shared_start_[c] + (holders_[c] > 1 ? holders_[c] : 0);
    shared_.resize(shared_start_[n_]);
    std::vector<std::size_t> fill(shared_start_.begin(), shared_start_.end() - 1);
    for (std::size_t r = 0; r < subareas_.size(); ++r) {
      for (const map::CellId c : subareas_[r].cells) {
        const auto cc = static_cast<std::size_t>(c);
        if (holders_[cc] == 1) {
          owner_[cc] = r;
        } else {
          shared_[fill[cc]++] = r;
        }
      }
    }
    dirty_.assign(subareas_.size(), 1);
  }

  // One step: the largest subarea that can gives a border cell to the nearest subarea (in the
  // graph of who can give a cell to whom) that has at least two cells fewer; the subareas on the
  // way each pass one cell on, so only the two ends change size. False when no subarea can.
  bool step() {
    const std::size_t m = subareas_.size();
    for (std::size_t r = 0; r < m; ++r) refreshCuts(r);
    updateCan();
    sortBySize();
    const std::size_t smallest = size(order_.back());
    for (const std::size_t a : order_) {
      if (size(a) < smallest + 2) return false;  // no subarea is two cells smaller
      if (findChain(a) && applyChain()) return true;
    }
    return false;
  }

  // When no single cell can move (step() is false): a piece of a larger subarea that hangs off
  // the rest through one of its cut cells (one part beyond the cut cell, or the cut cell with
  // every part beyond it) moves whole to a subarea it touches that has more than the piece's
  // size fewer cells, so the sum of squared sizes still falls. That is how a subarea reaching
  // into a corridor hands the corridor's far part to the subarea at its other end. Largest giver
  // first; the piece leaving the two sizes closest, then the smaller receiver, then the lower
  // cut cell, then the lower receiver index.
  bool pieceStep() {
    const std::size_t smallest = size(order_.back());
    for (const std::size_t a : order_) {
      if (size(a) < smallest + 2) return false;
      refreshCuts(a);
      Piece best;
      forEachPiece(a, [&](map::CellId c) { considerPiece(a, c, best); });
      if (best.receiver != kNone) {
        std::sort(best.cells.begin(), best.cells.end());
        for (const map::CellId x : best.cells) move(a, best.receiver, x);
        return true;
      }
    }
    return false;
  }

  // Every piece (as pieceStep finds them) of every subarea at least two cells larger than the
  // smallest, largest giver first, with every smaller subarea it touches, whatever the sizes
  // after; then every cell a neighbour could give the largest subarea: what balanceSubareas
  // tries ahead of a settled partition (no step left).
  struct PieceMove {
    std::size_t giver = 0;
    std::size_t receiver = 0;
    std::vector<map::CellId> cells;  // ascending
  };
  std::vector<PieceMove> pieces() {
    std::vector<PieceMove> out;
    sortBySize();
    const std::size_t smallest = size(order_.back());
    for (const std::size_t a : order_) {
      if (size(a) < smallest + 2) break;
      refreshCuts(a);
      forEachPiece(a, [&](map::CellId) {
        if (!touchingReceivers(a)) return;
        std::vector<map::CellId> cells = piece_;
        std::sort(cells.begin(), cells.end());
        for (const std::size_t y : receivers_) {
          if (size(y) < size(a)) out.push_back({a, y, cells});
        }
      });
    }
    // A neighbour's single cell to the largest subarea: when every cell of the largest is a cut
    // cell (a chain), one cell more can close a loop and free a whole stretch of it to move.
    const std::size_t largest = order_.front();
    for (std::size_t x = 0; x < subareas_.size(); ++x) {
      if (x == largest) continue;
      refreshCuts(x);
      for (const map::CellId c : subareas_[x].cells) {
        if (movable(x, c) && touches(largest, c)) out.push_back({x, largest, {c}});
      }
    }
    return out;
  }

  int moved() const { return moved_; }

 private:
  // order_: the subareas, largest first (ties: lower index).
  void sortBySize() {
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::stable_sort(order_.begin(), order_.end(), [&](std::size_t x, std::size_t y) { return size(x) > size(y); });
  }

  // Calls f(c) with piece_ set to each piece of a at each of its cut cells c (not its start, held
  // by a alone): each part beyond c alone, then c with all of them, since c is what holds them
  // to the rest.
  template <typename F>
  void forEachPiece(std::size_t a, F&& f) {
    for (const map::CellId c : subareas_[a].cells) {
      const auto cc = static_cast<std::size_t>(c);
      if (c == starts_[a] || holders_[cc] != 1 || !cut_[a * n_ + cc]) continue;
      splitAt(a, c);
      const std::size_t parts = part_start_.size() - 1;
      for (std::size_t k = 0; k < parts; ++k) {
        piece_.assign(part_cells_.begin() + static_cast<std::ptrdiff_t>(part_start_[k]),
                      part_cells_.begin() + static_cast<std::ptrdiff_t>(part_start_[k + 1]));
        f(c);
      }
      piece_ = part_cells_;
      piece_.push_back(c);
      f(c);
    }
  }

  // receivers_ = the subareas other than a next to piece_, ascending; false when piece_ holds a
  // shared cell (which stays where it is) or touches none.
  bool touchingReceivers(std::size_t a) {
    receivers_.clear();
    for (const map::CellId x : piece_) {
      if (holders_[static_cast<std::size_t>(x)] != 1) return false;
    }
    for (const map::CellId x : piece_) {
      for (const map::CellId nb : graph_.neighbours(x)) {
        if (nb == map::kNoCell || holders(nb) == 0) continue;
        forHolders(nb, [&](std::size_t y) {
          if (y != a) receivers_.push_back(y);
        });
      }
    }
    std::sort(receivers_.begin(), receivers_.end());
    receivers_.erase(std::unique(receivers_.begin(), receivers_.end()), receivers_.end());
    return !receivers_.empty();
  }

  // Breadth-first from a over can_: the first layer holding a subarea with at least two cells
  // fewer than a; its smallest (then lowest index) is the receiver. chain_ = a, ..., receiver.
  bool findChain(std::size_t a) {
    const std::size_t m = subareas_.size();
    from_.assign(m, kNone);
    from_[a] = a;
    layer_.assign(1, a);
    while (!layer_.empty()) {
      next_.clear();
      std::size_t receiver = kNone;
      for (const std::size_t x : layer_) {
        for (std::size_t y = 0; y < m; ++y) {
          if (!can_[x * m + y] || from_[y] != kNone) continue;
          from_[y] = x;
          next_.push_back(y);
          if (size(y) + 2 <= size(a) && (receiver == kNone || size(y) < size(receiver) || (size(y) == size(receiver) && y < receiver)))
            receiver = y;
        }
      }
      if (receiver != kNone) {
        chain_.clear();
        for (std::size_t y = receiver; y != a; y = from_[y]) chain_.push_back(y);
        chain_.push_back(a);
        std::reverse(chain_.begin(), chain_.end());
        return true;
      }
      std::sort(next_.begin(), next_.end());
      layer_.swap(next_);
    }
    return false;
  }

  // Moves one cell along each link of chain_, from the receiver's end back to the giver, so each
  // giver still has its cuts as found; a link that no longer has a cell to pass (its receiver
  // just lost the cell the giver's border touched) undoes the links already moved. Each hop's
  // cell: most neighbours in the receiver less those in the giver, then lower cell id.
  bool applyChain() {
    done_.clear();
    for (std::size_t i = chain_.size() - 1; i > 0; --i) {
      const std::size_t from = chain_[i - 1];
      const std::size_t to = chain_[i];
      refreshCuts(from);
      map::CellId best = map::kNoCell;
      int best_score = 0;
      for (const map::CellId c : subareas_[from].cells) {
        if (!movable(from, c) || !touches(to, c)) continue;
        const int score = compactness(to, from, c);
        if (best == map::kNoCell || score > best_score) {
          best = c;
          best_score = score;
        }
      }
      if (best == map::kNoCell) {
        for (auto it = done_.rbegin(); it != done_.rend(); ++it) move(std::get<1>(*it), std::get<0>(*it), std::get<2>(*it));
        moved_ -= 2 * static_cast<int>(done_.size());
        return false;
      }
      move(from, to, best);
      done_.emplace_back(from, to, best);
    }
    return true;
  }

  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  struct Piece {
    std::size_t receiver = kNone;
    std::size_t gap = 0;  // |giver's size - receiver's size| after the move
    map::CellId cut = map::kNoCell;
    std::vector<map::CellId> cells;
  };

  // The cells of a without c that its start no longer reaches, grouped into 4-connected parts:
  // part k is part_cells_[part_start_[k] .. part_start_[k + 1]).
  void splitAt(std::size_t a, map::CellId c) {
    ++stamp_;
    if (mark_.size() != n_) mark_.assign(n_, 0);
    const auto inA = [&](map::CellId x) { return x != map::kNoCell && x != c && holds(a, x); };
    // Reached from the start: marked stamp_.
    queue_.assign(1, starts_[a]);
    mark_[static_cast<std::size_t>(starts_[a])] = stamp_;
    for (std::size_t q = 0; q < queue_.size(); ++q) {
      for (const map::CellId nb : graph_.neighbours(queue_[q])) {
        if (!inA(nb) || mark_[static_cast<std::size_t>(nb)] == stamp_) continue;
        mark_[static_cast<std::size_t>(nb)] = stamp_;
        queue_.push_back(nb);
      }
    }
    part_cells_.clear();
    part_start_.assign(1, 0);
    for (const map::CellId x : subareas_[a].cells) {
      if (x == c || mark_[static_cast<std::size_t>(x)] == stamp_) continue;
      const std::size_t first = part_cells_.size();
      part_cells_.push_back(x);
      mark_[static_cast<std::size_t>(x)] = stamp_;
      for (std::size_t q = first; q < part_cells_.size(); ++q) {
        for (const map::CellId nb : graph_.neighbours(part_cells_[q])) {
          if (!inA(nb) || mark_[static_cast<std::size_t>(nb)] == stamp_) continue;
          mark_[static_cast<std::size_t>(nb)] = stamp_;
          part_cells_.push_back(nb);
        }
      }
      part_start_.push_back(part_cells_.size());
    }
  }

  // piece_ (cut off from a's start at cut cell c) as a move from a to each subarea it touches.
  void considerPiece(std::size_t a, map::CellId c, Piece& best) {
    const std::size_t p = piece_.size();
    if (p == 0 || p + size(order_.back()) >= size(a) || !touchingReceivers(a)) return;
    for (const std::size_t y : receivers_) {
      if (p + size(y) >= size(a)) continue;  // the sum of squared sizes would not fall
      const std::size_t left = size(a) - p;
      const std::size_t right = size(y) + p;
      const std::size_t gap = left > right ? left - right : right - left;
      const bool better = best.receiver == kNone || gap < best.gap ||
                          (gap == best.gap && (size(y) < size(best.receiver) ||
                                               (size(y) == size(best.receiver) && (c < best.cut || (c == best.cut && y < best.receiver)))));
      if (!better) continue;
      best.receiver = y;
      best.gap = gap;
      best.cut = c;
      best.cells = piece_;
    }
  }

  // The robots holding cell c, in ascending order for a shared cell.
  template <typename F>
  void forHolders(map::CellId c, F&& f) const {
    const auto cc = static_cast<std::size_t>(c);
    if (holders_[cc] == 1) {
      f(owner_[cc]);
      return;
    }
    for (std::size_t i = shared_start_[cc]; i < shared_start_[cc + 1]; ++i) f(shared_[i]);
  }

  // can_[x * m + y]: x has a movable cell next to a cell of y. Only the rows and columns of
  // subareas that changed since the last call (dirty_) can differ, so only those are rebuilt:
  // a row from x's own cells, a column from the cells next to y's.
  void updateCan() {
    const std::size_t m = subareas_.size();
    if (can_.size() != m * m) can_.assign(m * m, 0);
    for (std::size_t d = 0; d < m; ++d) {
      if (!dirty_[d]) continue;
      for (std::size_t x = 0; x < m; ++x) can_[x * m + d] = 0;
      std::fill(can_.begin() + static_cast<std::ptrdiff_t>(d * m), can_.begin() + static_cast<std::ptrdiff_t>((d + 1) * m), 0);
    }
    for (std::size_t x = 0; x < m; ++x) {
      if (!dirty_[x]) continue;
      for (const map::CellId c : subareas_[x].cells) {
        if (!movable(x, c)) continue;
        for (const map::CellId nb : graph_.neighbours(c)) {
          if (nb == map::kNoCell || holders(nb) == 0) continue;
          forHolders(nb, [&](std::size_t y) {
            if (y != x) can_[x * m + y] = 1;
          });
        }
      }
    }
    for (std::size_t y = 0; y < m; ++y) {
      if (!dirty_[y]) continue;
      for (const map::CellId u : subareas_[y].cells) {
        for (const map::CellId c : graph_.neighbours(u)) {
          if (c == map::kNoCell || holders(c) == 0) continue;
          forHolders(c, [&](std::size_t x) {
            if (x != y && !dirty_[x] && movable(x, c)) can_[x * m + y] = 1;
          });
        }
      }
    }
    std::fill(dirty_.begin(), dirty_.end(), std::uint8_t{0});
  }

  std::size_t size(std::size_t r) const { return subareas_[r].cells.size(); }
  bool holds(std::size_t r, map::CellId c) const { return held_[r * n_ + static_cast<std::size_t>(c)] != 0; }
  int holders(map::CellId c) const { return holders_[static_cast<std::size_t>(c)]; }
  // c can leave robot r: held by r alone, not its start, not a cut cell (cuts fresh).
  bool movable(std::size_t r, map::CellId c) const {
    const auto cc = static_cast<std::size_t>(c);
    return c != starts_[r] && holders_[cc] == 1 && !cut_[r * n_ + cc];
  }
  bool touches(std::size_t r, map::CellId c) const {
    for (const map::CellId nb : graph_.neighbours(c)) {
      if (nb != map::kNoCell && holds(r, nb)) return true;
    }
    return false;
  }

  // Neighbours of c in the receiver minus those in the giver: a cell that sticks into the
  // receiver moves first, which keeps both borders short.
  int compactness(std::size_t to, std::size_t from, map::CellId c) const {
    int score = 0;
    for (const map::CellId nb : graph_.neighbours(c)) {
      if (nb == map::kNoCell) continue;
      score += (holds(to, nb) ? 1 : 0) - (holds(from, nb) ? 1 : 0);
    }
    return score;
  }

  void refreshCuts(std::size_t r) {
    if (fresh_[r]) return;
    const std::vector<map::CellId>& cells = subareas_[r].cells;
    cuts_.find(cells, starts_[r]);
    for (std::size_t k = 0; k < cells.size(); ++k) cut_[r * n_ + static_cast<std::size_t>(cells[k])] = cuts_.cut(k) ? 1 : 0;
    fresh_[r] = 1;
  }

  void move(std::size_t from, std::size_t to, map::CellId c) {
    std::vector<map::CellId>& give = subareas_[from].cells;
    std::vector<map::CellId>& take = subareas_[to].cells;
    give.erase(std::lower_bound(give.begin(), give.end(), c));
    take.insert(std::lower_bound(take.begin(), take.end(), c), c);
    held_[from * n_ + static_cast<std::size_t>(c)] = 0;
    held_[to * n_ + static_cast<std::size_t>(c)] = 1;
    owner_[static_cast<std::size_t>(c)] = to;
    fresh_[from] = fresh_[to] = 0;
    dirty_[from] = dirty_[to] = 1;
    ++moved_;
  }

  map::CellGraph graph_;
  std::span<const map::CellId> starts_;
  std::vector<Subarea>& subareas_;
  std::size_t n_;                       // cells on the grid
  std::vector<std::uint8_t> held_;      // robot-major: held_[r * n_ + c]
  std::vector<int> holders_;            // per cell
  std::vector<std::uint8_t> cut_;       // robot-major, valid for r's cells where fresh_[r]
  std::vector<std::uint8_t> fresh_;     // per robot
  detail::CutCells cuts_;
  std::vector<std::size_t> order_;
  std::vector<std::uint8_t> can_;  // can_[x * m + y]: x has a movable cell next to y
  std::vector<std::size_t> owner_;         // per cell held once: its holder
  std::vector<std::size_t> shared_start_;  // per cell: where its holders start in shared_ (cells held twice or more)
  std::vector<std::size_t> shared_;
  std::vector<std::uint8_t> dirty_;        // per robot: changed since can_ was last brought up to date
  std::vector<std::size_t> from_, layer_, next_, chain_;
  std::vector<std::tuple<std::size_t, std::size_t, map::CellId>> done_;  // (from, to, cell) this chain
  std::vector<int> mark_;  // per cell: == stamp_ when visited by the current splitAt
  int stamp_ = 0;
  std::vector<map::CellId> queue_, part_cells_, piece_;
  std::vector<std::size_t> part_start_, receivers_;
  int moved_ = 0;
};

}  // namespace

namespace {

// Single-cell and piece steps until none is left; the cells moved.
int settle(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition) {
  Balancer balancer(grid, starts, partition.subareas);
  // Each step lowers the sum of squared sizes by at least two, so this ends.
  while (balancer.step() || balancer.pieceStep()) {
  }
  return balancer.moved();
}

// (largest subarea, sum of squared sizes): what the look-ahead lowers.
std::pair<std::size_t, long long> spread(const Partition& p) {
  std::size_t most = 0;
  long long squares = 0;
  for (const Subarea& s : p.subareas) {
    most = std::max(most, s.cells.size());
    squares += static_cast<long long>(s.cells.size() * s.cells.size());
  }
  return {most, squares};
}

// Look-ahead: settles per balanceSubareas call, at most kLookaheadSettles and at most
// kLookaheadCellSettles / cells (each settles a copy of the partition: on a 256 x 256 map that is
// tens of milliseconds), how many hand-overs deep a trial goes and how many trials each depth
// keeps. With 256 settles a warehouse floor (1,141 cells, 12 robots) reached the rounding limit
// on 7 of 8 random starts in about a second; with 1024 on all 8 (the eighth in 1.9 s), and the
// learned planner's worst 20x20 plans with 12 / 16 robots came from 1.1333 / 1.1111 to the limit
// (README, "Maps"). 2048 gained nothing more there.
constexpr int kLookaheadSettles = 1024;
constexpr long kLookaheadCellSettles = 4'000'000;
constexpr int kLookaheadDepth = 3;
constexpr std::size_t kLookaheadBeam = 4;

std::size_t smallestSize(const Partition& p) {
  std::size_t least = static_cast<std::size_t>(-1);
  for (const Subarea& s : p.subareas) least = std::min(least, s.cells.size());
  return least;
}

struct Trial {
  Partition partition;
  int moved = 0;
  std::pair<std::size_t, long long> spread;
};

// Beam search over hand-overs of whole pieces (see balanceSubareas) from `from`: each depth
// settles every hand-over of the states kept, keeps the kLookaheadBeam with the smallest spread
// for the next depth, and the smallest spread of all is the answer when below from's.
std::optional<Trial> lookAhead(const map::CellGrid& grid, std::span<const map::CellId> starts, const Partition& from,
                               int& settles) {
  std::optional<Trial> best;
  auto best_spread = spread(from);
  std::vector<Trial> beam{{from, 0, spread(from)}};
  for (int depth = 0; depth < kLookaheadDepth && settles > 0 && !beam.empty(); ++depth) {
    std::vector<Trial> next;
    for (const Trial& state : beam) {
      if (state.spread.first < smallestSize(state.partition) + 2) continue;
      // Every state here is settled (balanceSubareas and each trial settle first).
      Partition probe = state.partition;
      Balancer balancer(grid, starts, probe.subareas);
      for (const auto& c : balancer.pieces()) {
        if (settles == 0) break;
        --settles;
        Trial trial{state.partition, state.moved, {}};
        auto& give = trial.partition.subareas[c.giver].cells;
        auto& take = trial.partition.subareas[c.receiver].cells;
        for (const map::CellId x : c.cells) give.erase(std::lower_bound(give.begin(), give.end(), x));
        take.insert(take.end(), c.cells.begin(), c.cells.end());
        std::sort(take.begin(), take.end());
        trial.moved += static_cast<int>(c.cells.size()) + settle(grid, starts, trial.partition);
        trial.spread = spread(trial.partition);
        if (trial.spread < best_spread) {
          best_spread = trial.spread;
          best = trial;
        }
        next.push_back(std::move(trial));
      }
    }
    // The kLookaheadBeam smallest spreads, the first found on ties.
    std::stable_sort(next.begin(), next.end(), [](const Trial& x, const Trial& y) { return x.spread < y.spread; });
    if (next.size() > kLookaheadBeam) next.resize(kLookaheadBeam);
    beam = std::move(next);
  }
  return best;
}

}  // namespace

int balanceSubareas(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition) {
  detail::checkPostPassInput("balanceSubareas", grid, starts, partition);
  int moved = settle(grid, starts, partition);
  // Stuck: a subarea hands one of its pieces to a smaller subarea it touches, even one that then
  // becomes larger than the giver, the steps go on from there, and so on up to kLookaheadDepth
  // hand-overs deep; the trial that ends with the smallest largest subarea (then sum of squared
  // sizes), if smaller than now, is kept, and the look-ahead starts again from it. This moves an
  // office behind a corridor to the neighbour at the corridor's mouth, which passes cells on.
  // Deterministic: trials in the order found, within a fixed number of settles.
  std::size_t cells = 0;
  for (const Subarea& s : partition.subareas) cells += s.cells.size();
  const std::size_t fair = partition.subareas.empty() ? 0 : (cells + partition.subareas.size() - 1) / partition.subareas.size();
  int settles = static_cast<int>(std::min<long>(kLookaheadSettles, kLookaheadCellSettles / std::max<long>(1, static_cast<long>(cells))));
  // At ceil(cells / m) the largest subarea cannot shrink: nothing to look for.
  while (settles > 0 && spread(partition).first > fair) {
    std::optional<Trial> best = lookAhead(grid, starts, partition, settles);
    if (!best) break;
    partition = std::move(best->partition);
    moved += best->moved;
  }
  return moved;
}

PostPassResult runPostPass(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition,
                           const PostPass& pass) {
  PostPassResult result;
  if (!pass.balance) {
    if (pass.trim) result.trimmed = trimOverlaps(grid, starts, partition);
    return result;
  }
  if (!pass.trim) {
    result.moved = balanceSubareas(grid, starts, partition);
    return result;
  }
  // Balancing evens out what a hand-over piles onto its receiver, so every hand-over may go ahead
  // (no cell stays shared). Around a hub that several subareas need, though, a shared cell can
  // give a shorter longest route than any split: both are tried, and the shorter longest route
  // wins, then the smaller overlap.
  Partition any = partition;
  PostPassResult any_result{trimOverlaps(grid, starts, any, HandOver::kAny), 0};
  any_result.moved = balanceSubareas(grid, starts, any);
  result.trimmed = trimOverlaps(grid, starts, partition, HandOver::kKeepLongest);
  result.moved = balanceSubareas(grid, starts, partition);
  const auto longest = [](const Partition& p) {
    std::size_t most = 0;
    for (const Subarea& s : p.subareas) most = std::max(most, s.cells.size());
    return most;
  };
  if (longest(any) <= longest(partition)) {
    partition = std::move(any);
    return any_result;
  }
  return result;
}

}  // namespace dodge::plan
