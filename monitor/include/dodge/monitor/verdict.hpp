#pragma once
// The one account of how a mission went, computed from the fleet view in one place: every output
// of the monitor (the terminal, report.json, report.svg) reads it, so they cannot disagree.
//
// - coverage: mini-cells driven (the union over every robot's driven prefix of its current
//   route, a dead robot's included), of those the map has;
// - the final assignment: what each robot covered itself (cells whose four mini-cells it drove
//   first, on any route) and, for a live robot, its last plan; a dead robot holds only what it
//   covered (the rest was re-planned away from it). Its overlap is r_o of eq. (4) over those
//   subareas, in cells, and its ratio the longest drive (a robot's earlier routes as far as it
//   drove them, then its last route, or a dead robot's driven part) over coverable mini-cells /
//   robots: how long the mission took against an even split;
// - the planned ratio: that of the first complete plan, before any death (what the planner did);
// - deaths: who, when (seconds from the mission's first message to the fleet's verdict) and
//   which robots re-planned its cells;
// - the state in words: "running: 45.2% driven", "complete", "complete despite 1 death: robot 1
//   at 6.8 s, re-planned by 0 and 3", "incomplete: 12 of 2008 mini-cells not driven".

#include <string>
#include <vector>

#include "dodge/monitor/fleet_view.hpp"
#include "dodge/plan/planner.hpp"

namespace dodge::monitor {

struct Death {
  int id = 0;
  double at_s = 0.0;              // when the fleet declared it dead, from the mission's start
  std::vector<int> replanned_by;  // the participants of the re-plan that took its cells
};

struct Verdict {
  enum class State { running, complete, incomplete };
  State state = State::running;
  int covered_mini_cells = 0;
  int coverable_mini_cells = 0;
  double coverage_fraction = 0.0;
  double planned_ratio = 0.0;  // 0 until every robot has planned
  double final_ratio = 0.0;    // 0 until every robot has planned
  int overlap = 0;             // cells, of the final assignment
  int double_covered_mini_cells = 0;  // driven by more than one robot (FleetView::multiplyDrivenMiniCells)
  std::vector<Death> deaths;
  std::string words;
  plan::Partition final_assignment;  // per robot of the mission, in its order
};

Verdict verdictOf(const FleetView& view);

// "complete despite 1 death: ..., planned ratio 1.004, final ratio 1.482, overlap 0 cells":
// the words and the figures, as the picture's title and the terminal's last line print them.
std::string verdictLine(const Verdict& verdict);

}  // namespace dodge::monitor
