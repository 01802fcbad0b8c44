// dodge terrain: write a generated outdoor-like terrain as a ROS map or a text map.
#include <ostream>
#include <sstream>

#include "dodge/core/args.hpp"
#include "commands.hpp"
#include "dodge/core/error.hpp"
#include "dodge/io/plan_json.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"

namespace dodge::cli::detail {
namespace {

constexpr const char* kTerrainHelp =
    "usage: dodge terrain --terrain RxC:SEED [--robots N] [--resolution M | --tool-width M] --out FILE\n"
    "\n"
    "Generates an outdoor-like terrain (paper, section V-A): R x C cells, 10% of them obstacles\n"
    "at random, the free space one 4-connected component; the same seed gives the same terrain\n"
    "on every machine.\n"
    "\n"
    "options:\n"
    "  --terrain RxC:SEED    size in cells and seed, e.g. 49x49:7\n"
    "  --robots N            also draw N distinct start cells (default 0)\n"
    "  --resolution M        metres per mini-cell of the written map (default 0.5)\n"
    "  --tool-width M        the same, named for the robot: a terrain is made in cells, so its\n"
    "                        mini-cell is one tool width (give one of the two)\n"
    "  --out FILE            FILE.yaml: ROS map_server map (YAML + PGM, starts printed);\n"
    "                        any other name: text map with the starts marked\n"
    "  --help                this text\n";

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int terrainCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& /*err*/) {
  const Args args("dodge terrain", argv, {"--terrain", "--robots", "--resolution", "--tool-width", "--out"}, {"--help"});
  if (args.has("--help")) {
    out << kTerrainHelp;
    return 0;
  }
  const auto spec_text = args.value("--terrain");
  const auto path = args.value("--out");
  if (!spec_text) throw UsageError("dodge terrain: --terrain RxC:SEED is required");
  if (!path) throw UsageError("dodge terrain: --out FILE is required");
  map::TerrainSpec spec = map::parseTerrainSpec(*spec_text, "--terrain");
  spec.robots = static_cast<int>(args.integer("--robots", 0, 10000, 0));
  if (args.value("--resolution") && args.value("--tool-width")) {
    throw UsageError("dodge terrain: --tool-width: expected it or --resolution, found both\nhint: on a terrain they are the same: metres per mini-cell");
  }
  spec.resolution = args.value("--tool-width") ? args.positive("--tool-width", 0.5) : args.positive("--resolution", 0.5);
  const map::Terrain t = map::generateTerrain(spec);

  std::vector<map::RobotStart> starts;
  for (std::size_t k = 0; k < t.starts.size(); ++k) starts.push_back({static_cast<int>(k), t.grid.cell(t.starts[k])});
  if (endsWith(*path, ".yaml") || endsWith(*path, ".yml")) {
    map::saveRosMap(t.grid, *path);
  } else {
    io::writeTextFile(*path, "; dodge terrain --terrain " + *spec_text + " --robots " + std::to_string(spec.robots) +
                                 "\n" + map::formatTextMap(t.grid, starts));
  }
  out << "wrote " << *path << ": " << t.grid.rows() << "x" << t.grid.cols() << " cells, " << t.grid.freeCount()
      << " free, checksum " << std::hex << map::terrainChecksum(t.grid, t.starts) << std::dec << '\n';
  if (!starts.empty()) {
    out << "starts: --starts \"";
    for (std::size_t k = 0; k < starts.size(); ++k) out << (k ? ";" : "") << starts[k].cell.row << ',' << starts[k].cell.col;
    out << "\"\n";
  }
  return 0;
}

}  // namespace dodge::cli::detail
