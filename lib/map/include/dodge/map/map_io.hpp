#pragma once
// Loading and saving maps.
// - ROS map_server maps: a YAML file (image, resolution, origin, negate, occupied_thresh,
//   free_thresh, mode) with a PGM image (P5 binary or P2 ASCII), the format robotics teams
//   already have. Each pixel is a mini-cell; unknown pixels count as obstacles. Keys map_server
//   does not read either (map_type, ...) are ignored with a warning, as map_server ignores them. In raw mode a
//   pixel is free only when its value is 0, whatever negate says (as nav2's map_server reads it).
// - Plain-text maps for tests and quick experiments: one character per CELL, '.' free, '#'
//   obstacle, a digit or letter a free cell holding that robot's start ('0'-'9' are ids 0-9,
//   'a'-'z' ids 10-35, 'A'-'Z' ids 36-61). Lines starting with ';' are comments; a trailing
//   '\r' and blank lines before and after the map are ignored. A cell is 1 m (resolution 0.5 m
//   per mini-cell), origin (0, 0).
// Every bad input throws dodge::InputError naming file, line/field, expected and found.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/map/cell_grid.hpp"
#include "dodge/map/footprint.hpp"

namespace dodge::map {

struct RobotStart {
  int id = 0;
  Cell cell;
};

struct LoadedMap {
  CellGrid grid;
  std::vector<RobotStart> starts;  // sorted by id; empty unless the map marks starts
  std::string source;              // the file it came from, for messages
  std::vector<std::string> warnings;  // what was read but ignored (unknown keys of a map YAML)
};

// Picks the loader by extension: .yaml/.yml -> ROS map, anything else -> text map. With a
// footprint (footprint.hpp) the map is inflated and resampled to the tool width; a text map's
// starts move to the cell holding their world position (InputError naming the robot and the
// pose when that cell is blocked).
LoadedMap loadMap(const std::filesystem::path& path, const Footprint& footprint = {});
LoadedMap loadRosMap(const std::filesystem::path& yaml_path, const Footprint& footprint = {});
// A loaded map with a footprint applied (text maps: their cells' mini-cells are the pixels).
LoadedMap withFootprint(const LoadedMap& map, const Footprint& footprint);
LoadedMap loadTextMap(const std::filesystem::path& path);
// Parses text-map contents; `source` names them in messages.
LoadedMap parseTextMap(std::string_view text, std::string_view source);

// Writes `yaml_path` and a PGM image beside it (same stem, .pgm): free 254, obstacle 0,
// trinary mode, thresholds 0.65 / 0.196, the grid's resolution and origin. If the grid left out
// an odd last image row, the origin moves to the written image's corner so every cell keeps its
// world position. Throws InputError when a file cannot be written.
void saveRosMap(const CellGrid& grid, const std::filesystem::path& yaml_path);

// The text-map form of a grid with its starts marked (ids 0-61). Throws dodge::UsageError for
// an id that has no symbol or a start on a blocked cell.
std::string formatTextMap(const CellGrid& grid, const std::vector<RobotStart>& starts);

// Checks robot starts against a grid: inside it, on a free cell, no duplicate id, no two robots
// on one cell. `source` names where the starts came from (a file or "--starts").
// Throws InputError naming the robot, the cell and what is wrong.
void validateStarts(const CellGrid& grid, const std::vector<RobotStart>& starts, std::string_view source);

}  // namespace dodge::map
