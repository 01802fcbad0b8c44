// Bad map files, made on purpose and at random: the ROS map reader (YAML and PGM), the text map
// reader and the mission reader either load a file or throw dodge::InputError naming the file;
// they never crash, hang, read out of bounds or throw anything else. Run it under the asan
// preset (address and undefined-behaviour sanitizers) to catch what a normal build would not:
//   cmake --preset asan && cmake --build --preset asan --target map_fuzz_test
//   build/asan/tests/map_fuzz_test
// The mutations are seeded (dodge::Rng), so a failure names a case that replays the same
// everywhere.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dodge/config/mission.hpp"
#include "dodge/core/error.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/map/map_io.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using dodge::testing_support::TempDir;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string dataFile(const std::string& name) { return readFile(fs::path(DODGE_TEST_DATA_DIR) / "maps" / name); }

// Loads `path` (with and without a footprint): success, or an InputError whose message names
// one of `names` (the YAML or its image). With the footprint a map too small or too coarse for
// the tool is a UsageError (the option does not suit the map), which must name the file too.
// Anything else fails, with `what` to replay it.
testing::AssertionResult loadsOrNamesTheFile(const fs::path& path, const std::vector<std::string>& names,
                                             const std::string& what) {
  for (const bool footprint : {false, true}) {
    dodge::map::Footprint f;
    if (footprint) {
      f.tool_width = 0.1;
      f.radius = 0.05;
    }
    try {
      const dodge::map::LoadedMap map = dodge::map::loadMap(path, f);
      if (map.grid.rows() < 0 || map.grid.cols() < 0) return testing::AssertionFailure() << what << ": negative grid size";
    } catch (const dodge::Error& e) {
      const std::string message = e.what();
      if (dynamic_cast<const dodge::InputError*>(&e) == nullptr && !(footprint && dynamic_cast<const dodge::UsageError*>(&e)))
        return testing::AssertionFailure() << what << ": expected an InputError, found " << typeid(e).name() << ": " << message;
      bool named = false;
      for (const auto& n : names) named = named || message.find(n) != std::string::npos;
      if (!named) return testing::AssertionFailure() << what << ": the error names neither file: " << message;
      if (message.find("expected") == std::string::npos && message.find("cannot") == std::string::npos)
        return testing::AssertionFailure() << what << ": the error says neither what was expected nor what failed: " << message;
    } catch (const std::exception& e) {
      return testing::AssertionFailure() << what << (footprint ? " (with a footprint)" : "")
                                         << ": expected an InputError, found " << typeid(e).name() << ": " << e.what();
    }
  }
  return testing::AssertionSuccess();
}

// A ROS map: `yaml` beside `pgm`, written under `dir`.
fs::path writeRosMap(const TempDir& dir, const std::string& yaml, const std::string& pgm) {
  dir.write("m.pgm", pgm);
  return dir.write("m.yaml", yaml);
}

const std::string kYaml =
    "image: m.pgm\nresolution: 0.05\norigin: [-1.5, 2.25, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\nmode: trinary\n";

std::string pgmHeader(const std::string& magic, const std::string& w, const std::string& h, const std::string& maxval) {
  return magic + "\n" + w + " " + h + "\n" + maxval + "\n";
}

TEST(MapFuzz, TruncatedPgmHeadersAndDataAreErrorsNamingTheImage) {
  TempDir dir;
  for (const std::string name : {"room.pgm", "room16.pgm", "raw.pgm"}) {
    const std::string pgm = dataFile(name);
    // Every prefix of the first 200 bytes, then every 97th prefix of the rest.
    for (std::size_t n = 0; n < pgm.size(); n += n < 200 ? 1 : 97) {
      const fs::path yaml = writeRosMap(dir, kYaml, pgm.substr(0, n));
      EXPECT_TRUE(loadsOrNamesTheFile(yaml, {"m.pgm", "m.yaml"}, name + " cut to " + std::to_string(n) + " bytes"));
    }
  }
}

TEST(MapFuzz, AbsurdSizesAndMaxvalsAreRefusedWithoutAllocatingThem) {
  TempDir dir;
  const std::vector<std::vector<std::string>> headers = {
      {"P5", "99999999", "99999999", "255"}, {"P5", "4294967297", "1", "255"}, {"P5", "-4", "4", "255"},
      {"P5", "0", "0", "255"},              {"P5", "4", "0", "255"},          {"P5", "4", "4", "0"},
      {"P5", "4", "4", "65535"},            {"P5", "4", "4", "65536"},        {"P5", "4", "4", "-1"},
      {"P5", "4", "4", "99999999999999999999"}, {"P2", "3", "3", "65535"},    {"P2", "2000000000", "2000000000", "255"},
      {"P5", "1e3", "4", "255"},            {"P6", "4", "4", "255"},          {"P5", "4 4", "", "255"},
  };
  for (const auto& h : headers) {
    std::string pgm = pgmHeader(h[0], h[1], h[2], h[3]);
    pgm += std::string(64, '\xfe');  // some data, less than most of these sizes claim
    const fs::path yaml = writeRosMap(dir, kYaml, pgm);
    EXPECT_TRUE(loadsOrNamesTheFile(yaml, {"m.pgm", "m.yaml"}, h[0] + " " + h[1] + "x" + h[2] + " maxval " + h[3]));
  }
  // 16-bit data: a valid 4x4 image, and one whose samples exceed its maxval.
  std::string wide = pgmHeader("P5", "4", "4", "1000");
  for (int k = 0; k < 16; ++k) wide += std::string{static_cast<char>(0x03), static_cast<char>(k % 2 ? 0xe8 : 0x00)};
  EXPECT_TRUE(loadsOrNamesTheFile(writeRosMap(dir, kYaml, wide), {"m.pgm", "m.yaml"}, "16-bit 4x4"));
  std::string over = pgmHeader("P5", "4", "4", "300");
  over += std::string(32, '\xff');
  EXPECT_TRUE(loadsOrNamesTheFile(writeRosMap(dir, kYaml, over), {"m.pgm", "m.yaml"}, "16-bit samples above maxval"));
}

TEST(MapFuzz, NonFiniteAndHugeNumbersInTheYamlAreErrorsNamingTheField) {
  TempDir dir;
  const std::string pgm = dataFile("room.pgm");
  const std::vector<std::pair<std::string, std::string>> fields = {
      {"resolution", ".nan"},       {"resolution", ".inf"},       {"resolution", "0"},
      {"resolution", "-0.05"},      {"resolution", "1e-300"},     {"resolution", "1e300"},
      {"occupied_thresh", ".nan"},  {"occupied_thresh", "-.inf"}, {"occupied_thresh", "1e400"},
      {"free_thresh", ".NaN"},      {"free_thresh", "-0.0"},      {"negate", "2"},
      {"negate", "99999999999999999999"}, {"origin", "[1e308, 1e308, 0]"}, {"origin", "[-1e308, 0, 0]"},
      {"origin", "[.nan, 0, 0]"},   {"origin", "[0, .inf, 0]"},   {"origin", "[0, 0, .nan]"},
      {"origin", "[0, 0, 1e300]"},  {"origin", "[1, 2]"},         {"origin", "[1, 2, 3, 4]"},
      {"origin", "{x: 1}"},         {"mode", "[trinary]"},        {"image", "''"},
      {"image", "."},               {"image", "/"},               {"image", "m.pgm\\0x"},
      {"image", "nonexistent/deeper/m.pgm"},
  };
  for (const auto& [key, value] : fields) {
    std::string yaml;
    std::istringstream lines(kYaml);
    for (std::string line; std::getline(lines, line);) {
      yaml += line.starts_with(key + ":") ? key + ": " + value : line;
      yaml += '\n';
    }
    const fs::path path = writeRosMap(dir, yaml, pgm);
    EXPECT_TRUE(loadsOrNamesTheFile(path, {"m.yaml", "m.pgm"}, key + ": " + value));
  }
}

TEST(MapFuzz, MalformedYamlDocumentsAreErrorsNamingTheFile) {
  TempDir dir;
  const std::string pgm = dataFile("room.pgm");
  std::string deep = "image: ";
  for (int k = 0; k < 5000; ++k) deep += '[';
  const std::vector<std::string> documents = {
      "",           "\n\n",        "---\n...\n",        "[]",        "image: [",       "image: {a: b",
      "\t image: m.pgm", "image: m.pgm\nimage: m.pgm\n", "? [a, b]\n: c\n", "&a image: *a", "image: *undefined",
      std::string("image: m.pgm\nresolution: 0.05\xff\xfe\n"), std::string(3, '\0'), deep,
      "image: !!binary AAAA\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
  };
  for (std::size_t k = 0; k < documents.size(); ++k) {
    const fs::path path = writeRosMap(dir, documents[k], pgm);
    EXPECT_TRUE(loadsOrNamesTheFile(path, {"m.yaml", "m.pgm"}, "document " + std::to_string(k)));
  }
}

// Random byte changes to a valid file: flip, overwrite, insert, delete, duplicate a span.
std::string mutate(std::string text, dodge::Rng& rng) {
  const int edits = 1 + static_cast<int>(rng.below(4));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = text.empty() ? 0 : static_cast<std::size_t>(rng.below(text.size()));
    switch (rng.below(5)) {
      case 0:
        if (!text.empty()) text[at] = static_cast<char>(text[at] ^ (1 << rng.below(8)));
        break;
      case 1:
        if (!text.empty()) text[at] = "0123456789 -.e\n:[]#P\xff"[rng.below(21)];
        break;
      case 2: text.insert(at, 1, static_cast<char>(rng.below(256))); break;
      case 3:
        if (!text.empty()) text.erase(at, 1 + static_cast<std::size_t>(rng.below(8)));
        break;
      default: {
        const std::size_t len = std::min<std::size_t>(text.size() - std::min(at, text.size()), 1 + rng.below(16));
        text.insert(at, text.substr(at, len));
        break;
      }
    }
  }
  return text;
}

TEST(MapFuzz, RandomlyDamagedRosMapsLoadOrNameTheFile) {
  TempDir dir;
  dodge::Rng rng(16);
  const std::string yaml = dataFile("room.yaml");
  for (const std::string name : {"room.pgm", "room16.pgm"}) {
    const std::string pgm = dataFile(name);
    // The header region (the first 120 bytes) matters most; mutations there, then anywhere.
    for (int k = 0; k < 600; ++k) {
      const bool header_only = k % 2 == 0;
      std::string damaged = header_only ? mutate(pgm.substr(0, 120), rng) + pgm.substr(std::min<std::size_t>(120, pgm.size()))
                                        : mutate(pgm, rng);
      const fs::path path = writeRosMap(dir, kYaml, damaged);
      EXPECT_TRUE(loadsOrNamesTheFile(path, {"m.pgm", "m.yaml"}, name + " mutation " + std::to_string(k)));
    }
  }
  for (int k = 0; k < 600; ++k) {
    std::string damaged = mutate(yaml, rng);
    // Keep the image reference pointing at the file written here.
    const auto image = damaged.find("room.pgm");
    if (image != std::string::npos) damaged.replace(image, 8, "m.pgm");
    const fs::path path = writeRosMap(dir, damaged, dataFile("room.pgm"));
    EXPECT_TRUE(loadsOrNamesTheFile(path, {"m.yaml", "m.pgm"}, "room.yaml mutation " + std::to_string(k)));
  }
}

TEST(MapFuzz, RandomlyDamagedTextMapsLoadOrNameTheFile) {
  TempDir dir;
  dodge::Rng rng(17);
  const std::string text = dataFile("warehouse.txt");
  for (int k = 0; k < 600; ++k) {
    const fs::path path = dir.write("m.txt", mutate(text, rng));
    EXPECT_TRUE(loadsOrNamesTheFile(path, {"m.txt"}, "warehouse.txt mutation " + std::to_string(k)));
  }
}

TEST(MapFuzz, RandomlyDamagedMissionsLoadOrNameTheFile) {
  TempDir dir;
  dodge::Rng rng(18);
  // A mission with every section, its map and policy beside it.
  dir.write("small.txt", readFile(fs::path(DODGE_TEST_DATA_DIR) / "missions" / "small.txt"));
  const std::string mission =
      "map:\n  file: small.txt\nrobots:\n  - id: 3\n    start: {cell: [2, 5]}\n  - id: 0\n    start: {pose: [0.5, 0.5]}\n"
      "planning: {lookahead: 2, gamma: 0.2, greedy: true, seed: 1, keep_overlap: false, balance: true, block: auto}\n"
      "timing: {heartbeat_period_ms: 100, dead_after_ms: 1000, start_timeout_s: 30}\n"
      "execution: {speed_cells_per_s: 20}\nreplan: {participants: neighbours}\nrobot: {tool_width_m: 0.5, radius_m: 0.1}\n";
  for (int k = 0; k < 800; ++k) {
    const std::string damaged = mutate(mission, rng);
    try {
      dodge::config::parseMission(damaged, "m.yaml", dir.path());
    } catch (const dodge::InputError& e) {
      const std::string message = e.what();
      EXPECT_TRUE(message.find("m.yaml") != std::string::npos || message.find("small.txt") != std::string::npos)
          << "mutation " << k << ": the error names neither file: " << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutation " << k << ": expected an InputError, found " << typeid(e).name() << ": " << e.what();
    }
  }
}

}  // namespace
