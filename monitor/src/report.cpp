#include "dodge/monitor/report.hpp"

#include <cmath>
#include <cstdio>
#include <system_error>

#include "dodge/core/error.hpp"
#include "dodge/io/plan_json.hpp"
#include "dodge/io/plan_svg.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/route/stc.hpp"

namespace dodge::monitor {
namespace {

nlohmann::json robotJson(const FleetView& view, const RobotView& r, Clock::time_point now) {
  nlohmann::json j;
  j["id"] = r.id;
  j["start"] = {r.start.row, r.start.col};
  j["heard"] = r.heard;
  j["alive"] = view.alive(r, now);
  j["state"] = view.reportedState(r, now);
  j["state_name"] = stateName(view.reportedState(r, now));
  j["incarnation"] = r.incarnation;
  j["restarts"] = r.restarts;
  j["dead"] = r.dead;
  j["detection_s"] = r.dead ? nlohmann::json(r.detection_s) : nlohmann::json(nullptr);
  j["came_back"] = r.came_back;
  j["seconds_since_heard"] =
      r.heard ? nlohmann::json(std::chrono::duration<double>(now - r.last_heard).count()) : nlohmann::json(nullptr);
  j["has_plan"] = r.has_plan;
  j["epoch"] = r.plan.epoch;
  j["subarea_cells"] = r.plan.subarea_cells.size();
  j["route_length"] = r.plan.route.size();
  j["mini_cells_covered"] = r.covered;
  j["current"] = r.covered > 0 ? nlohmann::json{r.current.row, r.current.col} : nlohmann::json(nullptr);
  j["replica_digest"] = r.plan.replica_digest;
  return j;
}

nlohmann::json rejectedJson(const FleetView& view) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < kMonitorRejectionKinds; ++k) {
    const auto reason = static_cast<MonitorRejection>(k);
    j[jsonKey(reason)] = view.rejected(reason);
  }
  return j;
}

// The driven part of a route as planToSvg should draw it. planToSvg draws closed tours, so a
// prefix that is not yet the whole tour is walked there and back: the closing edge then
// retraces the prefix instead of cutting across the subarea.
route::Route drivenRoute(const RobotView& r) {
  route::Route out;
  for (std::uint32_t k = 0; k < r.covered; ++k) out.waypoints.push_back({r.plan.route[k].row, r.plan.route[k].col});
  out.turns = out.waypoints.empty() ? 0 : route::countTurns(out.waypoints);
  if (r.covered < r.plan.route.size()) {
    for (std::size_t k = out.waypoints.size(); k-- > 2;) out.waypoints.push_back(out.waypoints[k - 1]);
  }
  return out;
}

}  // namespace

nlohmann::json reportJson(const FleetView& view, Clock::time_point now) {
  nlohmann::json j;
  j["mission"] = view.mission().source;
  j["mission_hash"] = view.missionHash();
  j["epoch"] = view.epoch();
  const auto first = view.firstAccepted();
  j["elapsed_s"] = first ? std::chrono::duration<double>(now - *first).count() : 0.0;
  j["robots"] = nlohmann::json::array();
  for (const auto& r : view.robots()) j["robots"].push_back(robotJson(view, r, now));
  j["coverable_mini_cells"] = view.coverableMiniCells();
  j["covered_mini_cells"] = view.coveredMiniCells();
  j["coverage_fraction"] = view.coverageFraction();
  j["complete"] = view.complete();
  j["all_finished"] = view.allFinished();
  j["overlap"] = view.overlap();
  j["ratio"] = view.ratio();
  j["replicas_agree"] = view.replicasAgree();
  j["rejected"] = rejectedJson(view);
  j["rejected_total"] = view.rejectedTotal();
  j["restarts"] = view.restarts();
  j["replans"] = nlohmann::json::array();
  for (const auto& r : view.replans()) {
    j["replans"].push_back({{"epoch", r.commit.epoch},
                            {"coordinator", r.commit.coordinator_id},
                            {"kind", r.commit.execution ? "execution" : "planning"},
                            {"dead", r.commit.dead_ids},
                            {"participants", r.commit.participant_ids},
                            {"replan_s", r.replan_s ? nlohmann::json(*r.replan_s) : nlohmann::json(nullptr)}});
  }
  return j;
}

std::string reportSvg(const FleetView& view) {
  const config::Mission& mission = view.mission();
  io::PlanRecord record;
  char title[96];
  // Rounded down as in the terminal view, so 100.0% means complete.
  std::snprintf(title, sizeof title, "monitor, %.1f%% driven", std::floor(1000.0 * view.coverageFraction()) / 10.0);
  record.planner = title;
  record.map_source = mission.source;
  record.grid = &mission.grid;
  for (const auto& r : view.robots()) {
    record.robot_ids.push_back(r.id);
    record.starts.push_back(mission.grid.id(r.start));
    record.partition.subareas.push_back({std::vector<map::CellId>(r.plan.subarea_cells.begin(), r.plan.subarea_cells.end())});
    if (r.covered > 0) record.routes.push_back({r.id, drivenRoute(r)});
  }
  record.metrics = plan::computeMetrics(mission.grid, record.partition);
  return io::planToSvg(record);
}

void writeReport(const FleetView& view, Clock::time_point now, const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the report folder: " + error.message());
  io::writeTextFile(dir / "report.json", reportJson(view, now).dump(2) + "\n");
  io::writeTextFile(dir / "report.svg", reportSvg(view));
}

}  // namespace dodge::monitor
