#include "dodge/monitor/verdict.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dodge/plan/metrics.hpp"

namespace dodge::monitor {
namespace {

std::string idWords(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    s += k == 0 ? "" : (k + 1 == ids.size() ? " and " : ", ");
    s += std::to_string(ids[k]);
  }
  return s;
}

std::string format(const char* f, double v) {
  char text[64];
  std::snprintf(text, sizeof text, f, v);
  return text;
}

}  // namespace

Verdict verdictOf(const FleetView& view) {
  Verdict v;
  const config::Mission& mission = view.mission();
  const map::CellGrid& grid = mission.grid;
  v.covered_mini_cells = view.coveredMiniCells();
  v.coverable_mini_cells = view.coverableMiniCells();
  v.coverage_fraction = view.coverageFraction();
  v.planned_ratio = view.ratio();

  // The cells each robot covered itself: all four mini-cells driven by it first.
  std::vector<std::vector<map::CellId>> covered(view.robots().size());
  for (map::CellId id = 0; id < grid.size(); ++id) {
    if (!grid.isFree(id)) continue;
    const map::Cell c = grid.cell(id);
    const int k = view.firstDriver({2 * c.row, 2 * c.col});
    if (k < 0) continue;
    bool all = true;
    for (int dr = 0; dr < 2; ++dr) {
      for (int dc = 0; dc < 2; ++dc) all = all && view.firstDriver({2 * c.row + dr, 2 * c.col + dc}) == k;
    }
    if (all) covered[static_cast<std::size_t>(k)].push_back(id);
  }
  bool all_planned = true;
  std::size_t longest = 0;
  for (std::size_t k = 0; k < view.robots().size(); ++k) {
    const RobotView& r = view.robots()[k];
    all_planned = all_planned && r.has_plan;
    plan::Subarea subarea;
    subarea.cells = covered[k];
    if (!r.dead) {
      // A live robot: its last plan, and what it covered on earlier routes (an execution re-plan
      // leaves those out of the new one).
      subarea.cells.insert(subarea.cells.end(), r.plan.subarea_cells.begin(), r.plan.subarea_cells.end());
      std::sort(subarea.cells.begin(), subarea.cells.end());
      subarea.cells.erase(std::unique(subarea.cells.begin(), subarea.cells.end()), subarea.cells.end());
    }
    // Its whole drive: earlier routes, then the last one (a dead robot only as far as it got).
    longest = std::max<std::size_t>(longest, r.driven_before + (r.dead ? r.covered : r.plan.route.size()));
    v.final_assignment.subareas.push_back(std::move(subarea));
  }
  v.double_covered_mini_cells = view.multiplyDrivenMiniCells();
  v.overlap = plan::computeMetrics(grid, v.final_assignment).overlap_cells;
  const double ideal = view.robots().empty() ? 0.0 : static_cast<double>(v.coverable_mini_cells) / static_cast<double>(view.robots().size());
  v.final_ratio = all_planned && ideal > 0.0 ? static_cast<double>(longest) / ideal : 0.0;

  const auto first = view.firstAccepted();
  for (const RobotView& r : view.robots()) {
    if (!r.dead) continue;
    Death d;
    d.id = r.id;
    d.at_s = first ? std::chrono::duration<double>(r.declared - *first).count() : 0.0;
    for (const ReplanView& replan : view.replans()) {
      if (replan.superseded) continue;
      if (std::find(replan.commit.dead_ids.begin(), replan.commit.dead_ids.end(), static_cast<std::uint32_t>(r.id)) ==
          replan.commit.dead_ids.end())
        continue;
      for (const auto p : replan.commit.participant_ids) d.replanned_by.push_back(static_cast<int>(p));
      break;
    }
    v.deaths.push_back(std::move(d));
  }

  bool settled = view.allFinished();
  if (view.complete()) {
    v.state = Verdict::State::complete;
    v.words = "complete";
    if (!v.deaths.empty()) {
      v.words += " despite " + std::to_string(v.deaths.size()) + (v.deaths.size() == 1 ? " death: " : " deaths: ");
      for (std::size_t k = 0; k < v.deaths.size(); ++k) {
        const Death& d = v.deaths[k];
        v.words += (k == 0 ? "" : "; ") + ("robot " + std::to_string(d.id) + " at " + format("%.1f", d.at_s) + " s");
        v.words += d.replanned_by.empty() ? ", its cells not re-planned" : ", re-planned by " + idWords(d.replanned_by);
      }
    }
  } else if (settled) {
    v.state = Verdict::State::incomplete;
    v.words = "incomplete: " + std::to_string(v.coverable_mini_cells - v.covered_mini_cells) + " of " +
              std::to_string(v.coverable_mini_cells) + " mini-cells not driven";
  } else {
    // Rounded down, so that 100.0% means complete.
    v.words = "running: " + format("%.1f", std::floor(1000.0 * v.coverage_fraction) / 10.0) + "% driven";
  }
  return v;
}

std::string verdictLine(const Verdict& v) {
  return v.words + ", planned ratio " + format("%.3f", v.planned_ratio) + ", final ratio " + format("%.3f", v.final_ratio) +
         ", overlap " + std::to_string(v.overlap) + " cells" +
         (v.double_covered_mini_cells > 0 ? ", driven twice " + std::to_string(v.double_covered_mini_cells) + " mini-cells" : "");
}

}  // namespace dodge::monitor
