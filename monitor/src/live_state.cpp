#include "dodge/monitor/live_state.hpp"

#include <chrono>
#include <cstdio>

#include "dodge/io/plan_svg.hpp"
#include "dodge/monitor/verdict.hpp"

namespace dodge::monitor {

nlohmann::json liveState(const FleetView& view, Clock::time_point now) {
  const map::CellGrid& grid = view.mission().grid;
  const Verdict verdict = verdictOf(view);
  nlohmann::json j;
  j["sent_ms"] = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(view.missionHash()));
  j["mission_hash"] = hash;
  const auto origin = view.firstAccepted();
  j["elapsed_s"] = origin ? std::chrono::duration<double>(now - *origin).count() : 0.0;
  j["verdict"] = {{"state", verdict.state == Verdict::State::complete     ? "complete"
                            : verdict.state == Verdict::State::incomplete ? "incomplete"
                                                                          : "running"},
                  {"words", verdict.words},
                  {"line", verdictLine(verdict)}};
  j["coverage_fraction"] = verdict.coverage_fraction;
  std::string blocked(static_cast<std::size_t>(grid.size()), '0');
  for (map::CellId id = 0; id < grid.size(); ++id) blocked[static_cast<std::size_t>(id)] = grid.blocked(id) ? '1' : '0';
  j["grid"] = {{"rows", grid.rows()}, {"cols", grid.cols()}, {"blocked", blocked}};
  j["robots"] = nlohmann::json::array();
  for (std::size_t k = 0; k < view.robots().size(); ++k) {
    const RobotView& r = view.robots()[k];
    nlohmann::json robot;
    robot["id"] = r.id;
    robot["colour"] = io::robotColour(static_cast<int>(k));
    robot["alive"] = view.alive(r, now);
    robot["dead"] = r.dead;
    robot["state"] = stateName(view.reportedState(r, now));
    robot["covered"] = r.covered;
    robot["route_length"] = r.plan.route.size();
    robot["current"] = r.covered > 0 ? nlohmann::json{r.current.row, r.current.col} : nlohmann::json(nullptr);
    // The verdict's final assignment: a dead robot shows the cells it covered.
    robot["subarea"] = verdict.final_assignment.subareas[k].cells;
    j["robots"].push_back(std::move(robot));
  }
  nlohmann::json events = nlohmann::json::array();
  const auto& all = view.events();
  const std::size_t first = all.size() > 40 ? all.size() - 40 : 0;
  for (std::size_t k = first; k < all.size(); ++k) {
    const TimelineEvent& e = all[k];
    events.push_back({{"t_s", origin ? std::chrono::duration<double>(e.at - *origin).count() : 0.0},
                      {"robot", e.robot},
                      {"event", std::string(toString(e.kind))}});
  }
  j["events"] = std::move(events);
  return j;
}

}  // namespace dodge::monitor
