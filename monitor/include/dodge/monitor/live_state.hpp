#pragma once
// What the browser view shows, as one JSON document built from the fleet view and its verdict
// (verdict.hpp), so the page says what report.json and the terminal say. No file paths: the
// mission is named by its hash.
//
// Keys: sent_ms (wall clock, ms since the Unix epoch: the page measures its delay with it),
// mission_hash (hex), elapsed_s, verdict {state, words, line}, coverage_fraction,
// grid {rows, cols, blocked ("0"/"1" per cell, row-major)}, robots [{id, colour, alive, dead,
// state, covered, route_length, current [mini row, mini col] or null, subarea [cell ids]}],
// events [{t_s, robot, event}] (the last 40).

#include <nlohmann/json.hpp>

#include "dodge/monitor/fleet_view.hpp"

namespace dodge::monitor {

nlohmann::json liveState(const FleetView& view, Clock::time_point now);

}  // namespace dodge::monitor
