#pragma once
// A cell that several subareas hold needs one sweep, not several. Learned and tree-growing
// planners can claim a cell twice (DODGE's candidates, eq. (2), include other robots' cells);
// this pass takes the extra claims back while every subarea stays 4-connected and keeps its
// start, so every STC route still exists and the same cells stay covered. Two moves, repeated
// until neither applies:
//   drop       a shared cell leaves a holder that stays connected without it; the largest
//              subarea sheds first.
//   hand over  a shared cell c that holder a needs (a cut cell of a): a gives c and the part of
//              its subarea beyond c to another holder b, connected to it through c, when b then
//              has no more cells than the largest subarea (HandOver::kKeepLongest) or always
//              (HandOver::kAny, for a balancing pass after). The largest a first, then the
//              smallest b after.
// With kKeepLongest neither move makes the longest route longer; with kAny no shared cell is
// left (some holder of every cell can give it up). Each move removes at least one surplus claim,
// so the pass ends. Deterministic (ties: lower robot index, then lower cell id): every robot that
// runs it on the same plan gets the same subareas.

#include <span>

#include "dodge/map/cell_grid.hpp"
#include "dodge/plan/planner.hpp"

namespace dodge::plan {

enum class HandOver {
  kKeepLongest,  // only when the receiver stays no larger than the largest subarea
  kAny,          // whatever the receiver's size: a balancing pass evens the sizes afterwards
};

// Trims `partition` in place (subareas stay sorted ascending); returns the overlap it removed:
// how many surplus claims (holders beyond the first, summed over cells) are gone. Each subarea
// must be 4-connected and hold starts[k]; a cell no move can free stays shared. Throws
// std::invalid_argument for a cell off the grid or a starts/subareas count mismatch.
int trimOverlaps(const map::CellGrid& grid, std::span<const map::CellId> starts, Partition& partition,
                 HandOver hand_over = HandOver::kKeepLongest);

}  // namespace dodge::plan
