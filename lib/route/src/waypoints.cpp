#include "dodge/route/waypoints.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>

#include "dodge/core/error.hpp"

namespace dodge::route {

namespace {

constexpr int kDecimals = 6;

// Fixed 6 decimals through to_chars: independent of the stream's and the C locale.
void writeFixed(std::ostream& out, double v) {
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, kDecimals);
  std::string_view text(buf.data(), ec == std::errc{} ? static_cast<std::size_t>(end - buf.data()) : 0);
  if (text == "-0.000000") text.remove_prefix(1);  // a rotated origin leaves -1e-17 where 0 is meant
  out << text;
}

double rounded(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no -0 in the JSON either
}

std::ofstream openForWriting(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw InputError(path.string() + ": cannot open for writing: " + std::strerror(errno));
  }
  return out;
}

void finish(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw InputError(path.string() + ": writing failed (disk full or device error?)");
}

}  // namespace

void writeRoutesCsv(std::ostream& out, const map::CellGrid& grid, std::span<const RobotRoute> routes) {
  out << "robot,seq,mini_row,mini_col,x,y\n";
  for (const RobotRoute& r : routes) {
    const auto& wps = r.route.waypoints;
    for (std::size_t seq = 0; seq < wps.size(); ++seq) {
      const map::WorldPoint p = grid.miniCellCentre(wps[seq]);
      out << r.robot_id << ',' << seq << ',' << wps[seq].row << ',' << wps[seq].col << ',';
      writeFixed(out, p.x);
      out << ',';
      writeFixed(out, p.y);
      out << '\n';
    }
  }
}

nlohmann::json routesToJson(const map::CellGrid& grid, std::span<const RobotRoute> routes) {
  nlohmann::json all = nlohmann::json::array();
  for (const RobotRoute& r : routes) {
    nlohmann::json points = nlohmann::json::array();
    nlohmann::json cells = nlohmann::json::array();
    for (const map::MiniCell& m : r.route.waypoints) {
      const map::WorldPoint p = grid.miniCellCentre(m);
      points.push_back({rounded(p.x), rounded(p.y)});
      cells.push_back({m.row, m.col});
    }
    all.push_back({{"robot", r.robot_id},
                   {"length", r.route.waypoints.size()},
                   {"turns", r.route.turns},
                   {"waypoints", std::move(points)},
                   {"mini_cells", std::move(cells)}});
  }
  return all;
}

void writeRoutesCsvFile(const std::filesystem::path& path, const map::CellGrid& grid,
                        std::span<const RobotRoute> routes) {
  std::ofstream out = openForWriting(path);
  writeRoutesCsv(out, grid, routes);
  finish(out, path);
}

void writeRoutesJsonFile(const std::filesystem::path& path, const map::CellGrid& grid,
                         std::span<const RobotRoute> routes) {
  std::ofstream out = openForWriting(path);
  out << routesToJson(grid, routes).dump() << '\n';
  finish(out, path);
}

std::vector<PathPose> pathPoses(const map::CellGrid& grid, const Route& route) {
  const auto& w = route.waypoints;
  std::vector<PathPose> poses;
  poses.reserve(w.size());
  double yaw = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const map::WorldPoint p = grid.miniCellCentre(w[i]);
    if (i + 1 < w.size()) {
      const map::WorldPoint q = grid.miniCellCentre(w[i + 1]);
      yaw = std::atan2(q.y - p.y, q.x - p.x);
    }
    poses.push_back({p, yaw});
  }
  return poses;
}

void writeNavPath(std::ostream& out, const map::CellGrid& grid, const Route& route, const std::string& frame_id) {
  out << "header:\n  frame_id: " << frame_id << "\ntool_width: ";
  writeFixed(out, grid.geometry().resolution);
  out << "\nposes:\n";
  for (const PathPose& pose : pathPoses(grid, route)) {
    out << "  - header:\n      frame_id: " << frame_id << "\n    pose:\n      position: {x: ";
    writeFixed(out, pose.position.x);
    out << ", y: ";
    writeFixed(out, pose.position.y);
    out << ", z: 0.0}\n      orientation: {x: 0.0, y: 0.0, z: ";
    writeFixed(out, std::sin(pose.yaw / 2.0));
    out << ", w: ";
    writeFixed(out, std::cos(pose.yaw / 2.0));
    out << "}\n";
  }
}

void writeNavPathFile(const std::filesystem::path& path, const map::CellGrid& grid, const Route& route,
                      const std::string& frame_id) {
  std::ofstream out = openForWriting(path);
  writeNavPath(out, grid, route, frame_id);
  out.flush();
  if (!out) throw InputError(path.string() + ": cannot write: " + std::strerror(errno));
}

}  // namespace dodge::route
