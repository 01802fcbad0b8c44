#include "dodge/monitor/report.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>
#include <system_error>

#include "dodge/core/error.hpp"
#include "dodge/io/plan_json.hpp"
#include "dodge/io/plan_svg.hpp"
#include "dodge/plan/metrics.hpp"
#include "dodge/route/stc.hpp"
#include "dodge/monitor/verdict.hpp"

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
  j["driven_mini_cells"] = r.driven_before + r.covered;  // on every route it had
  j["transit_mini_cells"] = view.transitMiniCells(r);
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
  // Double coverage: mini-cells more than one robot drove (re-plans, a partition's two sides).
  const double mini_m2 = view.mission().grid.geometry().resolution * view.mission().grid.geometry().resolution;
  j["double_covered_mini_cells"] = view.multiplyDrivenMiniCells();
  j["double_covered_m2"] = view.multiplyDrivenMiniCells() * mini_m2;
  j["transit_mini_cells"] = view.transitMiniCells();
  j["all_finished"] = view.allFinished();
  j["security"] = {{"on", view.security().on},
                   {"refused_participants", view.security().refused_participants},
                   {"refused_messages", view.security().refused_messages},
                   {"refused_messages_by_topic", view.security().refused_messages_by_topic}};
  j["overlap"] = view.overlap();
  j["ratio"] = view.ratio();
  j["replicas_agree"] = view.replicasAgree();
  const Verdict verdict = verdictOf(view);
  nlohmann::json deaths = nlohmann::json::array();
  for (const Death& d : verdict.deaths) deaths.push_back({{"id", d.id}, {"at_s", d.at_s}, {"replanned_by", d.replanned_by}});
  j["verdict"] = {{"state", verdict.state == Verdict::State::complete     ? "complete"
                            : verdict.state == Verdict::State::incomplete ? "incomplete"
                                                                          : "running"},
                  {"words", verdict.words},
                  {"line", verdictLine(verdict)},
                  {"coverage_fraction", verdict.coverage_fraction},
                  {"planned_ratio", verdict.planned_ratio},
                  {"final_ratio", verdict.final_ratio},
                  {"overlap", verdict.overlap},
                  {"double_covered_mini_cells", verdict.double_covered_mini_cells},
                  {"deaths", deaths}};
  const auto origin = view.firstAccepted().value_or(now);
  const auto since = [&](Clock::time_point t) { return std::chrono::duration<double>(t - origin).count(); };
  nlohmann::json events = nlohmann::json::array();
  for (const TimelineEvent& e : view.events()) {
    events.push_back({{"t_s", since(e.at)}, {"robot", e.robot}, {"event", std::string(toString(e.kind))}, {"epoch", e.epoch}});
  }
  nlohmann::json driven = nlohmann::json::object();
  for (const DriveSample& d : view.driveSamples()) {
    driven[std::to_string(view.robots()[d.robot_index].id)].push_back({since(d.at), d.driven});
  }
  j["timeline"] = {{"events", events}, {"driven", driven}};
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
                            {"superseded", r.superseded},
                            {"dead_progress", r.commit.dead_progress},
                            {"replan_s", r.replan_s ? nlohmann::json(*r.replan_s) : nlohmann::json(nullptr)}});
  }
  return j;
}

std::string reportSvg(const FleetView& view) {
  const config::Mission& mission = view.mission();
  const map::CellGrid& grid = mission.grid;
  const Verdict verdict = verdictOf(view);
  io::PlanRecord record;
  record.planner = "monitor";
  record.title = verdictLine(verdict);
  record.map_source = mission.source;
  record.grid = &grid;
  record.partition = verdict.final_assignment;
  for (const auto& r : view.robots()) {
    record.robot_ids.push_back(r.id);
    record.starts.push_back(grid.id(r.start));
    if (r.covered > 0) record.routes.push_back({r.id, drivenRoute(r)});
  }
  // Cells re-planned away from a dead robot: in its plan but not covered by it.
  std::set<map::CellId> outlined;
  for (std::size_t k = 0; k < view.robots().size(); ++k) {
    const RobotView& r = view.robots()[k];
    if (!r.dead) continue;
    const auto& driven = verdict.final_assignment.subareas[k].cells;
    for (const auto c : r.plan.subarea_cells) {
      if (!std::binary_search(driven.begin(), driven.end(), static_cast<map::CellId>(c))) outlined.insert(static_cast<map::CellId>(c));
    }
  }
  record.outlined.assign(outlined.begin(), outlined.end());
  // Cells with a mini-cell nobody drove, once the fleet has stopped driving.
  if (verdict.state == Verdict::State::incomplete) {
    for (map::CellId id = 0; id < grid.size(); ++id) {
      if (!grid.isFree(id)) continue;
      const map::Cell c = grid.cell(id);
      bool all = true;
      for (int dr = 0; dr < 2; ++dr) {
        for (int dc = 0; dc < 2; ++dc) all = all && view.driveCount({2 * c.row + dr, 2 * c.col + dc}) > 0;
      }
      if (!all) record.alarm.push_back(id);
    }
  }
  for (std::size_t k = 0; k < view.robots().size(); ++k) {
    const RobotView& r = view.robots()[k];
    std::string label = "robot " + std::to_string(r.id);
    for (const Death& d : verdict.deaths) {
      if (d.id != r.id) continue;
      char at[32];
      std::snprintf(at, sizeof at, "%.1f", d.at_s);
      label += ": dead at " + std::string(at) + " s, drove " + std::to_string(verdict.final_assignment.subareas[k].cells.size()) + " cells";
    }
    record.legend.push_back({io::robotColour(static_cast<int>(k)), label});
  }
  if (!record.outlined.empty()) record.legend.push_back({"white", "dashed: re-planned from a dead robot"});
  if (!record.alarm.empty()) record.legend.push_back({"#e31a1c", "not driven"});
  record.metrics = plan::computeMetrics(grid, record.partition);
  return io::planToSvg(record);
}

std::string timelineSvg(const FleetView& view, Clock::time_point now) {
  const auto origin = view.firstAccepted().value_or(now);
  const auto since = [&](Clock::time_point t) { return std::chrono::duration<double>(t - origin).count(); };
  const std::size_t robots = view.robots().size();
  double end_s = std::max(1.0, since(now));
  std::uint32_t most = 1;
  for (const DriveSample& d : view.driveSamples()) most = std::max(most, d.driven);
  constexpr double kLeft = 70.0, kWidth = 820.0, kRow = 16.0, kTop = 34.0, kPlot = 220.0;
  const double events_h = kRow * static_cast<double>(robots);
  const double plot_top = kTop + events_h + 40.0;
  const double height = plot_top + kPlot + 40.0;
  const auto x = [&](double t) { return kLeft + kWidth * t / end_s; };
  std::ostringstream svg;
  svg.setf(std::ios::fixed);
  svg.precision(1);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kLeft + kWidth + 20.0 << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"4\" y=\"18\" font-size=\"14\">timeline: " << verdictOf(view).words << "</text>\n";
  // Time axis, ticks at round seconds.
  const double step = end_s <= 10 ? 1.0 : end_s <= 60 ? 5.0 : end_s <= 300 ? 30.0 : 60.0;
  for (double t = 0.0; t <= end_s + 1e-9; t += step) {
    svg << "<line x1=\"" << x(t) << "\" y1=\"" << kTop - 6.0 << "\" x2=\"" << x(t) << "\" y2=\"" << plot_top + kPlot
        << "\" stroke=\"#e0e0e0\"/><text x=\"" << x(t) << "\" y=\"" << plot_top + kPlot + 16.0 << "\" text-anchor=\"middle\">"
        << t << " s</text>\n";
  }
  // One row of events per robot; a committed re-plan is a line across every row.
  for (std::size_t k = 0; k < robots; ++k) {
    const double y = kTop + kRow * (static_cast<double>(k) + 0.5);
    svg << "<text x=\"4\" y=\"" << y + 4.0 << "\">robot " << view.robots()[k].id << "</text><line x1=\"" << kLeft << "\" y1=\"" << y
        << "\" x2=\"" << kLeft + kWidth << "\" y2=\"" << y << "\" stroke=\"" << io::robotColour(static_cast<int>(k)) << "\" stroke-width=\"3\"/>\n";
  }
  for (const TimelineEvent& e : view.events()) {
    const double ex = x(since(e.at));
    if (e.kind == TimelineEvent::Kind::replan_committed) {
      svg << "<line x1=\"" << ex << "\" y1=\"" << kTop << "\" x2=\"" << ex << "\" y2=\"" << kTop + events_h
          << "\" stroke=\"#ff7f00\" stroke-width=\"2\"><title>re-plan epoch " << e.epoch << " committed by robot " << e.robot
          << "</title></line>\n";
      continue;
    }
    const int k = config::robotIndex(view.mission(), e.robot);
    if (k < 0) continue;
    const double y = kTop + kRow * (static_cast<double>(k) + 0.5);
    const char* colour = e.kind == TimelineEvent::Kind::declared_dead ? "#e31a1c"
                         : e.kind == TimelineEvent::Kind::finished    ? "#000000"
                         : e.kind == TimelineEvent::Kind::heard       ? "#909090"
                                                                      : "#1f78b4";
    svg << "<circle cx=\"" << ex << "\" cy=\"" << y << "\" r=\"4\" fill=\"" << colour << "\"><title>robot " << e.robot << " "
        << toString(e.kind) << " (epoch " << e.epoch << ")</title></circle>\n";
  }
  svg << "<text x=\"" << kLeft << "\" y=\"" << kTop + events_h + 16.0
      << "\">grey: heard, blue: planned or new route, red: declared dead, black: route finished, orange line: re-plan committed</text>\n";
  // Mini-cells driven over time, all of each robot's routes together.
  svg << "<text x=\"4\" y=\"" << plot_top - 6.0 << "\">mini-cells driven (up to " << most << ")</text>\n";
  svg << "<rect x=\"" << kLeft << "\" y=\"" << plot_top << "\" width=\"" << kWidth << "\" height=\"" << kPlot
      << "\" fill=\"none\" stroke=\"#808080\"/>\n";
  for (std::size_t k = 0; k < robots; ++k) {
    svg << "<polyline fill=\"none\" stroke=\"" << io::robotColour(static_cast<int>(k)) << "\" stroke-width=\"2\" points=\"" << kLeft << ','
        << plot_top + kPlot << ' ';
    const DriveSample* last = nullptr;
    for (const DriveSample& d : view.driveSamples()) {
      if (d.robot_index != k) continue;
      svg << x(since(d.at)) << ',' << plot_top + kPlot * (1.0 - static_cast<double>(d.driven) / most) << ' ';
      last = &d;
    }
    svg << "\"/>\n";
    // Robots driving at one speed draw one line: each line's end names its robot.
    if (last != nullptr) {
      const double ex = x(since(last->at));
      const double ey = plot_top + kPlot * (1.0 - static_cast<double>(last->driven) / most);
      svg << "<circle cx=\"" << ex << "\" cy=\"" << ey << "\" r=\"3\" fill=\"" << io::robotColour(static_cast<int>(k))
          << "\" stroke=\"#202020\"/><text x=\"" << ex + 5.0 << "\" y=\"" << ey + 4.0 << "\">" << view.robots()[k].id << "</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

void writeReport(const FleetView& view, Clock::time_point now, const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string() + ": cannot create the report folder: " + error.message());
  io::writeTextFile(dir / "report.json", reportJson(view, now).dump(2) + "\n");
  io::writeTextFile(dir / "report.svg", reportSvg(view));
  io::writeTextFile(dir / "timeline.svg", timelineSvg(view, now));
}

}  // namespace dodge::monitor
