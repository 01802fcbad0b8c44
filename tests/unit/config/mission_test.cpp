#include "dodge/config/mission.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "dodge/core/error.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/policy/policy_file.hpp"
#include "error_message.hpp"
#include "temp_dir.hpp"

namespace dodge::config {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

fs::path missionsDir() { return fs::path(DODGE_TEST_DATA_DIR) / "missions"; }
fs::path dataPath(std::string_view name) { return missionsDir() / name; }
fs::path configPath(std::string_view name) { return fs::path(DODGE_CONFIGS_DIR) / name; }

using testing_support::inputError;

// Mission text named "mission.yaml", its relative paths taken from tests/data/missions.
Mission parse(std::string_view yaml) { return parseMission(yaml, "mission.yaml", missionsDir()); }
std::string missionError(std::string_view yaml) {
  return inputError([&] { parse(yaml); });
}

// tests/data/missions/small.txt is 4 x 6 cells with obstacles at (1, 1) and (1, 4).
constexpr std::string_view kMapAndRobots =
    "map:\n"
    "  file: small.txt\n"
    "robots:\n"
    "  - id: 0\n"
    "    start: {cell: [0, 0]}\n"
    "  - id: 1\n"
    "    start: {cell: [3, 4]}\n";

// kMapAndRobots followed by `rest`.
std::string withRest(std::string_view rest) { return std::string(kMapAndRobots) + std::string(rest); }

// The map section of kMapAndRobots followed by `robots`.
std::string withRobots(std::string_view robots) { return "map:\n  file: small.txt\nrobots:\n" + std::string(robots); }

// A fresh folder under the system temp directory, removed with everything in it at the end.
using testing_support::TempDir;

// ---------------------------------------------------------------------------------------------
// Missions that load

TEST(MissionTest, YardExampleLoads) {
  const fs::path file = configPath("missions/yard-4.yaml");
  const Mission mission = loadMission(file);
  EXPECT_EQ(mission.source, file.string());
  EXPECT_EQ(mission.map_file, file.parent_path() / "../maps/yard.txt");
  EXPECT_FALSE(mission.terrain.has_value());
  EXPECT_EQ(mission.grid.rows(), 20);
  EXPECT_EQ(mission.grid.cols(), 30);
  // The starts the yard map marks with 0-3.
  const std::vector<map::RobotStart> expected{{0, {1, 1}}, {1, {3, 27}}, {2, {15, 2}}, {3, {16, 23}}};
  ASSERT_EQ(mission.robots.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(mission.robots[k].id, expected[k].id);
    EXPECT_EQ(mission.robots[k].cell, expected[k].cell) << "robot " << expected[k].id;
  }
  EXPECT_EQ(mission.policy, file.parent_path() / "../policy/dodge.policy");
  // The example spells out every default; f is left to the policy file (its own line is a comment).
  EXPECT_FALSE(mission.planning.lookahead);
  EXPECT_EQ(mission.planning.gamma, 0.2);
  EXPECT_TRUE(mission.planning.greedy);
  EXPECT_EQ(mission.planning.seed, 1U);
  EXPECT_EQ(mission.timing.heartbeat_period_ms, 100);
  EXPECT_EQ(mission.timing.dead_after_ms, 1000);
  EXPECT_EQ(mission.timing.start_timeout_s, 30);
  EXPECT_DOUBLE_EQ(mission.execution.speed_cells_per_s, 20.0);
  EXPECT_EQ(mission.replan.participants, ReplanParticipants::neighbours);
}

// formatMission writes a mission that reads back as the same mission, from any folder.
TEST(MissionTest, FormattedMissionReadsBackWithTheSameHash) {
  TempDir dir;
  for (const char* name : {"missions/yard-4.yaml", "missions/terrain-8.yaml"}) {
    Mission mission = loadMission(configPath(name));
    mission.planning.gamma = 0.3;  // a value with no short binary form
    mission.execution.speed_cells_per_s = 123.456;
    const std::string text = formatMission(mission);
    const Mission back = parseMission(text, "formatted.yaml", dir.path());
    EXPECT_EQ(missionHash(back), missionHash(mission)) << name << ":\n" << text;
    Mission without = mission;  // gamma left to the policy is written so, and hashes apart
    without.planning.gamma.reset();
    const Mission back_without = parseMission(formatMission(without), "formatted.yaml", dir.path());
    EXPECT_FALSE(back_without.planning.gamma);
    EXPECT_EQ(missionHash(back_without), missionHash(without));
    EXPECT_NE(missionHash(without), missionHash(mission));
    EXPECT_EQ(back.robots.size(), mission.robots.size());
    EXPECT_EQ(back.planning.gamma, 0.3);
    EXPECT_EQ(back.execution.speed_cells_per_s, 123.456);
    EXPECT_EQ(back.replan.participants, mission.replan.participants);
    // Numbers in their shortest plain form where that is shortest: 20, not 2e+01.
    mission.execution.speed_cells_per_s = 20;
    EXPECT_NE(formatMission(mission).find("speed_cells_per_s: 20}"), std::string::npos) << formatMission(mission);
  }
}

TEST(MissionTest, YardExampleCommentsPoseIsRobotOnesCell) {
  const Mission mission = loadMission(configPath("missions/yard-4.yaml"));
  EXPECT_EQ(mission.grid.cellAt({27.5, 16.5}), (map::Cell{3, 27}));
}

TEST(MissionTest, TerrainExampleLoads) {
  const Mission mission = loadMission(configPath("missions/terrain-8.yaml"));
  EXPECT_TRUE(mission.map_file.empty());
  ASSERT_TRUE(mission.terrain.has_value());
  EXPECT_EQ(mission.terrain->rows, 20);
  EXPECT_EQ(mission.terrain->cols, 20);
  EXPECT_EQ(mission.terrain->seed, 7U);
  map::TerrainSpec spec;
  spec.rows = 20;
  spec.cols = 20;
  spec.seed = 7;
  const map::CellGrid generated = map::generateTerrain(spec).grid;
  EXPECT_EQ(map::terrainChecksum(mission.grid, {}), map::terrainChecksum(generated, {}));
  EXPECT_EQ(mission.grid.freeCount(), 360);  // 10% of 400 cells are obstacles
  const std::vector<map::RobotStart> expected{{0, {1, 1}},   {1, {1, 18}}, {2, {7, 9}},   {3, {10, 2}},
                                              {4, {10, 17}}, {5, {18, 1}}, {6, {18, 18}}, {7, {14, 10}}};
  ASSERT_EQ(mission.robots.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(mission.robots[k].id, expected[k].id);
    EXPECT_EQ(mission.robots[k].cell, expected[k].cell) << "robot " << expected[k].id;
  }
  EXPECT_EQ(mission.policy, policy::defaultPolicyPath());
  EXPECT_EQ(mission.planning.seed, 7U);
  EXPECT_EQ(mission.replan.participants, ReplanParticipants::all);
}

TEST(MissionTest, LeftOutKeysTakeTheirDefaults) {
  const Mission mission = parse(kMapAndRobots);
  EXPECT_EQ(mission.source, "mission.yaml");
  EXPECT_EQ(mission.policy, policy::defaultPolicyPath());
  // Left out, gamma and f are the policy file's.
  EXPECT_FALSE(mission.planning.lookahead);
  EXPECT_FALSE(mission.planning.gamma);
  EXPECT_TRUE(mission.planning.greedy);
  EXPECT_EQ(mission.planning.seed, 1U);
  EXPECT_TRUE(mission.planning.post_pass.trim);
  EXPECT_TRUE(mission.planning.post_pass.balance);
  EXPECT_EQ(mission.timing.heartbeat_period_ms, 100);
  EXPECT_EQ(mission.timing.dead_after_ms, 1000);
  EXPECT_EQ(mission.timing.start_timeout_s, 30);
  EXPECT_DOUBLE_EQ(mission.execution.speed_cells_per_s, 20.0);
  EXPECT_EQ(mission.replan.participants, ReplanParticipants::neighbours);
}

TEST(MissionTest, EmptySectionsAndAnEmptyPolicyTakeTheDefaults) {
  const Mission mission =
      parse(withRest("policy: \"\"\nplanning:\ntiming:\n  # nothing set\nexecution: {}\nreplan:\n"));
  EXPECT_EQ(mission.policy, policy::defaultPolicyPath());
  EXPECT_FALSE(mission.planning.lookahead);
  EXPECT_EQ(mission.timing.dead_after_ms, 1000);
  EXPECT_DOUBLE_EQ(mission.execution.speed_cells_per_s, 20.0);
  EXPECT_EQ(mission.replan.participants, ReplanParticipants::neighbours);
}

TEST(MissionTest, ReadsEveryOption) {
  const Mission mission =
      parse(withRest("policy: /opt/dodge/fleet.policy\n"
                     "planning: {lookahead: 0, gamma: 1, greedy: FALSE, seed: 18446744073709551615, keep_overlap: true,\n"
                     "           balance: false}\n"
                     "timing: {heartbeat_period_ms: 250, dead_after_ms: 501, start_timeout_s: 3600}\n"
                     "execution: {speed_cells_per_s: 2.5}\n"
                     "replan: {participants: all}\n"));
  EXPECT_EQ(mission.policy, fs::path("/opt/dodge/fleet.policy"));
  EXPECT_EQ(mission.planning.lookahead, 0);
  EXPECT_EQ(mission.planning.gamma, 1.0);
  EXPECT_FALSE(mission.planning.greedy);
  EXPECT_EQ(mission.planning.seed, 18446744073709551615ULL);
  EXPECT_FALSE(mission.planning.post_pass.trim);
  EXPECT_FALSE(mission.planning.post_pass.balance);
  EXPECT_EQ(mission.timing.heartbeat_period_ms, 250);
  EXPECT_EQ(mission.timing.dead_after_ms, 501);
  EXPECT_EQ(mission.timing.start_timeout_s, 3600);
  EXPECT_DOUBLE_EQ(mission.execution.speed_cells_per_s, 2.5);
  EXPECT_EQ(mission.replan.participants, ReplanParticipants::all);
  EXPECT_EQ(toString(mission.replan.participants), "all");
  EXPECT_EQ(toString(ReplanParticipants::neighbours), "neighbours");
}

TEST(MissionTest, RelativePathsAreTakenFromTheMissionFolder) {
  const Mission mission = loadMission(dataPath("good.yaml"));
  EXPECT_EQ(mission.map_file, missionsDir() / "small.txt");
  EXPECT_EQ(mission.policy, missionsDir() / "fake.policy");
  EXPECT_EQ(mission.grid.rows(), 4);
  EXPECT_EQ(mission.grid.cols(), 6);
}

TEST(MissionTest, AbsolutePathsAreKept) {
  const fs::path map = dataPath("small.txt");
  const Mission mission = parseMission(
      "map: {file: \"" + map.string() + "\"}\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n", "m.yaml", "/nowhere/at/all");
  EXPECT_EQ(mission.map_file, map);
}

TEST(MissionTest, LoadsARosMap) {
  // tests/data/maps/room.yaml: 3 x 2 cells, ".##" over "..#".
  const Mission mission = parse("map:\n  file: ../maps/room.yaml\nrobots:\n  - {id: 0, start: {cell: [1, 1]}}\n");
  EXPECT_EQ(mission.grid.rows(), 2);
  EXPECT_EQ(mission.grid.cols(), 3);
  EXPECT_DOUBLE_EQ(mission.grid.geometry().resolution, 0.05);
}

TEST(MissionTest, RobotsAreSortedByIdAndFoundById) {
  const Mission mission = loadMission(dataPath("good.yaml"));
  ASSERT_EQ(mission.robots.size(), 2U);
  EXPECT_EQ(mission.robots[0].id, 0);
  EXPECT_EQ(mission.robots[1].id, 3);
  ASSERT_NE(findRobot(mission, 3), nullptr);
  EXPECT_EQ(findRobot(mission, 3)->cell, (map::Cell{2, 5}));
  EXPECT_EQ(findRobot(mission, 1), nullptr);
}

TEST(MissionTest, PosesAreTakenToTheCellHoldingThem) {
  // A text map's cells are 1 m from the origin at the bottom-left corner: row 3 is y in [0, 1).
  const Mission mission = loadMission(dataPath("good.yaml"));
  EXPECT_EQ(findRobot(mission, 0)->cell, (map::Cell{3, 0}));
  const Mission edge = parse(withRobots("  - {id: 5, start: {pose: [5.99, 3.01]}}\n"));
  EXPECT_EQ(edge.robots[0].cell, (map::Cell{0, 5}));
}

TEST(MissionTest, TheMissionsStartsWinOverTheTextMapsMarks) {
  // small.txt marks robot 0 at (0, 0) and robot 1 at (3, 4); the mission puts only robot 7 on (0, 0).
  const Mission mission = parse(withRobots("  - {id: 7, start: {cell: [0, 0]}}\n"));
  ASSERT_EQ(mission.robots.size(), 1U);
  EXPECT_EQ(mission.robots[0].id, 7);
  EXPECT_EQ(mission.robots[0].cell, (map::Cell{0, 0}));
}

TEST(MissionTest, TwentyRobotsWithIdsUpToNineteen) {
  // The 20 free cells of small.txt, robot 19 first.
  const std::vector<map::Cell> cells{{0, 0}, {0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {1, 0}, {1, 2}, {1, 3}, {1, 5},
                                     {2, 0}, {2, 1}, {2, 2}, {2, 3}, {2, 4}, {2, 5}, {3, 0}, {3, 1}, {3, 2}, {3, 3}};
  std::string robots;
  for (int id = 0; id < 20; ++id) {
    const map::Cell c = cells[static_cast<std::size_t>(id)];
    robots += "  - {id: " + std::to_string(19 - id) + ", start: {cell: [" + std::to_string(c.row) + ", " +
              std::to_string(c.col) + "]}}\n";
  }
  const Mission mission = parse(withRobots(robots));
  ASSERT_EQ(mission.robots.size(), 20U);
  EXPECT_EQ(mission.robots.front().id, 0);
  EXPECT_EQ(mission.robots.back().id, 19);
}

// ---------------------------------------------------------------------------------------------
// The file and its syntax

TEST(MissionErrorTest, MissingFileNamesThePath) {
  EXPECT_EQ(inputError([] { loadMission(dataPath("nowhere.yaml")); }),
            dataPath("nowhere.yaml").string() + ": file: expected an existing file, found nothing there");
}

TEST(MissionErrorTest, SyntaxErrorNamesTheFileLineAndColumn) {
  EXPECT_EQ(inputError([] { loadMission(dataPath("bad_syntax.yaml")); }),
            dataPath("bad_syntax.yaml").string() +
                ":4:1: YAML: expected well-formed YAML, found a syntax error (end of map flow not found)");
}

TEST(MissionErrorTest, TopLevelMustBeAMap) {
  constexpr std::string_view kKeys = "map, robots, policy, planning, timing, execution, replan, robot, security";
  EXPECT_EQ(missionError("- map\n- robots\n"),
            "mission.yaml:1:1: top level: expected a map with keys " + std::string(kKeys) + ", found a list");
  EXPECT_EQ(missionError("# only a comment\n"),
            "mission.yaml: top level: expected a map with keys " + std::string(kKeys) + ", found an empty document");
}

TEST(MissionErrorTest, UnknownKeyGetsADidYouMeanHint) {
  EXPECT_EQ(missionError(withRest("replans: {participants: all}\n")),
            "mission.yaml:8:1: key: expected one of map, robots, policy, planning, timing, execution, replan, robot, security, found "
            "'replans'\nhint: did you mean 'replan'?");
}

TEST(MissionErrorTest, UnknownKeyFarFromAnyGetsNoHint) {
  const std::string message = missionError(withRest("colour: red\n"));
  EXPECT_THAT(message, HasSubstr("mission.yaml:8:1: key: expected one of map, robots,"));
  EXPECT_THAT(message, Not(HasSubstr("hint:")));
}

TEST(MissionErrorTest, UnknownNestedKeyNamesItsSection) {
  EXPECT_EQ(missionError(withRest("timing:\n  heartbeat_period: 100\n")),
            "mission.yaml:9:3: key in timing: expected one of heartbeat_period_ms, dead_after_ms, start_timeout_s, "
            "found 'heartbeat_period'\nhint: did you mean 'heartbeat_period_ms'?");
  EXPECT_EQ(missionError(withRobots("  - {id: 0, start: {cell: [0, 0]}, speed: 3}\n")),
            "mission.yaml:4:36: key in robots[0]: expected one of id, start, found 'speed'");
  EXPECT_EQ(missionError(withRobots("  - {id: 0, start: {cel: [0, 0]}}\n")),
            "mission.yaml:4:21: key in robots[0].start: expected one of cell, pose, found 'cel'\n"
            "hint: did you mean 'cell'?");
}

TEST(MissionErrorTest, DuplicateKeyNamesBothLines) {
  EXPECT_EQ(missionError(withRest("planning:\n  gamma: 0.3\n  greedy: true\n  gamma: 0.4\n")),
            "mission.yaml:11:3: planning.gamma: expected the key once, found it again (first on line 9)");
  EXPECT_EQ(missionError(withRest("map: {file: small.txt}\n")),
            "mission.yaml:8:1: map: expected the key once, found it again (first on line 1)");
}

TEST(MissionErrorTest, MissingRequiredKeysAreReportedAtTheParent) {
  EXPECT_EQ(missionError("robots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml: map: expected a map with exactly one of file, terrain, found no 'map' key\n"
            "hint: a mission needs map and robots; configs/missions/yard-4.yaml is a commented example");
  EXPECT_EQ(missionError("map: {file: small.txt}\n"),
            "mission.yaml: robots: expected a list of robots, each {id, start}, found no 'robots' key\n"
            "hint: a mission needs map and robots; configs/missions/yard-4.yaml is a commented example");
}

// ---------------------------------------------------------------------------------------------
// map

TEST(MissionMapErrorTest, ExactlyOneOfFileAndTerrain) {
  EXPECT_EQ(missionError("robots: [{id: 0, start: {cell: [0, 0]}}]\n"
                         "map:\n  file: small.txt\n  terrain: {rows: 5, cols: 5, seed: 1}\n"),
            "mission.yaml:2:1: map: expected exactly one of file, terrain, found both");
  EXPECT_EQ(missionError("map: {}\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:1:1: map: expected exactly one of file, terrain, found neither");
}

TEST(MissionMapErrorTest, MapMustBeAMap) {
  EXPECT_EQ(missionError("map:\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:1:1: map: expected a map with keys file, terrain, found an empty value");
  EXPECT_EQ(missionError("map: small.txt\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:1:6: map: expected a map with keys file, terrain, found 'small.txt'");
}

TEST(MissionMapErrorTest, FileMustBeAFileName) {
  EXPECT_EQ(missionError("map:\n  file: [a.txt, b.txt]\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:2:9: map.file: expected a map file name (a ROS map .yaml or a text map), found a list");
  EXPECT_EQ(missionError("map:\n  file:\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:2:3: map.file: expected a map file name (a ROS map .yaml or a text map), found an empty "
            "value");
}

TEST(MissionMapErrorTest, MissingMapFileIsReportedAtItsKey) {
  EXPECT_EQ(missionError("map:\n  file: nowhere.txt\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:2:9: map.file: expected an existing file, found nothing at '" +
                (missionsDir() / "nowhere.txt").string() + "'");
}

TEST(MissionMapErrorTest, ABadMapIsReportedInItsOwnFile) {
  const std::string message =
      missionError("map: {file: ../maps/bad_char.txt}\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n");
  EXPECT_THAT(message, HasSubstr((missionsDir() / "../maps/bad_char.txt").string() + ":"));
  EXPECT_THAT(message, HasSubstr(": cell: expected one of . # 0-9 a-z A-Z, found "));
}

TEST(MissionMapErrorTest, TerrainNeedsRowsColsAndSeed) {
  EXPECT_EQ(missionError("map:\n  terrain:\n    rows: 5\n    cols: 5\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:2:3: map.terrain.seed: expected a non-negative integer, found no 'seed' key");
  EXPECT_EQ(missionError("map: {terrain: {seed: 1, cols: 5}}\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:1:7: map.terrain.rows: expected an integer in 1..4096 (cells), found no 'rows' key");
  EXPECT_EQ(missionError("map:\n  terrain: 5x5\nrobots: [{id: 0, start: {cell: [0, 0]}}]\n"),
            "mission.yaml:2:12: map.terrain: expected a map with keys rows, cols, seed, found '5x5'");
}

TEST(MissionMapErrorTest, TerrainSizeAndSeedAreChecked) {
  const std::string robots = "robots: [{id: 0, start: {cell: [0, 0]}}]\n";
  EXPECT_EQ(missionError("map: {terrain: {rows: 0, cols: 5, seed: 1}}\n" + robots),
            "mission.yaml:1:23: map.terrain.rows: expected an integer in 1..4096 (cells), found '0'");
  EXPECT_EQ(missionError("map: {terrain: {rows: 5, cols: 4097, seed: 1}}\n" + robots),
            "mission.yaml:1:32: map.terrain.cols: expected an integer in 1..4096 (cells), found '4097'");
  EXPECT_EQ(missionError("map: {terrain: {rows: 5, cols: 5.5, seed: 1}}\n" + robots),
            "mission.yaml:1:32: map.terrain.cols: expected an integer in 1..4096 (cells), found '5.5'");
  EXPECT_EQ(missionError("map: {terrain: {rows: 5, cols: 5, seed: -1}}\n" + robots),
            "mission.yaml:1:41: map.terrain.seed: expected a non-negative integer, found '-1'");
}

// ---------------------------------------------------------------------------------------------
// robots

TEST(MissionRobotsErrorTest, RobotsMustBeANonEmptyList) {
  EXPECT_EQ(missionError(withRobots("  id: 0\n")),
            "mission.yaml:4:3: robots: expected a list of robots, each {id, start}, found a map");
  EXPECT_EQ(missionError("map: {file: small.txt}\nrobots: []\n"),
            "mission.yaml:2:9: robots: expected at least 1 robot, found an empty list");
  EXPECT_EQ(missionError("map: {file: small.txt}\nrobots:\n"),
            "mission.yaml:2:1: robots: expected a list of robots, each {id, start}, found an empty value");
}

TEST(MissionRobotsErrorTest, ARobotMustBeAMap) {
  EXPECT_EQ(missionError(withRobots("  - {id: 0, start: {cell: [0, 0]}}\n  - 3\n")),
            "mission.yaml:5:5: robots[1]: expected a map with keys id, start, found '3'");
}

TEST(MissionRobotsErrorTest, IdIsRequired) {
  EXPECT_EQ(missionError(withRobots("  - start: {cell: [0, 0]}\n")),
            "mission.yaml:4:5: robots[0].id: expected an integer in 0..19, found no 'id' key");
}

TEST(MissionRobotsErrorTest, IdMustBeAnIntegerInRange) {
  EXPECT_EQ(missionError(withRobots("  - {id: 20, start: {cell: [0, 0]}}\n")),
            "mission.yaml:4:10: robots[0].id: expected an integer in 0..19, found '20'");
  EXPECT_EQ(missionError(withRobots("  - {id: -1, start: {cell: [0, 0]}}\n")),
            "mission.yaml:4:10: robots[0].id: expected an integer in 0..19, found '-1'");
  EXPECT_EQ(missionError(withRobots("  - {id: abc, start: {cell: [0, 0]}}\n")),
            "mission.yaml:4:10: robots[0].id: expected an integer in 0..19, found 'abc'");
}

TEST(MissionRobotsErrorTest, DuplicateIdNamesBothPlaces) {
  EXPECT_EQ(missionError(withRobots("  - id: 2\n    start: {cell: [0, 0]}\n  - id: 1\n    start: {cell: [0, 1]}\n"
                                    "  - id: 2\n    start: {cell: [0, 2]}\n")),
            "mission.yaml:8:9: robots[2].id: expected a distinct id, found 2 again (first as robots[0].id at line 4, "
            "col 9)");
}

TEST(MissionRobotsErrorTest, StartIsRequiredAndIsExactlyOneOfCellAndPose) {
  EXPECT_EQ(missionError(withRobots("  - id: 0\n")),
            "mission.yaml:4:5: robots[0].start: expected a map with exactly one of cell, pose, found no 'start' key");
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: {cell: [0, 0], pose: [0.5, 3.5]}\n")),
            "mission.yaml:5:5: robots[0].start: expected exactly one of cell, pose, found both");
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: {}\n")),
            "mission.yaml:5:5: robots[0].start: expected exactly one of cell, pose, found neither");
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: [0, 0]\n")),
            "mission.yaml:5:12: robots[0].start: expected a map with keys cell, pose, found a list");
}

TEST(MissionRobotsErrorTest, CellIsTwoIntegers) {
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: {cell: [0, 0, 1]}\n")),
            "mission.yaml:5:19: robots[0].start.cell: expected a list of 2 integers [row, col], found 3 items");
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: {cell: 4}\n")),
            "mission.yaml:5:19: robots[0].start.cell: expected a list of 2 integers [row, col], found '4'");
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: {cell: [0, x]}\n")),
            "mission.yaml:5:23: robots[0].start.cell[1]: expected an integer, found 'x'");
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: {cell: [1.5, 0]}\n")),
            "mission.yaml:5:20: robots[0].start.cell[0]: expected an integer, found '1.5'");
}

TEST(MissionRobotsErrorTest, PoseIsTwoNumbers) {
  EXPECT_EQ(
      missionError(withRobots("  - id: 0\n    start: {pose: [1.5]}\n")),
      "mission.yaml:5:19: robots[0].start.pose: expected a list of 2 numbers [x, y] (world metres), found 1 item");
  EXPECT_EQ(missionError(withRobots("  - id: 0\n    start: {pose: [abc, 1]}\n")),
            "mission.yaml:5:20: robots[0].start.pose[0]: expected a number, found 'abc'");
}

TEST(MissionRobotsErrorTest, StartOnAnObstacleNamesTheRobot) {
  EXPECT_EQ(missionError(withRobots("  - {id: 0, start: {cell: [0, 0]}}\n  - {id: 1, start: {cell: [0, 1]}}\n"
                                    "  - id: 7\n    start: {cell: [1, 4]}\n")),
            "mission.yaml:7:19: robots[2].start: robot 7: cell (1, 4) is an obstacle");
}

TEST(MissionRobotsErrorTest, StartOffTheMap) {
  EXPECT_EQ(missionError(withRobots("  - id: 3\n    start: {cell: [4, 0]}\n")),
            "mission.yaml:5:19: robots[0].start: robot 3: cell (4, 0) is off the map, which has 4 rows and 6 columns");
  EXPECT_EQ(missionError(withRobots("  - id: 3\n    start: {cell: [0, -1]}\n")),
            "mission.yaml:5:19: robots[0].start: robot 3: cell (0, -1) is off the map, which has 4 rows and 6 "
            "columns");
}

TEST(MissionRobotsErrorTest, PoseOffTheMapOrOnAnObstacleShowsItsCell) {
  EXPECT_EQ(missionError(withRobots("  - id: 3\n    start: {pose: [-0.5, 2.5]}\n")),
            "mission.yaml:5:19: robots[0].start: robot 3: cell (1, -1) is off the map, which has 4 rows and 6 columns\n"
            "hint: pose [-0.5, 2.5] lies in cell (1, -1) of a map with 1 m cells and its origin at (0, 0)");
  EXPECT_EQ(missionError(withRobots("  - id: 3\n    start: {pose: [1.2, 2.9]}\n")),
            "mission.yaml:5:19: robots[0].start: robot 3: cell (1, 1) is an obstacle\n"
            "hint: pose [1.2, 2.9] lies in cell (1, 1) of a map with 1 m cells and its origin at (0, 0)");
}

TEST(MissionRobotsErrorTest, TwoRobotsOnOneCellNameBothPlaces) {
  // Robot 4's pose lies in robot 0's cell (0, 0).
  EXPECT_EQ(
      missionError(withRobots("  - id: 0\n    start: {cell: [0, 0]}\n  - id: 4\n    start: {pose: [0.9, 3.1]}\n")),
      "mission.yaml:7:19: robots[1].start: robot 4: cell (0, 0) is already robot 0's start (robots[0].start at "
      "line 5, col 19)");
}

// ---------------------------------------------------------------------------------------------
// policy and the options

TEST(MissionOptionsErrorTest, PolicyMustBeAFileName) {
  EXPECT_EQ(missionError(withRest("policy: [a.policy]\n")),
            "mission.yaml:8:9: policy: expected a policy file name, found a list");
}

// security.dir turns DDS Security on; the folder is taken from the mission's folder, reads back
// from the formatted mission, and hashes the mission apart from the open one.
TEST(MissionTest, ASecuritySectionNamesTheFolderFromTheMissionsFolder) {
  const Mission open = parse(kMapAndRobots);
  EXPECT_FALSE(open.security_dir);
  const Mission secured = parse(withRest("security: {dir: ../security}\n"));
  ASSERT_TRUE(secured.security_dir);
  EXPECT_EQ(*secured.security_dir, missionsDir() / "../security");
  EXPECT_NE(missionHash(secured), missionHash(open));
  TempDir dir;
  const Mission back = parseMission(formatMission(secured), "formatted.yaml", dir.path());
  ASSERT_TRUE(back.security_dir);
  EXPECT_EQ(fs::weakly_canonical(*back.security_dir), fs::weakly_canonical(*secured.security_dir));
  EXPECT_EQ(missionHash(back), missionHash(secured));
  EXPECT_FALSE(parse(withRest("security:\n")).security_dir);  // an empty section: off
}

TEST(MissionOptionsErrorTest, SecurityNeedsADir) {
  EXPECT_EQ(missionError(withRest("security: {folder: x}\n")),
            "mission.yaml:8:12: key in security: expected one of dir, found 'folder'");
  EXPECT_EQ(missionError(withRest("security: {dir: [x]}\n")),
            "mission.yaml:8:17: security.dir: expected the folder dodge security init wrote, found a list");
}

TEST(MissionOptionsErrorTest, SectionsMustBeMaps) {
  EXPECT_EQ(missionError(withRest("timing: 5\n")),
            "mission.yaml:8:9: timing: expected a map with keys heartbeat_period_ms, dead_after_ms, start_timeout_s, "
            "found '5'");
  EXPECT_EQ(missionError(withRest("replan: [all]\n")),
            "mission.yaml:8:9: replan: expected a map with keys participants, found a list");
}

TEST(MissionOptionsErrorTest, LookaheadIsAnIntegerInZeroToTen) {
  EXPECT_EQ(missionError(withRest("planning:\n  lookahead: 11\n")),
            "mission.yaml:9:14: planning.lookahead: expected an integer in 0..10, found '11'");
  EXPECT_EQ(missionError(withRest("planning:\n  lookahead: two\n")),
            "mission.yaml:9:14: planning.lookahead: expected an integer in 0..10, found 'two'");
}

TEST(MissionOptionsErrorTest, GammaIsANumberInZeroToOne) {
  EXPECT_EQ(missionError(withRest("planning:\n  gamma: 1.5\n")),
            "mission.yaml:9:10: planning.gamma: expected a number in [0, 1], found '1.5'");
  EXPECT_EQ(missionError(withRest("planning:\n  gamma: abc\n")),
            "mission.yaml:9:10: planning.gamma: expected a number in [0, 1], found 'abc'");
  EXPECT_EQ(missionError(withRest("planning:\n  gamma:\n")),
            "mission.yaml:9:3: planning.gamma: expected a number in [0, 1], found an empty value");
}

TEST(MissionOptionsErrorTest, GreedyIsTrueOrFalse) {
  EXPECT_EQ(missionError(withRest("planning:\n  greedy: yes\n")),
            "mission.yaml:9:11: planning.greedy: expected true or false, found 'yes'");
}

TEST(MissionOptionsErrorTest, KeepOverlapAndBalanceAreTrueOrFalse) {
  EXPECT_EQ(missionError(withRest("planning:\n  keep_overlap: 1\n")),
            "mission.yaml:9:17: planning.keep_overlap: expected true or false, found '1'");
  EXPECT_EQ(missionError(withRest("planning:\n  balance: even\n")),
            "mission.yaml:9:12: planning.balance: expected true or false, found 'even'");
}

// Free cells no start reaches are left out of the mission's grid and listed, as in `dodge plan`.
TEST(MissionTest, FreeCellsNoStartReachesAreLeftOut) {
  const TempDir dir;
  dir.write("site.txt", ".###\n.#..\n.###\n");
  const Mission m = parseMission("map: {file: site.txt}\nrobots: [{id: 0, start: {cell: [1, 2]}}]\n", "m.yaml", dir.path());
  EXPECT_EQ(m.grid.freeCount(), 2);
  ASSERT_EQ(m.unreachable.size(), 1U);
  EXPECT_EQ(m.unreachable[0].cells, 3);
}

// robot.tool_width_m resamples the map (a text map's cells are 1 m: 2 m mini-cells halve each
// side); the start is a cell of the resampled grid.
TEST(MissionTest, TheRobotsToolWidthResamplesTheMap) {
  const TempDir dir;
  dir.write("field.txt", "........\n........\n........\n........\n");
  const Mission m = parseMission("map: {file: field.txt}\nrobots: [{id: 0, start: {cell: [1, 1]}}]\nrobot: {tool_width_m: 1.0, radius_m: 0.25}\n",
                                 "m.yaml", dir.path());
  EXPECT_EQ(m.grid.rows(), 2);
  EXPECT_EQ(m.grid.cols(), 4);
  EXPECT_DOUBLE_EQ(m.footprint.tool_width, 1.0);
  EXPECT_DOUBLE_EQ(m.grid.geometry().resolution, 1.0);
  const Mission again = parseMission(formatMission(m), "again.yaml", dir.path());
  EXPECT_EQ(missionHash(again), missionHash(m));
  EXPECT_EQ(missionError(withRest("robot: {tool_width_m: 0}\n")),
            "mission.yaml:8:23: robot.tool_width_m: expected a positive number (metres), found '0'");
}

TEST(MissionOptionsErrorTest, BlockIsAutoOrAnIntegerInOneTo4096) {
  EXPECT_EQ(missionError(withRest("planning:\n  block: 0\n")),
            "mission.yaml:9:10: planning.block: expected auto or an integer in 1..4096 (cells), found '0'");
  EXPECT_EQ(missionError(withRest("planning:\n  block: automatic\n")),
            "mission.yaml:9:10: planning.block: expected auto or an integer in 1..4096 (cells), found 'automatic'");
}

TEST(MissionOptionsErrorTest, SeedIsANonNegativeInteger) {
  EXPECT_EQ(missionError(withRest("planning:\n  seed: -3\n")),
            "mission.yaml:9:9: planning.seed: expected a non-negative integer, found '-3'");
  EXPECT_EQ(missionError(withRest("planning:\n  seed: 18446744073709551616\n")),
            "mission.yaml:9:9: planning.seed: expected a non-negative integer, found '18446744073709551616'");
}

TEST(MissionOptionsErrorTest, HeartbeatPeriodIsInRange) {
  EXPECT_EQ(
      missionError(withRest("timing:\n  heartbeat_period_ms: 5\n")),
      "mission.yaml:9:24: timing.heartbeat_period_ms: expected an integer in 10..10000 (milliseconds), found '5'");
  EXPECT_EQ(missionError(withRest("timing:\n  heartbeat_period_ms: 10001\n")),
            "mission.yaml:9:24: timing.heartbeat_period_ms: expected an integer in 10..10000 (milliseconds), found "
            "'10001'");
}

TEST(MissionOptionsErrorTest, DeadAfterIsInRange) {
  EXPECT_EQ(missionError(withRest("timing:\n  dead_after_ms: 600001\n")),
            "mission.yaml:9:18: timing.dead_after_ms: expected an integer in 1..600000 (milliseconds), found '600001'");
}

TEST(MissionOptionsErrorTest, DeadAfterMustExceedTwoHeartbeats) {
  EXPECT_EQ(missionError(withRest("timing:\n  heartbeat_period_ms: 100\n  dead_after_ms: 200\n")),
            "mission.yaml:10:18: timing.dead_after_ms: expected an integer above 2 x heartbeat_period_ms (200), found "
            "'200'\nhint: a peer is dead after dead_after_ms without a heartbeat; allow it to miss at least two");
  // The default dead_after_ms (1000) does not fit a slow heartbeat: reported at the heartbeat.
  EXPECT_EQ(missionError(withRest("timing:\n  heartbeat_period_ms: 500\n")),
            "mission.yaml:9:24: timing.dead_after_ms: expected an integer above 2 x heartbeat_period_ms (1000), found "
            "the default 1000\nhint: a peer is dead after dead_after_ms without a heartbeat; allow it to miss at least "
            "two");
  EXPECT_NO_THROW(parse(withRest("timing:\n  heartbeat_period_ms: 500\n  dead_after_ms: 1001\n")));
}

TEST(MissionOptionsErrorTest, StartTimeoutIsInRange) {
  EXPECT_EQ(missionError(withRest("timing:\n  start_timeout_s: 0\n")),
            "mission.yaml:9:20: timing.start_timeout_s: expected an integer in 1..3600 (seconds), found '0'");
}

TEST(MissionOptionsErrorTest, SpeedIsAPositiveNumber) {
  EXPECT_EQ(missionError(withRest("execution:\n  speed_cells_per_s: 0\n")),
            "mission.yaml:9:22: execution.speed_cells_per_s: expected a positive number (mini-cells per second), found "
            "'0'");
  EXPECT_EQ(missionError(withRest("execution:\n  speed_cells_per_s: fast\n")),
            "mission.yaml:9:22: execution.speed_cells_per_s: expected a positive number (mini-cells per second), found "
            "'fast'");
  EXPECT_EQ(missionError(withRest("execution:\n  speed_cells_per_s: .inf\n")),
            "mission.yaml:9:22: execution.speed_cells_per_s: expected a positive number (mini-cells per second), found "
            "'.inf'");
}

TEST(MissionOptionsErrorTest, ParticipantsIsNeighboursOrAll) {
  EXPECT_EQ(missionError(withRest("replan:\n  participants: neighbors\n")),
            "mission.yaml:9:17: replan.participants: expected one of neighbours, all, found 'neighbors'\n"
            "hint: did you mean 'neighbours'?");
  EXPECT_EQ(missionError(withRest("replan:\n  participants: everyone\n")),
            "mission.yaml:9:17: replan.participants: expected one of neighbours, all, found 'everyone'");
  EXPECT_EQ(missionError(withRest("replan:\n  participants: [all]\n")),
            "mission.yaml:9:17: replan.participants: expected one of neighbours, all, found a list");
}

// ---------------------------------------------------------------------------------------------
// missionHash

// A mission with a map and a policy in a temp folder; each test changes one thing in its text.
class MissionHashTest : public ::testing::Test {
 protected:
  MissionHashTest() {
    dir_.write("field.txt", "......\n.#..#.\n......\n......\n");
    dir_.write("other.txt", "......\n.#...#\n......\n......\n");  // one obstacle moved
    dir_.write("wide.txt", ".......\n.#..#..\n.......\n.......\n");
    dir_.write("a.policy", "policy A bytes");
    dir_.write("copy-of-a.policy", "policy A bytes");
    dir_.write("b.policy", "policy B bytes");
  }

  static constexpr std::string_view kBase =
      "# base mission\n"
      "map:\n"
      "  file: field.txt\n"
      "robots:\n"
      "  - id: 0\n"
      "    start: {cell: [0, 0]}\n"
      "  - id: 1\n"
      "    start: {cell: [3, 4]}\n"
      "policy: a.policy\n"
      "planning:\n"
      "  lookahead: 2\n"
      "  gamma: 0.2\n"
      "  greedy: true\n"
      "  seed: 1\n"
      "  keep_overlap: false\n"
      "  balance: true\n"
      "  block: auto\n"
      "timing:\n"
      "  heartbeat_period_ms: 100\n"
      "  dead_after_ms: 1000\n"
      "  start_timeout_s: 30\n"
      "execution:\n"
      "  speed_cells_per_s: 20\n"
      "replan:\n"
      "  participants: neighbours\n";

  std::uint64_t hashOf(std::string_view yaml) const {
    return missionHash(parseMission(yaml, "mission.yaml", dir_.path()));
  }

  // kBase with `from` (which must occur in it) replaced by `to`.
  static std::string changed(std::string_view from, std::string_view to) {
    std::string text(kBase);
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("changed: '" + std::string(from) + "' is not in the mission");
    return text.replace(at, from.size(), to);
  }

  TempDir dir_;
};

TEST_F(MissionHashTest, SameMissionSameHash) { EXPECT_EQ(hashOf(kBase), hashOf(kBase)); }

TEST_F(MissionHashTest, LayoutCommentsAndDefaultsDoNotChangeIt) {
  const std::uint64_t base = hashOf(kBase);
  // Flow style, keys in another order, no comments, the defaults left out (gamma and f, whose
  // default is the policy's, given), robots listed the other way round, a start given as the
  // pose of the same cell, the same policy bytes elsewhere.
  EXPECT_EQ(hashOf("robots: [{start: {cell: [3, 4]}, id: 1}, {id: 0, start: {pose: [0.5, 3.5]}}]\n"
                   "policy: copy-of-a.policy\n"
                   "planning: {gamma: 0.2, lookahead: 2}\n"
                   "map: {file: \"./field.txt\"}\n"),
            base);
  EXPECT_EQ(hashOf(changed("# base mission\n", "# another comment\n\n")), base);
  EXPECT_EQ(hashOf(changed("  gamma: 0.2\n", "  gamma: 0.20   # trailing comment\n")), base);
  EXPECT_EQ(hashOf(changed("  speed_cells_per_s: 20\n", "  speed_cells_per_s: 20.0\n")), base);
  // The block size used is hashed: auto on this small map is cell level.
  EXPECT_EQ(hashOf(changed("block: auto", "block: 1")), base);
  EXPECT_EQ(hashOf(changed("  greedy: true\n", "  greedy: True\n")), base);
}

TEST_F(MissionHashTest, EachThingRobotsAgreeOnChangesIt) {
  const std::uint64_t base = hashOf(kBase);
  const std::vector<std::pair<std::string_view, std::string_view>> changes{
      {"file: field.txt", "file: other.txt"},                                // blocked mask
      {"file: field.txt", "file: wide.txt"},                                 // grid size
      {"  - id: 1\n", "  - id: 2\n"},                                        // a robot id
      {"{cell: [3, 4]}", "{cell: [3, 5]}"},                                  // a start cell
      {"  - id: 1\n", "  - id: 2\n    start: {cell: [2, 2]}\n  - id: 1\n"},  // one robot more
      {"policy: a.policy", "policy: b.policy"},                              // policy bytes
      {"lookahead: 2", "lookahead: 3"},
      {"gamma: 0.2", "gamma: 0.25"},
      {"  gamma: 0.2\n", ""},      // gamma left to the policy file
      {"  lookahead: 2\n", ""},    // f left to the policy file
      {"greedy: true", "greedy: false"},
      {"seed: 1", "seed: 2"},
      {"keep_overlap: false", "keep_overlap: true"},
      {"balance: true", "balance: false"},
      {"block: auto", "block: 2"},
      {"heartbeat_period_ms: 100", "heartbeat_period_ms: 110"},
      {"dead_after_ms: 1000", "dead_after_ms: 1001"},
      {"start_timeout_s: 30", "start_timeout_s: 31"},
      {"speed_cells_per_s: 20", "speed_cells_per_s: 21"},
      {"participants: neighbours", "participants: all"},
  };
  for (const auto& [from, to] : changes) {
    EXPECT_NE(hashOf(changed(from, to)), base) << "changing '" << from << "' to '" << to << "'";
  }
}

TEST_F(MissionHashTest, TerrainSeedChangesIt) {
  const std::string robots = "robots: [{id: 0, start: {cell: [0, 1]}}]\n";
  // Both seeds leave (0, 1) free.
  const std::uint64_t seed7 = hashOf("map: {terrain: {rows: 20, cols: 20, seed: 7}}\n" + robots);
  EXPECT_EQ(hashOf("map:\n  terrain: {seed: 7, rows: 20, cols: 20}\n" + robots), seed7);
  EXPECT_NE(hashOf("map: {terrain: {rows: 20, cols: 20, seed: 8}}\n" + robots), seed7);
}

TEST_F(MissionHashTest, AMissingPolicyIsHashedByItsPath) {
  // Neither file exists: the missions still hash (loading the policy fails later) and differ.
  const std::uint64_t x = hashOf(changed("policy: a.policy", "policy: x.policy"));
  const std::uint64_t y = hashOf(changed("policy: a.policy", "policy: y.policy"));
  EXPECT_NE(x, y);
  EXPECT_EQ(x, hashOf(changed("policy: a.policy", "policy: x.policy")));
  EXPECT_NE(x, hashOf(kBase));
}

TEST_F(MissionHashTest, DoesNotDependOnTheMissionsNameOrFolder) {
  const TempDir other;
  other.write("field.txt", "......\n.#..#.\n......\n......\n");
  other.write("a.policy", "policy A bytes");
  EXPECT_EQ(missionHash(parseMission(kBase, "elsewhere.yaml", other.path())), hashOf(kBase));
}

}  // namespace
}  // namespace dodge::config
