#pragma once
// The mission file: one YAML file that every robot of a fleet reads (`dodge-agent --mission FILE
// --id K`), so that all of them plan from the same map, starts, policy and options. Robots whose
// missions hash differently (missionHash) refuse each other.
//
//   map:                       # required; exactly one of file, terrain
//     file: ../maps/yard.txt   #   a ROS map (.yaml/.yml) or a text map (anything else), relative
//                              #   to the mission file's folder unless absolute
//     terrain:                 #   or a generated outdoor terrain (map::generateTerrain, 10% obstacles,
//       rows: 20               #   1 m per mini-cell); rows, cols: integers in 1..4096 (cells),
//       cols: 20               #   seed: a non-negative integer; all three required
//       seed: 7
//   robots:                    # required; 1 to 20 robots
//     - id: 0                  #   an integer in 0..19, distinct
//       start: {cell: [1, 1]}  #   exactly one of cell [row, col] or pose [x, y] (world metres,
//     - id: 1                  #   taken to the cell holding it, CellGrid::cellAt)
//       start: {pose: [27.5, 16.5]}
//   policy: ../policy/dodge.policy  # optional, relative to the mission's folder; absent or empty:
//                              #   dodge::defaultPolicyPath(). Not read here (see missionHash).
//   planning:                  # optional, as are all its keys
//     lookahead: 2             #   f of heuristic guidance, eq. (10): an integer in 0..10
//     gamma: 0.2               #   gamma of eq. (10): a number in [0, 1]; both absent: the
//                              #   policy file's (what its weights were trained with)
//     greedy: true             #   true or false; false samples actions, seeded by `seed`
//     seed: 1                  #   a non-negative integer (up to 2^64 - 1)
//     keep_overlap: false      #   true or false; false keeps a cell claimed twice in one subarea
//                              #   where the others stay connected (plan::trimOverlaps)
//     balance: true            #   true or false; true moves border cells from larger to smaller
//                              #   neighbouring subareas until the sizes are even (plan::balanceSubareas)
//     block: auto              #   auto or an integer in 1..4096: the policy plans on blocks of
//                              #   that many cells square (plan/blocks.hpp); 1 is cell level, auto
//                              #   plan::autoBlockSize of the map. The hash takes the size used.
//   timing:                    # optional, as are all its keys
//     heartbeat_period_ms: 100 #   an integer in 10..10000
//     dead_after_ms: 1000      #   an integer in 1..600000, above 2 x heartbeat_period_ms: a peer
//                              #   silent this long is dead
//     start_timeout_s: 30      #   an integer in 1..3600: how long to wait for every robot at start
//   execution:                 # optional
//     speed_cells_per_s: 20    #   a positive number: mini-cells per second of simulated driving
//   replan:                    # optional
//     participants: neighbours #   who re-plans when a robot dies: neighbours (the dead robot's
//                              #   neighbours) or all (every survivor)
//   robot:                     # optional: the robot's size (map/footprint.hpp); absent, a map
//     tool_width_m: 0.5        #   pixel is a mini-cell. A positive number: the map is resampled
//                              #   so that a mini-cell is this wide (start cells are then cells
//                              #   of the resampled grid; poses are taken to them)
//     radius_m: 0.3            #   0 or more: obstacles are inflated by it first
//   security:                  # optional: DDS Security on (README "DDS Security")
//     dir: ../security         #   the folder `dodge security init` wrote, relative to the
//                              #   mission's folder; each robot reads its own files from it
//
// An optional section left empty (`timing:` with nothing under it) takes all its defaults.
// Starts come from the mission only: a text map's start marks are ignored. Every key is checked;
// unknown keys are rejected with a did-you-mean hint, and every bad value throws
// dodge::InputError naming file:line:col, the field, what was expected and what was found, e.g.
//   mission.yaml:12:9: robots[2].start: robot 7: cell (31, 4) is an obstacle
// configs/missions/yard-4.yaml and terrain-8.yaml are commented examples.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/map/cell_grid.hpp"
#include "dodge/map/map_io.hpp"
#include "dodge/map/reachable.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/post_pass.hpp"

namespace dodge::config {

struct PlanningOptions {
  std::optional<int> lookahead;  // f of heuristic guidance, eq. (10); 0..10; absent: the policy's
  std::optional<double> gamma;   // gamma of eq. (10); [0, 1]; absent: the policy's
  bool greedy = true;      // greedy decoding; false samples actions seeded by `seed`
  std::uint64_t seed = 1;  // the plan's random choices
  plan::PostPass post_pass;  // keep_overlap: !post_pass.trim; balance: post_pass.balance
  int block = 0;             // 0: auto (plan::autoBlockSize); else the block size in cells
};

struct TimingOptions {
  int heartbeat_period_ms = 100;  // 10..10000
  int dead_after_ms = 1000;       // 1..600000 and > 2 * heartbeat_period_ms
  int start_timeout_s = 30;       // 1..3600: waiting for every robot of the mission at start-up
};

struct ExecutionOptions {
  double speed_cells_per_s = 20.0;  // > 0: mini-cells per second of simulated driving
};

// Who takes part in re-planning after a robot dies.
enum class ReplanParticipants {
  neighbours,  // only the dead robot's neighbours (robots whose subareas touch its own)
  all,         // every survivor
};

struct ReplanOptions {
  ReplanParticipants participants = ReplanParticipants::neighbours;
};

struct Mission {
  std::string source;                       // the mission file, for messages
  std::filesystem::path map_file;           // resolved map.file; empty for a generated terrain
  std::optional<map::TerrainSpec> terrain;  // map.terrain (robots 0: the starts are the mission's)
  map::CellGrid grid;                       // the loaded or generated map, without the free cells no start reaches
  std::vector<map::FreeRegion> unreachable; // those cells' regions (map::reachableArea), largest first
  std::vector<map::RobotStart> robots;      // sorted by id; starts checked against `grid`
  std::filesystem::path policy;             // resolved; defaultPolicyPath() when not given
  PlanningOptions planning;
  TimingOptions timing;
  ExecutionOptions execution;
  ReplanOptions replan;
  map::Footprint footprint;                 // robot.tool_width_m, robot.radius_m (0: none); the grid has it applied
  std::optional<std::filesystem::path> security_dir;  // security.dir, resolved; absent: DDS Security off
};

// Reads and checks a mission file; relative paths in it are taken from its folder.
Mission loadMission(const std::filesystem::path& path);
// The same for mission text; `source` names it in messages, `base_dir` anchors relative paths.
Mission parseMission(std::string_view yaml_text, const std::string& source, const std::filesystem::path& base_dir);

// FNV-1a over a canonical encoding of what robots must agree on: the grid (size, blocked mask and
// world geometry), the robots (ids and start cells), the policy file's bytes, and the planning,
// timing, execution and replan options. Not hashed: file names and paths, YAML layout and
// comments, how a start was written (a pose and the cell holding it agree). A policy file that
// cannot be read is hashed by its path string instead; loading it will fail later, where the
// error names it.
std::uint64_t missionHash(const Mission& mission);

// The mission with another robot size: the map read again with `footprint` (map/footprint.hpp),
// each start moved to the cell holding its pose, the unreachable cells left out again. Throws
// InputError naming the robot and its pose when that cell is blocked. Without move_starts the
// robots are dropped (the caller places new ones) and the whole resampled grid is kept.
Mission withFootprint(const Mission& base, const map::Footprint& footprint, bool move_starts = true);

// The block size the mission's learned plans use on its grid: planning.block, auto resolved
// (plan::chooseBlockSize). Every epoch of the mission uses it.
int blockSize(const Mission& mission);

// The mission as a self-contained YAML file: every option written out, the map file and the
// policy as absolute paths, starts as cells. parseMission of it gives a mission with the same
// missionHash (tests and tools write missions with it; `dodge mission` prints one).
std::string formatMission(const Mission& mission);

// The index in mission.robots of the robot with `id`, or -1 when the mission has none (ids come
// signed from files and unsigned from the wire; both fit).
int robotIndex(const Mission& mission, std::int64_t id);

// The robot with `id`, or nullptr when the mission has none.
const map::RobotStart* findRobot(const Mission& mission, int id);

// "neighbours" or "all", as the mission file spells them.
std::string_view toString(ReplanParticipants participants);

}  // namespace dodge::config
