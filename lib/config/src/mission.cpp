#include "dodge/config/mission.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <array>
#include <bit>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <map>
#include <span>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include "dodge/core/yaml_support.hpp"
#include "dodge/core/error.hpp"
#include "dodge/core/hash.hpp"
#include "dodge/plan/blocks.hpp"
#include "dodge/core/paths.hpp"

namespace dodge::config {
namespace {

namespace fs = std::filesystem;
using map::cellText;
using detail::describe;
using detail::fail;
using detail::KeySpec;
using detail::Place;
using detail::YamlMap;

constexpr int kMaxRobotId = 19;
constexpr int kMaxTerrainSide = 4096;  // as `--terrain` allows
constexpr double kTerrainObstacles = 0.1;

// ---------------------------------------------------------------------------------------------
// The schema (mission.hpp documents every key with its default)

constexpr std::array<KeySpec, 9> kMissionKeys{{
    {"map", "a map with exactly one of file, terrain"},
    {"robots", "a list of robots, each {id, start}"},
    {"policy", "a policy file name"},
    {"planning", "a map with keys lookahead, gamma, greedy, seed, keep_overlap, balance, block"},
    {"timing", "a map with keys heartbeat_period_ms, dead_after_ms, start_timeout_s"},
    {"execution", "a map with keys speed_cells_per_s"},
    {"replan", "a map with keys participants"},
    {"robot", "a map with keys tool_width_m, radius_m"},
    {"security", "a map with key dir"},
}};
constexpr std::array<KeySpec, 2> kMapKeys{{
    {"file", "a map file name (a ROS map .yaml or a text map)"},
    {"terrain", "a map with keys rows, cols, seed"},
}};
constexpr std::array<KeySpec, 3> kTerrainKeys{{
    {"rows", "an integer in 1..4096 (cells)"},
    {"cols", "an integer in 1..4096 (cells)"},
    {"seed", "a non-negative integer"},
}};
constexpr std::array<KeySpec, 2> kRobotKeys{{
    {"id", "an integer in 0..19"},
    {"start", "a map with exactly one of cell, pose"},
}};
constexpr std::array<KeySpec, 2> kStartKeys{{
    {"cell", "a list of 2 integers [row, col]"},
    {"pose", "a list of 2 numbers [x, y] (world metres)"},
}};
constexpr std::array<KeySpec, 7> kPlanningKeys{{
    {"lookahead", "an integer in 0..10"},
    {"gamma", "a number in [0, 1]"},
    {"greedy", "true or false"},
    {"seed", "a non-negative integer"},
    {"keep_overlap", "true or false"},
    {"balance", "true or false"},
    {"block", "auto or an integer in 1..4096 (cells)"},
}};
constexpr std::array<KeySpec, 3> kTimingKeys{{
    {"heartbeat_period_ms", "an integer in 10..10000 (milliseconds)"},
    {"dead_after_ms", "an integer in 1..600000 (milliseconds)"},
    {"start_timeout_s", "an integer in 1..3600 (seconds)"},
}};
constexpr std::array<KeySpec, 1> kExecutionKeys{{
    {"speed_cells_per_s", "a positive number (mini-cells per second)"},
}};
constexpr std::array<KeySpec, 1> kReplanKeys{{
    {"participants", "one of neighbours, all"},
}};
constexpr std::array<std::string_view, 2> kParticipants{"neighbours", "all"};
constexpr std::array<KeySpec, 1> kSecurityKeys{{
    {"dir", "the folder dodge security init wrote"},
}};
constexpr std::array<KeySpec, 2> kRobotSizeKeys{{
    {"tool_width_m", "a positive number (metres)"},
    {"radius_m", "a number of 0 or more (metres)"},
}};

// ---------------------------------------------------------------------------------------------
// Reading the sections

std::string lineAndCol(const Place& at) {
  return "line " + std::to_string(at.line) + ", col " + std::to_string(at.col);
}

// Exactly one of two alternative keys, e.g. map.file / map.terrain; reported at the parent's key.
void requireOneOf(const YamlMap& map, std::string_view a, std::string_view b, const Place& at,
                  const std::string& field) {
  const bool has_a = map.has(a);
  if (has_a != map.has(b)) return;
  fail(at, field,
       "expected exactly one of " + std::string(a) + ", " + std::string(b) + ", found " + (has_a ? "both" : "neither"));
}

fs::path resolved(const std::string& name, const fs::path& base_dir) {
  const fs::path path(name);
  return path.is_absolute() ? path : base_dir / path;
}

struct MapEntry {
  fs::path file;
  std::optional<map::TerrainSpec> terrain;
  Place at;  // the value of map.file, or the key map.terrain
};

MapEntry readMap(const YamlMap& top, const fs::path& base_dir) {
  const Place map_at = top.keyPlace("map");
  const YamlMap section(top.value("map"), kMapKeys, top.file(), "map", map_at);
  requireOneOf(section, "file", "terrain", map_at, "map");
  MapEntry entry;
  if (section.has("file")) {
    const YAML::Node& node = section.value("file");
    if (!node.IsScalar() || node.Scalar().empty()) section.failValue("file");
    entry.file = resolved(node.Scalar(), base_dir);
    entry.at = section.atKey("file");
    return entry;
  }
  const YamlMap terrain(section.value("terrain"), kTerrainKeys, top.file(), "map.terrain", section.keyPlace("terrain"));
  map::TerrainSpec spec;
  spec.rows = static_cast<int>(terrain.integer("rows", 1, kMaxTerrainSide));
  spec.cols = static_cast<int>(terrain.integer("cols", 1, kMaxTerrainSide));
  spec.seed = terrain.unsignedInteger("seed");
  spec.robots = 0;  // the starts are the mission's
  spec.obstacle_fraction = kTerrainObstacles;
  entry.terrain = spec;
  entry.at = section.keyPlace("terrain");
  return entry;
}

struct RobotEntry {
  int id = 0;
  std::optional<map::Cell> cell;
  std::optional<map::WorldPoint> pose;
  std::string field;  // "robots[2]"
  Place id_at;
  Place start_at;  // the cell or pose value
};

map::Cell readCell(const YamlMap& start) {
  const YAML::Node& node = start.value("cell");
  detail::requireList(node, 2, start.atKey("cell"), start.field("cell"), start.spec("cell").expected);
  std::array<int, 2> rc{};
  for (std::size_t k = 0; k < 2; ++k) {
    const YAML::Node& item = node[k];
    rc[k] = static_cast<int>(detail::readInteger(item, start.atNode(item),
                                                 start.field("cell") + "[" + std::to_string(k) + "]", "an integer",
                                                 std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  }
  return {rc[0], rc[1]};
}

map::WorldPoint readPose(const YamlMap& start) {
  const YAML::Node& node = start.value("pose");
  detail::requireList(node, 2, start.atKey("pose"), start.field("pose"), start.spec("pose").expected);
  std::array<double, 2> xy{};
  for (std::size_t k = 0; k < 2; ++k) {
    const YAML::Node& item = node[k];
    xy[k] =
        detail::readNumber(item, start.atNode(item), start.field("pose") + "[" + std::to_string(k) + "]", "a number");
  }
  return {xy[0], xy[1]};
}

std::vector<RobotEntry> readRobots(const YamlMap& top) {
  const YAML::Node& list = top.value("robots");
  const Place list_at = top.atKey("robots");
  if (!list.IsSequence()) {
    fail(list_at, "robots", "expected " + std::string(top.spec("robots").expected) + ", found " + describe(list));
  }
  if (list.size() == 0) fail(list_at, "robots", "expected at least 1 robot, found an empty list");
  std::vector<RobotEntry> robots;
  std::map<int, std::size_t> index_of_id;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node& item = list[i];
    RobotEntry robot;
    robot.field = "robots[" + std::to_string(i) + "]";
    const Place item_at = top.atNode(item);
    const YamlMap entry(item, kRobotKeys, top.file(), robot.field, item_at.line > 0 ? item_at : list_at);
    robot.id = static_cast<int>(entry.integer("id", 0, kMaxRobotId));
    robot.id_at = entry.atKey("id");
    if (const auto [it, inserted] = index_of_id.emplace(robot.id, i); !inserted) {
      const RobotEntry& first = robots[it->second];
      fail(robot.id_at, entry.field("id"),
           "expected a distinct id, found " + std::to_string(robot.id) + " again (first as " + first.field + ".id at " +
               lineAndCol(first.id_at) + ")");
    }
    const Place start_key = entry.keyPlace("start");
    const YamlMap start(entry.value("start"), kStartKeys, top.file(), entry.field("start"), start_key);
    requireOneOf(start, "cell", "pose", start_key, entry.field("start"));
    if (start.has("cell")) {
      robot.cell = readCell(start);
      robot.start_at = start.atKey("cell");
    } else {
      robot.pose = readPose(start);
      robot.start_at = start.atKey("pose");
    }
    robots.push_back(std::move(robot));
  }
  return robots;
}

fs::path readPolicy(const YamlMap& top, const fs::path& base_dir) {
  if (top.has("policy")) {
    const YAML::Node& node = top.value("policy");
    if (!node.IsNull() && !node.IsScalar()) top.failValue("policy");
    if (node.IsScalar() && !node.Scalar().empty()) return resolved(node.Scalar(), base_dir);
  }
  return defaultPolicyPath();
}

// An optional section; absent or empty, it is an empty map, so every key takes its default.
YamlMap readSection(const YamlMap& top, std::string_view key, std::span<const KeySpec> keys) {
  const bool given = top.has(key) && !top.value(key).IsNull();
  return YamlMap(given ? top.value(key) : YAML::Node(YAML::NodeType::Map), keys, top.file(), std::string(key),
                 top.keyPlace(key));
}

PlanningOptions readPlanning(const YamlMap& top) {
  const YamlMap section = readSection(top, "planning", kPlanningKeys);
  PlanningOptions planning;
  if (section.has("lookahead")) planning.lookahead = static_cast<int>(section.integer("lookahead", 0, 10));
  if (section.has("gamma")) {
    planning.gamma = section.number("gamma");
    if (*planning.gamma < 0.0 || *planning.gamma > 1.0) section.failValue("gamma");
  }
  if (section.has("greedy")) planning.greedy = section.boolean("greedy");
  if (section.has("seed")) planning.seed = section.unsignedInteger("seed");
  if (section.has("keep_overlap")) planning.post_pass.trim = !section.boolean("keep_overlap");
  if (section.has("balance")) planning.post_pass.balance = section.boolean("balance");
  if (section.has("block")) {
    const YAML::Node& node = section.value("block");
    const bool automatic = node.IsScalar() && node.Scalar() == "auto";
    planning.block = automatic ? 0 : static_cast<int>(section.integer("block", 1, 4096));
  }
  return planning;
}

TimingOptions readTiming(const YamlMap& top) {
  const YamlMap section = readSection(top, "timing", kTimingKeys);
  TimingOptions timing;
  if (section.has("heartbeat_period_ms")) {
    timing.heartbeat_period_ms = static_cast<int>(section.integer("heartbeat_period_ms", 10, 10000));
  }
  if (section.has("dead_after_ms")) {
    timing.dead_after_ms = static_cast<int>(section.integer("dead_after_ms", 1, 600000));
  }
  if (section.has("start_timeout_s")) {
    timing.start_timeout_s = static_cast<int>(section.integer("start_timeout_s", 1, 3600));
  }
  // One late heartbeat must not make a peer dead.
  if (timing.dead_after_ms <= 2 * timing.heartbeat_period_ms) {
    const bool given = section.has("dead_after_ms");
    fail(given ? section.atKey("dead_after_ms") : section.atKey("heartbeat_period_ms"), section.field("dead_after_ms"),
         "expected an integer above 2 x heartbeat_period_ms (" + std::to_string(2 * timing.heartbeat_period_ms) +
             "), found " +
             (given ? describe(section.value("dead_after_ms"))
                    : "the default " + std::to_string(TimingOptions{}.dead_after_ms)),
         "a peer is dead after dead_after_ms without a heartbeat; allow it to miss at least two");
  }
  return timing;
}

map::Footprint readRobotSize(const YamlMap& top) {
  const YamlMap section = readSection(top, "robot", kRobotSizeKeys);
  map::Footprint f;
  if (section.has("tool_width_m")) {
    f.tool_width = section.number("tool_width_m");
    if (!(f.tool_width > 0.0)) section.failValue("tool_width_m");
  }
  if (section.has("radius_m")) {
    f.radius = section.number("radius_m");
    if (!(f.radius >= 0.0)) section.failValue("radius_m");
  }
  return f;
}

ExecutionOptions readExecution(const YamlMap& top) {
  const YamlMap section = readSection(top, "execution", kExecutionKeys);
  ExecutionOptions execution;
  if (section.has("speed_cells_per_s")) {
    execution.speed_cells_per_s = section.number("speed_cells_per_s");
    if (execution.speed_cells_per_s <= 0.0) section.failValue("speed_cells_per_s");
  }
  return execution;
}

ReplanOptions readReplan(const YamlMap& top) {
  const YamlMap section = readSection(top, "replan", kReplanKeys);
  ReplanOptions replan;
  if (!section.has("participants")) return replan;
  const YAML::Node& node = section.value("participants");
  const std::string text = node.IsScalar() ? node.Scalar() : std::string();
  if (text == "neighbours") return replan;
  if (text == "all") {
    replan.participants = ReplanParticipants::all;
    return replan;
  }
  fail(section.atKey("participants"), section.field("participants"),
       "expected " + std::string(section.spec("participants").expected) + ", found " + describe(node),
       node.IsScalar() ? detail::closestNameHint(text, kParticipants) : std::string());
}

std::optional<fs::path> readSecurity(const YamlMap& top, const fs::path& base_dir) {
  if (!top.has("security") || top.value("security").IsNull()) return std::nullopt;
  const YamlMap section = readSection(top, "security", kSecurityKeys);
  if (!section.has("dir")) {
    fail(top.atKey("security"), "security", "expected a map with key dir, found none", "");
  }
  const YAML::Node& node = section.value("dir");
  if (!node.IsScalar() || node.Scalar().empty()) section.failValue("dir");
  return resolved(node.Scalar(), base_dir);
}

// ---------------------------------------------------------------------------------------------
// The map and the starts

map::CellGrid loadGrid(const MapEntry& entry, const map::Footprint& footprint) {
  if (!entry.file.empty()) {
    detail::requireFile(entry.file, entry.at, "map.file");
    // Its errors name the map file; a text map's start marks are ignored (before the footprint,
    // which would have to place them).
    const std::string ext = detail::lowerCase(entry.file.extension().string());  // as map::loadMap picks
    if (ext == ".yaml" || ext == ".yml") return map::loadRosMap(entry.file, footprint).grid;
    map::LoadedMap m = map::loadTextMap(entry.file);
    m.starts.clear();
    return map::withFootprint(m, footprint).grid;
  }
  try {
    return map::withFootprint({map::generateTerrain(*entry.terrain).grid, {}, "map.terrain", {}}, footprint).grid;
  } catch (const UsageError& e) {
    fail(entry.at, "map.terrain",
         "expected a terrain that can be generated, found that it cannot: " + std::string(e.what()));
  }
}

bool byId(const map::RobotStart& a, const map::RobotStart& b) { return a.id < b.id; }

// Starts in file order, each checked by map::validateStarts with its place and field as the source,
// then against the others for a shared cell.
std::vector<map::RobotStart> checkStarts(const map::CellGrid& grid, const std::vector<RobotEntry>& entries) {
  std::vector<map::RobotStart> starts;
  std::map<map::CellId, std::size_t> entry_on_cell;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const RobotEntry& robot = entries[i];
    const map::Cell cell = robot.cell ? *robot.cell : grid.cellAt(*robot.pose);
    const std::string field = robot.field + ".start";
    try {
      map::validateStarts(grid, {{robot.id, cell}}, detail::toString(robot.start_at) + ": " + field);
    } catch (const InputError& e) {
      if (!robot.pose) throw;
      const double cell_size = 2.0 * grid.geometry().resolution;
      throw InputError(std::string(e.what()) + "\nhint: pose [" + detail::formatNumber(robot.pose->x) + ", " +
                       detail::formatNumber(robot.pose->y) + "] lies in cell " + cellText(cell) + " of a map with " +
                       detail::formatNumber(cell_size) + " m cells and its origin at (" +
                       detail::formatNumber(grid.geometry().origin_x) + ", " +
                       detail::formatNumber(grid.geometry().origin_y) + ")");
    }
    if (const auto [it, inserted] = entry_on_cell.emplace(grid.id(cell), i); !inserted) {
      const RobotEntry& other = entries[it->second];
      fail(robot.start_at, field,
           "robot " + std::to_string(robot.id) + ": cell " + cellText(cell) + " is already robot " +
               std::to_string(other.id) + "'s start (" + other.field + ".start at " + lineAndCol(other.start_at) + ")");
    }
    starts.push_back({robot.id, cell});
  }
  std::sort(starts.begin(), starts.end(), byId);
  return starts;
}

// ---------------------------------------------------------------------------------------------
// Hashing


void hashPolicy(Fnv1a& h, const fs::path& path) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (fs::is_regular_file(path, ec) && in) {
    const std::string contents{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    h.text("policy bytes");
    h.text(contents);
    return;
  }
  h.text("policy path");  // loading it will fail later, naming the file
  h.text(path.generic_string());
}

// Free cells no robot can reach (outside the walls, closed rooms) are left out, as `dodge plan`
// does: every robot computes the same grid from the same file.
void leaveOutUnreachable(Mission& mission) {
  std::vector<map::CellId> starts;
  for (const map::RobotStart& r : mission.robots) starts.push_back(mission.grid.id(r.cell));
  map::ReachableArea area = map::reachableArea(mission.grid, starts);
  if (!area.unreachable.empty()) {
    mission.grid = std::move(area.grid);
    mission.unreachable = std::move(area.regions);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API

Mission loadMission(const std::filesystem::path& path) {
  const std::string file = path.string();
  return parseMission(detail::readFile(path, Place{file}, "file"), file, path.parent_path());
}

Mission parseMission(std::string_view yaml_text, const std::string& source, const std::filesystem::path& base_dir) {
  const YamlMap top(detail::parseYaml(std::string(yaml_text), source), kMissionKeys, source, "", Place{source},
                    "a mission needs map and robots; configs/missions/yard-4.yaml is a commented example");
  Mission mission;
  mission.source = source;
  const MapEntry map_entry = readMap(top, base_dir);
  const std::vector<RobotEntry> robots = readRobots(top);
  mission.policy = readPolicy(top, base_dir);
  mission.planning = readPlanning(top);
  mission.timing = readTiming(top);
  mission.execution = readExecution(top);
  mission.replan = readReplan(top);
  mission.security_dir = readSecurity(top, base_dir);

  mission.map_file = map_entry.file;
  mission.terrain = map_entry.terrain;
  mission.footprint = readRobotSize(top);
  mission.grid = loadGrid(map_entry, mission.footprint);
  mission.robots = checkStarts(mission.grid, robots);
  leaveOutUnreachable(mission);
  return mission;
}

Mission withFootprint(const Mission& base, const map::Footprint& footprint, bool move_starts) {
  Mission m = base;
  m.footprint = footprint;
  const MapEntry entry{base.map_file, base.terrain, Place{base.source}};
  m.grid = loadGrid(entry, footprint);
  m.unreachable.clear();
  m.robots.clear();
  if (!move_starts) return m;
  for (const map::RobotStart& r : base.robots) {
    const map::WorldPoint p = base.grid.cellCentre(r.cell);
    const map::Cell c = m.grid.cellAt(p);
    std::ostringstream pose;
    pose << "[" << p.x << ", " << p.y << "]";
    if (!m.grid.inside(c) || m.grid.blocked(m.grid.id(c))) {
      throw InputError(base.source + ": robots: robot " + std::to_string(r.id) + " at pose " + pose.str() +
                       ": expected a free cell with the robot's footprint, found " +
                       (m.grid.inside(c) ? "cell " + map::cellText(c) + " blocked" : std::string("no cell")) +
                       "\nhint: a smaller radius or tool width, or other starts (--robots N draws them)");
    }
    m.robots.push_back({r.id, c});
  }
  map::validateStarts(m.grid, m.robots, base.source + ": robots with the footprint");
  leaveOutUnreachable(m);
  return m;
}

int blockSize(const Mission& mission) {
  return plan::chooseBlockSize(mission.grid, static_cast<int>(mission.robots.size()), mission.planning.block);
}

std::uint64_t missionHash(const Mission& mission) {
  Fnv1a h;
  h.text("dodge mission 1");
  const map::CellGrid& grid = mission.grid;
  h.text("grid");
  h.i64(grid.rows());
  h.i64(grid.cols());
  const std::span<const std::uint8_t> mask = grid.blockedMask();  // 0 free, 1 blocked
  h.bytes(std::string_view(reinterpret_cast<const char*>(mask.data()), mask.size()));
  const map::GridGeometry& g = grid.geometry();
  h.f64(g.resolution);
  h.f64(g.origin_x);
  h.f64(g.origin_y);
  h.f64(g.origin_yaw);
  h.i64(g.image_rows);

  std::vector<map::RobotStart> robots = mission.robots;
  std::sort(robots.begin(), robots.end(), byId);
  h.text("robots");
  h.u64(robots.size());
  for (const map::RobotStart& r : robots) {
    h.i64(r.id);
    h.i64(r.cell.row);
    h.i64(r.cell.col);
  }

  hashPolicy(h, mission.policy);

  h.text("planning");
  // A value given hashes as it always did; an absent one (the policy's) as a value no mission
  // can give.
  h.i64(mission.planning.lookahead.value_or(-1));
  h.f64(mission.planning.gamma.value_or(-1.0));
  h.u64(mission.planning.greedy ? 1 : 0);
  h.u64(mission.planning.seed);
  h.u64(mission.planning.post_pass.trim ? 0 : 1);  // keep_overlap, as the hash always had it
  h.u64(mission.planning.post_pass.balance ? 1 : 0);
  h.i64(blockSize(mission));  // the size used: auto and the number it picks agree
  h.text("timing");
  h.i64(mission.timing.heartbeat_period_ms);
  h.i64(mission.timing.dead_after_ms);
  h.i64(mission.timing.start_timeout_s);
  h.text("execution");
  h.f64(mission.execution.speed_cells_per_s);
  h.text("replan");
  h.text(toString(mission.replan.participants));
  h.text("robot");
  h.f64(mission.footprint.tool_width);
  h.f64(mission.footprint.radius);
  // Secured and open robots cannot hear each other; the folder may differ from robot to robot.
  // An open mission hashes as before the section existed.
  if (mission.security_dir) h.text("secured");
  return h.value();
}

namespace {

// A double-quoted YAML scalar: paths may hold ':' or '#'.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Shortest text that reads back as the same double, in plain notation where that is shortest
// (20, not 2e+01).
std::string exactNumber(double value) {
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

}  // namespace

std::string formatMission(const Mission& mission) {
  std::ostringstream out;
  out << "# A dodge mission file (documented in configs/missions/yard-4.yaml).\n";
  out << "map:\n";
  if (mission.terrain) {
    out << "  terrain: {rows: " << mission.terrain->rows << ", cols: " << mission.terrain->cols
        << ", seed: " << mission.terrain->seed << "}\n";
  } else {
    out << "  file: " << quoted(fs::absolute(mission.map_file).lexically_normal().generic_string()) << "\n";
  }
  out << "robots:\n";
  for (const map::RobotStart& r : mission.robots) {
    out << "  - {id: " << r.id << ", start: {cell: [" << r.cell.row << ", " << r.cell.col << "]}}\n";
  }
  out << "policy: " << quoted(fs::absolute(mission.policy).lexically_normal().generic_string()) << "\n";
  out << "planning: {";
  if (mission.planning.lookahead) out << "lookahead: " << *mission.planning.lookahead << ", ";
  if (mission.planning.gamma) out << "gamma: " << exactNumber(*mission.planning.gamma) << ", ";
  out << "greedy: " << (mission.planning.greedy ? "true" : "false") << ", seed: " << mission.planning.seed
      << ", keep_overlap: " << (mission.planning.post_pass.trim ? "false" : "true")
      << ", balance: " << (mission.planning.post_pass.balance ? "true" : "false") << ", block: "
      << (mission.planning.block == 0 ? std::string("auto") : std::to_string(mission.planning.block)) << "}\n";
  out << "timing: {heartbeat_period_ms: " << mission.timing.heartbeat_period_ms
      << ", dead_after_ms: " << mission.timing.dead_after_ms << ", start_timeout_s: " << mission.timing.start_timeout_s
      << "}\n";
  out << "execution: {speed_cells_per_s: " << exactNumber(mission.execution.speed_cells_per_s) << "}\n";
  out << "replan: {participants: " << toString(mission.replan.participants) << "}\n";
  if (mission.security_dir) {
    out << "security: {dir: " << quoted(fs::absolute(*mission.security_dir).lexically_normal().generic_string()) << "}\n";
  }
  if (mission.footprint.any()) {
    out << "robot: {";
    if (mission.footprint.tool_width > 0.0) out << "tool_width_m: " << exactNumber(mission.footprint.tool_width) << (mission.footprint.radius > 0.0 ? ", " : "");
    if (mission.footprint.radius > 0.0) out << "radius_m: " << exactNumber(mission.footprint.radius);
    out << "}\n";
  }
  return out.str();
}

int robotIndex(const Mission& mission, std::int64_t id) {
  for (std::size_t k = 0; k < mission.robots.size(); ++k) {
    if (mission.robots[k].id == id) return static_cast<int>(k);
  }
  return -1;
}

const map::RobotStart* findRobot(const Mission& mission, int id) {
  const auto it =
      std::find_if(mission.robots.begin(), mission.robots.end(), [id](const map::RobotStart& r) { return r.id == id; });
  return it == mission.robots.end() ? nullptr : &*it;
}

std::string_view toString(ReplanParticipants participants) {
  return participants == ReplanParticipants::all ? "all" : "neighbours";
}

}  // namespace dodge::config
