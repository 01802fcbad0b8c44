#pragma once
// plan.json: what a script needs to read a plan back. Top-level keys:
//   planner, map {source, rows, cols, resolution, origin}, metrics {ideal_max, max, min, ratio,
//   overlap_cells, overlap_rate, uncovered_cells, full_coverage, plan_seconds, robots,
//   coverable_cells}, subareas [{robot, start [row, col], cells [[row, col], ...]}],
//   routes (route::routesToJson), unreachable {cells, m2, regions [{cells, first [row, col],
//   last [row, col]}]}: free cells of the map no start reaches, left out of the plan (the
//   metrics are over the reachable area).

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dodge/map/cell_grid.hpp"
#include "dodge/map/reachable.hpp"
#include "dodge/plan/bottleneck.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/plan/planner.hpp"
#include "dodge/route/waypoints.hpp"

namespace dodge::io {

// Everything one planning run produced, for the writers. Pointers and references stay owned by
// the caller.
struct PlanRecord {
  std::string planner;
  std::string map_source;
  const map::CellGrid* grid = nullptr;
  std::vector<int> robot_ids;        // robot_ids[k] is robot k's id as the map or user named it
  std::vector<map::CellId> starts;   // starts[k]
  plan::Partition partition;         // subareas[k]
  std::vector<route::RobotRoute> routes;
  plan::Metrics metrics;
  std::vector<map::CellId> unreachable;            // free cells of the map left out, ascending
  std::vector<map::FreeRegion> unreachable_regions;  // their regions, largest first
  plan::BottleneckBound bound;  // the best any connected split without shared cells can do here
  // For pictures of what happened rather than what was planned (the monitor's report): the title
  // in place of the planner's figures, cells nobody drove (drawn in red), cells handed over in a
  // re-plan (a dashed outline), and legend entries (fill colour, label) under the map.
  std::string title;
  std::vector<map::CellId> alarm;
  std::vector<map::CellId> outlined;
  std::vector<std::pair<std::string, std::string>> legend;
};

nlohmann::json metricsToJson(const plan::Metrics& metrics);
nlohmann::json planToJson(const PlanRecord& record);

// Writes `text` to `path`, replacing it; throws dodge::InputError naming the path on failure.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

}  // namespace dodge::io
