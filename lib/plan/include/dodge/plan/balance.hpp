#pragma once
// Evens out subarea sizes after the policy has split the area. A robot's STC route over k cells
// has 4k steps (metrics.hpp), so the mission ends when the largest subarea is swept; the policy's
// subareas differ by a few cells to a few dozen (its reward, eq. (4), only sees the longest
// route). This pass moves single border cells from a larger subarea to a neighbouring one that
// has at least two cells fewer, so the sum of squared sizes falls with every move and the pass
// ends; the largest subarea gives first. A moved cell is held by the giver alone, is not its
// start and is not a cut cell of it, so both subareas stay 4-connected and keep their starts,
// and the covered cells and the overlap do not change.
//
// When no single cell can move, a piece moves whole: the part of a larger subarea that hangs off
// the rest through one of its cut cells goes to a subarea it touches that has more than its size
// fewer cells. When nothing moves either way, a bounded look-ahead hands pieces (and single cells
// to the largest subarea) over even where that alone is no better, goes on balancing from there
// up to three hand-overs deep, and keeps the result if its largest subarea is smaller. Each of
// these lowers the largest subarea or the sum of squared sizes, so the pass ends.
//
// This is not part of the paper: the policy decides where the subareas lie, and this pass only
// shifts their borders. Deterministic (ties: smaller receiver, then the cell with more
// neighbours in the receiver than in the giver, then lower cell id, then lower robot index).

#include <span>

#include "dodge/map/cell_grid.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/plan/post_pass.hpp"

namespace dodge::plan {

// Balances `partition` in place (subareas stay sorted ascending); returns how many cells moved.
// Each subarea must be 4-connected and hold starts[k]. Throws std::invalid_argument for a cell off
// the grid or a starts/subareas count mismatch.
int balanceSubareas(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition);

struct PostPassResult {
  int trimmed = 0;  // surplus claims removed
  int moved = 0;    // cells moved by balancing
};

// Trims, then balances. With both on, the trim hands cells over whatever the receiver's size
// (HandOver::kAny), which leaves no cell shared, and the balancing evens the sizes after.
PostPassResult runPostPass(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition,
                           const PostPass& pass);

}  // namespace dodge::plan
