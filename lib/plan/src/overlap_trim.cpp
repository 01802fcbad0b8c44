#include "dodge/plan/overlap_trim.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

#include "dodge/map/cell_graph.hpp"
#include "cut_cells.hpp"

namespace dodge::plan {
namespace {

// The trim's state: the subareas, who holds each cell, and scratch for the searches.
class Trimmer {
 public:
  Trimmer(const map::CellGrid& grid, std::span<const map::CellId> starts, std::vector<Subarea>& subareas, HandOver hand_over)
      : hand_over_(hand_over),
        graph_(grid),
        starts_(starts),
        subareas_(subareas),
        holders_(static_cast<std::size_t>(grid.size()), 0),
        seen_(static_cast<std::size_t>(grid.size()), 0),
        cuts_(graph_),
        order_(subareas.size()) {
    for (const Subarea& s : subareas_) {
      for (const map::CellId c : s.cells) ++holders_[static_cast<std::size_t>(c)];
    }
  }

  // Drops one shared cell from the largest subarea that can spare one; false when none can.
  bool dropOne() {
    sortBySize();
    for (const std::size_t r : order_) {
      std::vector<map::CellId>& cells = subareas_[r].cells;
      if (std::none_of(cells.begin(), cells.end(), [&](map::CellId c) { return shared(r, c); })) continue;
      cuts_.find(cells, starts_[r]);
      for (std::size_t k = 0; k < cells.size(); ++k) {
        if (!shared(r, cells[k]) || cuts_.cut(k)) continue;
        --holders_[static_cast<std::size_t>(cells[k])];
        cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(k));
        ++removed_;
        return true;
      }
    }
    return false;
  }

  // A shared cell c that robot a needs to stay connected: a gives c and everything beyond it (the
  // part of its subarea cut off from its start without c) to another holder b of c, which stays
  // connected through c. With kKeepLongest only when b ends up no larger than the largest
  // subarea, so the longest route does not grow; the largest a first, then the smallest
  // resulting b. False when none.
  bool handOverOne() {
    sortBySize();
    const bool bounded = hand_over_ == HandOver::kKeepLongest;
    const std::size_t limit = subareas_[order_.front()].cells.size();  // the longest route's cells
    for (const std::size_t a : order_) {
      const std::vector<map::CellId>& cells = subareas_[a].cells;
      std::size_t best_size = std::numeric_limits<std::size_t>::max();
      std::size_t best_to = 0;
      map::CellId best_cell = map::kNoCell;
      for (const map::CellId c : cells) {
        if (!shared(a, c)) continue;
        beyond(a, c, moved_);
        for (std::size_t b = 0; b < subareas_.size(); ++b) {
          const auto& to = subareas_[b].cells;
          if (b == a || !std::binary_search(to.begin(), to.end(), c)) continue;
          std::size_t size = to.size();
          for (const map::CellId x : moved_) size += std::binary_search(to.begin(), to.end(), x) ? 0 : 1;
          if ((!bounded || size <= limit) && size < best_size) {
            best_size = size;
            best_to = b;
            best_cell = c;
            best_moved_ = moved_;
          }
        }
      }
      if (best_cell == map::kNoCell) continue;
      handOver(a, best_to, best_cell, best_moved_);
      return true;
    }
    return false;
  }

  int removed() const { return removed_; }

 private:
  bool shared(std::size_t r, map::CellId c) const { return c != starts_[r] && holders_[static_cast<std::size_t>(c)] > 1; }

  // Robots by subarea size, largest first (ties: lower index).
  void sortBySize() {
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t x, std::size_t y) { return subareas_[x].cells.size() > subareas_[y].cells.size(); });
  }

  // The cells of robot r's subarea that its start cannot reach without c (c excluded), ascending.
  void beyond(std::size_t r, map::CellId c, std::vector<map::CellId>& out) {
    const std::vector<map::CellId>& cells = subareas_[r].cells;
    for (const map::CellId x : cells) seen_[static_cast<std::size_t>(x)] = 1;  // 1: in the subarea
    seen_[static_cast<std::size_t>(c)] = 0;
    queue_.assign(1, starts_[r]);
    seen_[static_cast<std::size_t>(starts_[r])] = 2;  // 2: reached from the start
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      for (const map::CellId n : graph_.neighbours(queue_[head])) {
        if (n == map::kNoCell || seen_[static_cast<std::size_t>(n)] != 1) continue;
        seen_[static_cast<std::size_t>(n)] = 2;
        queue_.push_back(n);
      }
    }
    out.clear();
    for (const map::CellId x : cells) {
      if (seen_[static_cast<std::size_t>(x)] == 1) out.push_back(x);
      seen_[static_cast<std::size_t>(x)] = 0;
    }
  }

  // Moves c and `moved` (beyond(a, c)) from robot a to robot b.
  void handOver(std::size_t a, std::size_t b, map::CellId c, const std::vector<map::CellId>& moved) {
    std::vector<map::CellId>& from = subareas_[a].cells;
    std::vector<map::CellId>& to = subareas_[b].cells;
    --holders_[static_cast<std::size_t>(c)];
    ++removed_;
    // A moved cell b held already loses a holder; the others only change hands.
    for (const map::CellId x : moved) {
      if (!std::binary_search(to.begin(), to.end(), x)) continue;
      --holders_[static_cast<std::size_t>(x)];
      ++removed_;
    }
    merged_.clear();
    std::set_union(to.begin(), to.end(), moved.begin(), moved.end(), std::back_inserter(merged_));
    to.swap(merged_);
    kept_.clear();
    std::set_difference(from.begin(), from.end(), moved.begin(), moved.end(), std::back_inserter(kept_));
    kept_.erase(std::find(kept_.begin(), kept_.end(), c));
    from.swap(kept_);
  }

  HandOver hand_over_;
  map::CellGraph graph_;
  std::span<const map::CellId> starts_;
  std::vector<Subarea>& subareas_;
  std::vector<int> holders_;            // per cell
  std::vector<std::uint8_t> seen_;      // per cell, scratch for beyond(), 0 between calls
  std::vector<map::CellId> queue_, moved_, best_moved_, merged_, kept_;
  detail::CutCells cuts_;
  std::vector<std::size_t> order_;
  int removed_ = 0;
};

}  // namespace

int trimOverlaps(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition,
                 HandOver hand_over) {
  detail::checkPostPassInput("trimOverlaps", grid, starts, partition);
  Trimmer trimmer(grid, starts, partition.subareas, hand_over);
  // Each step lowers the count of surplus holders by at least one, so this ends.
  while (trimmer.dropOne() || trimmer.handOverOne()) {
  }
  return trimmer.removed();
}

}  // namespace dodge::plan
