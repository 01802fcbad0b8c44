#pragma once
// What a planner does with its subareas after the last round: the one switch set of the learned
// planner, the daemons' missions and the benchmark (runPostPass in balance.hpp runs it).

namespace dodge::plan {

struct PostPass {
  bool trim = true;     // trimOverlaps (overlap_trim.hpp); off: keep cells claimed twice in every holder
  bool balance = true;  // balanceSubareas (balance.hpp); off: the sizes the planner chose
};

}  // namespace dodge::plan
