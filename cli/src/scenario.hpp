#pragma once
// What a command plans on: a grid and the robots' starts, from --map, --terrain or the embedded
// default map, with starts from --starts, the map's own marks, or a seeded random draw.

#include <cstdint>
#include <string>
#include <vector>

#include "dodge/core/args.hpp"
#include "dodge/map/cell_grid.hpp"
#include "dodge/map/reachable.hpp"

namespace dodge::cli::detail {

struct Scenario {
  std::string source;               // for messages and reports
  map::CellGrid grid;               // what is planned: without the free cells no start reaches (unless --strict)
  std::vector<int> robot_ids;       // robot_ids[k]: the id the map or user gave robot k
  std::vector<map::CellId> starts;  // starts[k]
  std::vector<map::CellId> unreachable;  // free cells of the map left out, ascending
  std::vector<map::FreeRegion> unreachable_regions;  // their regions, largest first
  std::vector<std::string> warnings;     // from reading the map (map::LoadedMap::warnings)
};

// Options it reads: --map, --terrain, --robots, --starts, --seed, --strict, --tool-width,
// --robot-radius (map::Footprint; --starts are cells of the resampled grid). Random starts go into
// the largest free region; free cells no start reaches are left out of the grid and listed.
inline const char* kScenarioHelp =
    "  --map FILE            ROS map (.yaml with a .pgm) or text map (.txt); default: the\n"
    "                        embedded yard map (configs/maps/yard.txt) with its 4 robots\n"
    "  --terrain RxC:SEED    generate an outdoor-like terrain instead (10% obstacles)\n"
    "  --robots N            robots to place at random (seeded) when the map marks none\n"
    "  --starts \"R,C;R,C..\"  start cells (row, col) of robots 0, 1, ...\n"
    "  --start-poses \"X,Y;..\" start poses in world metres (the map's frame) instead\n"
    "  --seed S              seed for random starts and planners (default 1)\n"
    "  --strict              refuse a map with free cells no start can reach (default: plan\n"
    "                        the reachable ones and report the rest)\n"
    "  --tool-width M        metres one pass covers: the map is resampled so that a mini-cell\n"
    "                        is M wide (default: a pixel per mini-cell)\n"
    "  --robot-radius M      obstacles inflated by M metres first, so the robot fits\n";

Scenario loadScenario(const Args& args);

// "R,C;R,C" (';' or spaces between cells) to cells; throws UsageError naming the bad entry.
std::vector<map::Cell> parseStarts(const std::string& text);

}  // namespace dodge::cli::detail
