#include "dodge/io/plan_json.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "dodge/core/error.hpp"

namespace dodge::io {

nlohmann::json metricsToJson(const plan::Metrics& m) {
  return {{"robots", m.robots},
          {"coverable_cells", m.coverable_cells},
          {"ideal_max", m.ideal_max},
          {"max", m.max},
          {"min", m.min},
          {"ratio", m.ratio},
          {"overlap_cells", m.overlap_cells},
          {"overlap_rate", m.overlap_rate},
          {"uncovered_cells", m.uncovered_cells},
          {"full_coverage", m.full_coverage},
          {"plan_seconds", m.plan_seconds}};
}

nlohmann::json planToJson(const PlanRecord& r) {
  const map::CellGrid& g = *r.grid;
  const auto& geo = g.geometry();
  nlohmann::json subareas = nlohmann::json::array();
  for (std::size_t k = 0; k < r.partition.subareas.size(); ++k) {
    nlohmann::json cells = nlohmann::json::array();
    for (map::CellId id : r.partition.subareas[k].cells) {
      const map::Cell c = g.cell(id);
      cells.push_back({c.row, c.col});
    }
    const map::Cell s = g.cell(r.starts[k]);
    subareas.push_back({{"robot", r.robot_ids[k]}, {"start", {s.row, s.col}}, {"cells", std::move(cells)}});
  }
  nlohmann::json regions = nlohmann::json::array();
  for (const map::FreeRegion& region : r.unreachable_regions) {
    regions.push_back({{"cells", region.cells}, {"first", {region.first.row, region.first.col}}, {"last", {region.last.row, region.last.col}}});
  }
  const double cell_m = 2.0 * geo.resolution;
  // The metrics are over the reachable area; what was left out stands beside them.
  nlohmann::json metrics = metricsToJson(r.metrics);
  metrics["unreachable_cells"] = r.unreachable.size();
  metrics["unreachable_m2"] = static_cast<double>(r.unreachable.size()) * cell_m * cell_m;
  nlohmann::json passage = nlohmann::json::array();
  for (const map::CellId c : r.bound.passage) passage.push_back({g.cell(c).row, g.cell(c).col});
  return {{"planner", r.planner},
          {"map",
           {{"source", r.map_source},
            {"rows", g.rows()},
            {"cols", g.cols()},
            {"resolution", geo.resolution},
            {"origin", {geo.origin_x, geo.origin_y, geo.origin_yaw}}}},
          {"metrics", metrics},
          {"bound",
           {{"cells", r.bound.cells},
            {"ratio", r.bound.ratio()},
            {"behind", r.bound.behind},
            {"behind_starts", r.bound.behind_starts},
            {"passage", passage}}},
          {"subareas", std::move(subareas)},
          {"routes", route::routesToJson(g, r.routes)},
          {"unreachable",
           {{"cells", r.unreachable.size()},
            {"m2", static_cast<double>(r.unreachable.size()) * cell_m * cell_m},
            {"regions", std::move(regions)}}}};
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out << text;
  if (!out) {
    throw InputError(path.string() + ": cannot write: " + std::strerror(errno));
  }
}

}  // namespace dodge::io
