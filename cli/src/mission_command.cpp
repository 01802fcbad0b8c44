// dodge mission: write a mission file derived from another one (more or fewer robots with
// seeded starts, another driving speed), e.g. for deploy/launch-local.sh N.
#include <filesystem>
#include <ostream>

#include "commands.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/core/args.hpp"
#include "dodge/core/error.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/io/plan_json.hpp"
#include "dodge/map/reachable.hpp"
#include "dodge/map/terrain.hpp"

namespace dodge::cli::detail {
namespace {

constexpr const char* kMissionHelp =
    "usage: dodge mission --base FILE [--robots N] [--seed S] [--speed X] [--tool-width M]\n"
    "                     [--robot-radius M] [--security DIR | --no-security] [--out FILE]\n"
    "\n"
    "Writes a mission that keeps the base mission's map, policy and options, with every option\n"
    "spelled out and paths made absolute (so the file can be copied to each robot).\n"
    "\n"
    "options:\n"
    "  --base FILE    the mission to start from, e.g. configs/missions/yard-4.yaml\n"
    "  --robots N     replace the robots by N (1..20) with ids 0..N-1 and distinct start cells\n"
    "                 drawn at random on the map, seeded by --seed\n"
    "  --seed S       seed of the drawn starts (default 1); the same seed, the same starts\n"
    "  --speed X      execution.speed_cells_per_s: mini-cells per second of simulated driving\n"
    "  --tool-width M robot.tool_width_m: the map is resampled to mini-cells M metres wide;\n"
    "                 the base's starts move to the cells holding their poses\n"
    "  --robot-radius M  robot.radius_m: obstacles inflated by M metres first\n"
    "  --security DIR security.dir: DDS Security on with the files `dodge security init` wrote\n"
    "  --no-security  drop the base's security section\n"
    "  --out FILE     where to write it (default: standard output)\n"
    "  --help         this text\n";

}  // namespace

int missionCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& /*err*/) {
  const Args args("dodge mission", argv, {"--base", "--robots", "--seed", "--speed", "--tool-width", "--robot-radius", "--security", "--out"},
                  {"--help", "--no-security"});
  if (args.has("--help")) {
    out << kMissionHelp;
    return 0;
  }
  const auto base = args.value("--base");
  if (!base) throw UsageError("dodge mission: --base FILE is required\nhint: dodge mission --help");
  config::Mission mission = config::loadMission(*base);
  if (args.has("--tool-width") || args.has("--robot-radius")) {
    map::Footprint f = mission.footprint;
    if (args.has("--tool-width")) f.tool_width = args.positive("--tool-width", f.tool_width);
    if (args.has("--robot-radius")) f.radius = args.number("--robot-radius", 0.0, 1e6, f.radius);
    mission = config::withFootprint(mission, f, !args.has("--robots"));
  }
  if (args.value("--robots")) {
    const int robots = static_cast<int>(args.integer("--robots", 1, 20, 4));
    Rng rng(static_cast<std::uint64_t>(args.integer("--seed", 0, (1LL << 62), 1)));
    const auto starts = map::drawStarts(map::largestFreeRegion(mission.grid), robots, rng);
    mission.robots.clear();
    for (int k = 0; k < robots; ++k) mission.robots.push_back({k, mission.grid.cell(starts[static_cast<std::size_t>(k)])});
  }
  mission.execution.speed_cells_per_s = args.positive("--speed", mission.execution.speed_cells_per_s);
  if (args.value("--security") && args.has("--no-security")) {
    throw UsageError("dodge mission: --security: expected it or --no-security, found both");
  }
  if (const auto dir = args.value("--security")) mission.security_dir = std::filesystem::absolute(*dir);
  if (args.has("--no-security")) mission.security_dir.reset();
  const std::string text = "# dodge mission --base " + *base + "\n" + config::formatMission(mission);
  if (const auto path = args.value("--out")) {
    io::writeTextFile(*path, text);
  } else {
    out << text;
  }
  return 0;
}

}  // namespace dodge::cli::detail
