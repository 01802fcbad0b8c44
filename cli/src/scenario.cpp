#include "scenario.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "dodge/core/error.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/map/default_map.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/terrain.hpp"

namespace dodge::cli::detail {
namespace {

int parseCoordinate(std::string_view s, const std::string& entry) {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size()) {
    throw UsageError("--starts: '" + entry + "': expected ROW,COL with whole numbers, found '" + std::string(s) + "'");
  }
  return v;
}

// An option's "A,B;A,B" (';' or spaces between entries) as entries with their two halves; throws
// UsageError naming `option` for an entry without a comma, or none at all (`pair` names the form).
struct PairEntry {
  std::string text;
  std::string_view first, second;  // into text
};
std::vector<PairEntry> splitPairs(const std::string& text, const std::string& option, const std::string& pair) {
  std::string normalised = text;
  for (char& ch : normalised) {
    if (ch == ';') ch = ' ';
  }
  std::istringstream in(normalised);
  std::vector<PairEntry> entries;
  std::string entry;
  while (in >> entry) {
    if (entry.find(',') == std::string::npos) throw UsageError(option + ": '" + entry + "': expected " + pair);
    entries.push_back({entry, {}, {}});
  }
  for (PairEntry& e : entries) {  // views taken once the vector no longer moves its strings
    const auto comma = e.text.find(',');
    e.first = std::string_view(e.text).substr(0, comma);
    e.second = std::string_view(e.text).substr(comma + 1);
  }
  if (entries.empty()) throw UsageError(option + ": expected at least one " + pair + ", found '" + text + "'");
  return entries;
}

double parseMetres(std::string_view s, const std::string& entry) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size() || !std::isfinite(v)) {
    throw UsageError("--start-poses: '" + entry + "': expected X,Y in metres, found '" + std::string(s) + "'");
  }
  return v;
}

// "X,Y;X,Y" world poses to the cells holding them; each must be a free cell of `grid`.
std::vector<map::RobotStart> startsFromPoses(const std::string& text, const map::CellGrid& grid) {
  std::vector<map::RobotStart> starts;
  for (const PairEntry& e : splitPairs(text, "--start-poses", "X,Y")) {
    const map::WorldPoint p{parseMetres(e.first, e.text), parseMetres(e.second, e.text)};
    const map::Cell c = grid.cellAt(p);
    const int robot = static_cast<int>(starts.size());
    if (!grid.inside(c)) {
      throw UsageError("--start-poses: robot " + std::to_string(robot) + ": pose [" + e.text + "] is off the map");
    }
    if (grid.blocked(grid.id(c))) {
      throw UsageError("--start-poses: robot " + std::to_string(robot) + ": pose [" + e.text + "] is in cell " + map::cellText(c) +
                       ", an obstacle or unknown cell (or too close to one for the robot's radius)");
    }
    starts.push_back({robot, c});
  }
  return starts;
}

}  // namespace

std::vector<map::Cell> parseStarts(const std::string& text) {
  std::vector<map::Cell> cells;
  for (const PairEntry& e : splitPairs(text, "--starts", "ROW,COL")) {
    cells.push_back({parseCoordinate(e.first, e.text), parseCoordinate(e.second, e.text)});
  }
  return cells;
}

Scenario loadScenario(const Args& args) {
  if (args.has("--map") && args.has("--terrain")) throw UsageError("--map and --terrain: give one, not both");
  map::Footprint footprint;
  footprint.tool_width = args.has("--tool-width") ? args.positive("--tool-width", 0.0) : 0.0;
  footprint.radius = args.number("--robot-radius", 0.0, 1e6, 0.0);
  const auto seed = static_cast<std::uint64_t>(args.integer("--seed", 0, (1LL << 62), 1));
  const int robots = static_cast<int>(args.integer("--robots", 1, 10000, 0));

  Scenario s;
  std::vector<map::RobotStart> starts;
  if (const auto spec_text = args.value("--terrain")) {
    map::TerrainSpec spec = map::parseTerrainSpec(*spec_text, "--terrain");
    if (!args.has("--starts") && !args.has("--start-poses")) {
      if (robots == 0) throw UsageError("--terrain: needs --robots N or --starts");
      spec.robots = robots;
    }
    map::Terrain t = map::generateTerrain(spec);
    map::LoadedMap m{std::move(t.grid), {}, "terrain " + *spec_text, {}};
    for (std::size_t k = 0; k < t.starts.size(); ++k) m.starts.push_back({static_cast<int>(k), m.grid.cell(t.starts[k])});
    m = map::withFootprint(m, footprint);
    s.source = m.source;
    s.grid = std::move(m.grid);
    starts = std::move(m.starts);
  } else {
    map::LoadedMap m = args.has("--map")
                           ? map::loadMap(*args.value("--map"), footprint)
                           : map::withFootprint(map::parseTextMap(map::defaultMapText(), map::kDefaultMapName), footprint);
    s.source = m.source;
    s.grid = std::move(m.grid);
    s.warnings = std::move(m.warnings);
    starts = std::move(m.starts);
    if (args.has("--starts") || args.has("--start-poses")) {
      starts.clear();
    } else if (robots > 0 && !starts.empty() && robots != static_cast<int>(starts.size())) {
      throw UsageError("--robots " + std::to_string(robots) + ": the map marks " + std::to_string(starts.size()) +
                       " robot starts\nhint: drop --robots to use them, or give --starts");
    } else if (starts.empty()) {
      if (robots == 0) throw UsageError(s.source + ": the map marks no robot starts\nhint: give --robots N or --starts");
      Rng rng(seed);
      // In the largest free region, so that every robot can reach the others' cells.
      const auto drawn = map::drawStarts(map::largestFreeRegion(s.grid), robots, rng);
      for (std::size_t k = 0; k < drawn.size(); ++k) starts.push_back({static_cast<int>(k), s.grid.cell(drawn[k])});
    }
  }
  if (args.has("--starts") && args.has("--start-poses")) throw UsageError("--starts and --start-poses: give one, not both");
  if (const auto text = args.value("--start-poses")) {
    starts = startsFromPoses(*text, s.grid);
    if (robots > 0 && robots != static_cast<int>(starts.size())) {
      throw UsageError("--robots " + std::to_string(robots) + " but --start-poses gives " + std::to_string(starts.size()) + " poses");
    }
    map::validateStarts(s.grid, starts, "--start-poses");
  }
  if (const auto text = args.value("--starts")) {
    const auto cells = parseStarts(*text);
    if (robots > 0 && robots != static_cast<int>(cells.size())) {
      throw UsageError("--robots " + std::to_string(robots) + " but --starts gives " + std::to_string(cells.size()) + " cells");
    }
    for (std::size_t k = 0; k < cells.size(); ++k) starts.push_back({static_cast<int>(k), cells[k]});
    map::validateStarts(s.grid, starts, "--starts");
  }
  for (const auto& st : starts) {
    s.robot_ids.push_back(st.id);
    s.starts.push_back(s.grid.id(st.cell));
  }
  if (!args.has("--strict")) {
    map::ReachableArea area = map::reachableArea(s.grid, s.starts);
    if (!area.unreachable.empty()) {
      s.grid = std::move(area.grid);
      s.unreachable = std::move(area.unreachable);
      s.unreachable_regions = std::move(area.regions);
    }
  }
  return s;
}

}  // namespace dodge::cli::detail
