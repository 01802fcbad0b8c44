#pragma once
// The monitor's record of a mission, written when it ends (or on request) so that a run can be
// checked afterwards without the terminal: report.json for scripts, report.svg for people (the
// plans as `dodge plan` draws them, with the routes driven so far).
//
// report.json's keys: mission, mission_hash, epoch, elapsed_s, robots [{id, start [row, col],
// heard, alive, state, state_name, incarnation, restarts, seconds_since_heard (null if never
// heard), has_plan, epoch, subarea_cells, route_length, mini_cells_covered, current [row, col]
// (null before any progress), replica_digest}], coverable_mini_cells, covered_mini_cells,
// coverage_fraction, complete, all_finished, overlap, ratio, replicas_agree, verdict {state,
// words, line, coverage_fraction, planned_ratio, final_ratio, overlap, deaths [{id, at_s,
// replanned_by}]} (verdict.hpp), timeline {events [{t_s, robot, event, epoch}], driven {robot id:
// [[t_s, mini-cells driven], ...]}}, rejected {unknown_robot: n, ...}, rejected_total, restarts.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "dodge/monitor/fleet_view.hpp"

namespace dodge::monitor {

nlohmann::json reportJson(const FleetView& view, Clock::time_point now);

// io::planToSvg of the verdict's final assignment, titled with its line: each robot's route is
// its driven prefix, cells re-planned away from a dead robot are outlined, cells nobody drove
// (once the fleet has stopped) are red, and a legend names the robots. A robot without a plan
// has an empty subarea and no route.
std::string reportSvg(const FleetView& view);

// The timeline: every robot's events on a time axis from the mission's first message (heard,
// planned, declared dead, new route, finished; a committed re-plan across all rows), then the
// mini-cells each robot has driven over time (all its routes together), so a stall or a slow
// re-plan shows at a glance.
std::string timelineSvg(const FleetView& view, Clock::time_point now);

// Writes dir/report.json, dir/report.svg and dir/timeline.svg, creating `dir` if needed; throws dodge::InputError
// naming the path that could not be made or written.
void writeReport(const FleetView& view, Clock::time_point now, const std::filesystem::path& dir);

}  // namespace dodge::monitor
