#pragma once
// Export of robots' routes as waypoints: mini-cells with their world coordinates
// (CellGrid::miniCellCentre, ROS map_server convention), as CSV for spreadsheets and plots and as
// JSON for tools. Coordinates are written with 6 decimals (micrometres at resolution in metres).

#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dodge/map/cell_grid.hpp"
#include "dodge/route/stc.hpp"

namespace dodge::route {

struct RobotRoute {
  int robot_id = 0;
  Route route;
};

// One line per waypoint after the header `robot,seq,mini_row,mini_col,x,y`; seq counts from 0
// within each robot's route; robots in the order given.
void writeRoutesCsv(std::ostream& out, const map::CellGrid& grid, std::span<const RobotRoute> routes);

// An array with one object per robot, in the order given:
//   {"robot": id, "length": waypoints, "turns": route.turns,
//    "waypoints": [[x, y], ...], "mini_cells": [[row, col], ...]}
// x and y are rounded to 6 decimals, as in the CSV.
nlohmann::json routesToJson(const map::CellGrid& grid, std::span<const RobotRoute> routes);

// The same, written to a file (replaced if it exists). Throw dodge::InputError naming the path
// when it cannot be opened or written.
void writeRoutesCsvFile(const std::filesystem::path& path, const map::CellGrid& grid,
                        std::span<const RobotRoute> routes);
void writeRoutesJsonFile(const std::filesystem::path& path, const map::CellGrid& grid,
                         std::span<const RobotRoute> routes);

// A waypoint of a route as a navigation stack takes it: the mini-cell's centre in the map's world
// frame and the heading towards the next waypoint (radians about z; the last keeps the one
// before, a one-waypoint route heads along +x).
struct PathPose {
  map::WorldPoint position;
  double yaw = 0.0;
};
std::vector<PathPose> pathPoses(const map::CellGrid& grid, const Route& route);

// One robot's route in the shape of a ROS 2 nav_msgs/msg/Path as `ros2 topic echo` prints it
// (YAML): header.frame_id, then poses, each a geometry_msgs/PoseStamped with the waypoint's
// position (z 0) and an orientation about z along the path (yaw towards the next waypoint, the
// last keeping the one before), plus tool_width (metres, the mini-cell width) beside them for a
// coverage controller. A navigation stack can load the poses as a path to follow.
void writeNavPath(std::ostream& out, const map::CellGrid& grid, const Route& route, const std::string& frame_id);
void writeNavPathFile(const std::filesystem::path& path, const map::CellGrid& grid, const Route& route,
                      const std::string& frame_id);

}  // namespace dodge::route
