#include "dodge/map/map_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "dodge/core/error.hpp"
#include "error_message.hpp"
#include "temp_dir.hpp"

namespace dodge::map {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string dataPath(std::string_view name) { return (fs::path(DODGE_TEST_DATA_DIR) / "maps" / name).string(); }

// Rows of the grid, '#' blocked and '.' free, so a failing comparison shows the map.
std::string picture(const CellGrid& grid) {
  std::string s;
  for (int r = 0; r < grid.rows(); ++r) {
    for (int c = 0; c < grid.cols(); ++c) s += grid.blocked(grid.id(Cell{r, c})) ? '#' : '.';
    s += '\n';
  }
  return s;
}

using testing_support::inputError;

std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

// A fresh temp folder (removed at the end) that also writes map_server YAML files.
class TempDir : public testing_support::TempDir {
 public:
  // A map_server YAML naming `image` by its absolute path; `keys` are the lines after it.
  fs::path writeYaml(const fs::path& image, std::string_view keys = kGoodKeys) const {
    return write("map.yaml", "image: \"" + image.string() + "\"\n" + std::string(keys));
  }

  static constexpr std::string_view kGoodKeys =
      "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
};

// The YAML loader reads an image through a YAML file; this puts one in front of a data image.
std::string loadImageError(std::string_view image_name) {
  const TempDir dir;
  return inputError([&] { loadRosMap(dir.writeYaml(dataPath(image_name))); });
}

std::string loadWrittenImageError(const TempDir& dir, std::string_view pgm_bytes) {
  return inputError([&] { loadRosMap(dir.writeYaml(dir.write("image.pgm", pgm_bytes))); });
}

constexpr std::string_view kAllKeys = "image, resolution, origin, negate, occupied_thresh, free_thresh, mode";

// ---------------------------------------------------------------------------------------------
// ROS maps that load

TEST(RosMapTest, LoadsTrinaryP5WithDefaultNegateAndMode) {
  const LoadedMap map = loadRosMap(dataPath("room.yaml"));
  // 7 x 5 pixels: the odd last row and column are dropped; 205 is unknown, 220 is free.
  EXPECT_EQ(picture(map.grid), ".##\n..#\n");
  EXPECT_EQ(map.grid.freeCount(), 3);
  const GridGeometry& g = map.grid.geometry();
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  EXPECT_DOUBLE_EQ(g.origin_x, -1.5);
  EXPECT_DOUBLE_EQ(g.origin_y, 2.25);
  EXPECT_DOUBLE_EQ(g.origin_yaw, 0.5);
  EXPECT_EQ(g.image_rows, 5);
  EXPECT_TRUE(map.starts.empty());
  EXPECT_EQ(map.source, dataPath("room.yaml"));
}

TEST(RosMapTest, NegatedP2OfInvertedImageGivesTheSameCells) {
  EXPECT_EQ(picture(loadRosMap(dataPath("room_negate.yaml")).grid), ".##\n..#\n");
}

TEST(RosMapTest, AcceptsNegateAsTrueOrFalse) {
  const TempDir dir;
  const std::string rest(TempDir::kGoodKeys);
  EXPECT_EQ(picture(loadRosMap(dir.writeYaml(dataPath("room_inverted.pgm"), rest + "negate: true\n")).grid),
            ".##\n..#\n");
  EXPECT_EQ(picture(loadRosMap(dir.writeYaml(dataPath("room.pgm"), rest + "negate: False\n")).grid), ".##\n..#\n");
}

TEST(RosMapTest, ScaleModeUsesTheGivenThresholds) {
  // free_thresh 0.1: the light grey 220 (p = 0.137) is no longer free.
  EXPECT_EQ(picture(loadRosMap(dataPath("room_scale.yaml")).grid), ".##\n#.#\n");
}

TEST(RosMapTest, RawModeFreesOnlyZeroPixels) { EXPECT_EQ(picture(loadRosMap(dataPath("raw.yaml")).grid), ".#\n#.\n"); }

TEST(RosMapTest, RawModeIgnoresNegate) {
  const TempDir dir;
  const fs::path yaml = dir.writeYaml(dataPath("raw.pgm"), std::string(TempDir::kGoodKeys) + "mode: raw\nnegate: 1\n");
  EXPECT_EQ(picture(loadRosMap(yaml).grid), ".#\n#.\n");
}

TEST(RosMapTest, ReadsSixteenBitPixelsBigEndian) {
  // Read little-endian, 0xFF00 would be near-black and 0x00FF near-white: the picture would flip.
  const LoadedMap map = loadRosMap(dataPath("room16.yml"));
  EXPECT_EQ(picture(map.grid), ".#\n#.\n");
  EXPECT_DOUBLE_EQ(map.grid.geometry().resolution, 0.025);
  EXPECT_DOUBLE_EQ(map.grid.geometry().origin_x, 10.0);
  EXPECT_DOUBLE_EQ(map.grid.geometry().origin_y, -4.0);
  EXPECT_EQ(map.grid.geometry().image_rows, 4);
}

TEST(RosMapTest, FindsAnAbsoluteImagePath) {
  const TempDir dir;
  EXPECT_EQ(picture(loadRosMap(dir.writeYaml(dataPath("room.pgm"))).grid), ".##\n..#\n");
}

TEST(RosMapTest, IgnoresBytesAfterTheP5Pixels) {
  const TempDir dir;
  EXPECT_EQ(picture(loadRosMap(dir.writeYaml(dataPath("trailing_garbage.pgm"))).grid), ".\n");
}

TEST(LoadMapTest, PicksTheLoaderByExtension) {
  EXPECT_EQ(picture(loadMap(dataPath("room.yaml")).grid), ".##\n..#\n");
  EXPECT_EQ(picture(loadMap(dataPath("room16.yml")).grid), ".#\n#.\n");
  const LoadedMap text = loadMap(dataPath("warehouse.txt"));
  EXPECT_EQ(picture(text.grid), "....#\n.##..\n.....\n");
  EXPECT_EQ(text.starts.size(), 3U);
}

// ---------------------------------------------------------------------------------------------
// ROS map YAML that does not load

TEST(RosYamlErrorTest, MissingFileNamesThePath) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("nowhere.yaml")); }),
            dataPath("nowhere.yaml") + ": file: expected an existing file, found nothing there");
}

TEST(RosYamlErrorTest, SyntaxErrorNamesFileLineAndColumn) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_syntax.yaml")); }),
            dataPath("bad_syntax.yaml") +
                ":3:7: YAML: expected well-formed YAML, found a syntax error (end of sequence flow not found)");
}

TEST(RosYamlErrorTest, TopLevelMustBeAMap) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_top_level.yaml")); }),
            dataPath("bad_top_level.yaml") + ":1:1: top level: expected a map with keys " + std::string(kAllKeys) +
                ", found a list");
}

TEST(RosYamlErrorTest, EmptyFileIsAnEmptyDocument) {
  const TempDir dir;
  const fs::path yaml = dir.write("empty.yaml", "# nothing here\n");
  EXPECT_EQ(inputError([&] { loadRosMap(yaml); }), yaml.string() + ": top level: expected a map with keys " +
                                                       std::string(kAllKeys) + ", found an empty document");
}

// map_server ignores keys it does not read (map_type in the navigation stack's own maps); so do
// we, with a warning naming them. A misspelt key still fails, as the key it should have been.
TEST(RosYamlErrorTest, AMisspeltKeyFailsAsTheMissingOneWithAHint) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_unknown_key.yaml")); }),
            dataPath("bad_unknown_key.yaml") + ": occupied_thresh: expected a number in [0, 1], found no 'occupied_thresh' key\n"
                                               "hint: line 4 has 'occupied_threshold', ignored as unknown: did you mean 'occupied_thresh'?");
}

TEST(RosYamlErrorTest, APngImageIsNamed) {
  const TempDir dir;
  const std::string message = inputError([&] {
    loadRosMap(dir.writeYaml(dir.write("map.png", std::string("\x89PNG\r\n\x1a\n", 8) + "rest of a png")));
  });
  EXPECT_THAT(message, HasSubstr("map.png:1:1: magic number: expected 'P5' (binary PGM) or 'P2' (ASCII PGM), found a PNG image"));
  EXPECT_THAT(message, HasSubstr("hint: PNG is not read here"));
}

TEST(RosMapTest, UnknownKeysAreIgnoredWithAWarning) {
  const TempDir dir;
  const LoadedMap m =
      loadRosMap(dir.writeYaml(dataPath("room.pgm"), std::string(TempDir::kGoodKeys) + "map_type: occupancy\ncolour_of_the_walls: red\n"));
  EXPECT_GT(m.grid.freeCount(), 0);
  ASSERT_EQ(m.warnings.size(), 1U);
  EXPECT_THAT(m.warnings[0], HasSubstr("map.yaml: ignored keys that map_server does not read: map_type (line 6), colour_of_the_walls (line 7)"));
}

TEST(RosYamlErrorTest, DuplicateKeyNamesBothLines) {
  EXPECT_EQ(
      inputError([] { loadRosMap(dataPath("bad_duplicate_key.yaml")); }),
      dataPath("bad_duplicate_key.yaml") + ":6:1: resolution: expected the key once, found it again (first on line 2)");
}

TEST(RosYamlErrorTest, MissingRequiredKeyNamesTheFile) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_missing_key.yaml")); }),
            dataPath("bad_missing_key.yaml") +
                ": resolution: expected a positive number (metres per pixel), found no 'resolution' key\n"
                "hint: a map_server YAML needs image, resolution, origin, occupied_thresh and free_thresh");
}

TEST(RosYamlErrorTest, ResolutionMustBePositive) {
  EXPECT_EQ(
      inputError([] { loadRosMap(dataPath("bad_resolution.yaml")); }),
      dataPath("bad_resolution.yaml") + ":2:13: resolution: expected a positive number (metres per pixel), found '-1'");
}

TEST(RosYamlErrorTest, ResolutionMustBeANumber) {
  const TempDir dir;
  const fs::path image = dataPath("room.pgm");
  const std::string rest = "origin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  EXPECT_THAT(inputError([&] { loadRosMap(dir.writeYaml(image, "resolution: fine\n" + rest)); }),
              HasSubstr("map.yaml:2:13: resolution: expected a positive number (metres per pixel), found 'fine'"));
  // An empty value is reported at its key: yaml-cpp marks it at the start of the next line.
  EXPECT_THAT(
      inputError([&] { loadRosMap(dir.writeYaml(image, "resolution:\n" + rest)); }),
      HasSubstr("map.yaml:2:1: resolution: expected a positive number (metres per pixel), found an empty value"));
  EXPECT_THAT(inputError([&] { loadRosMap(dir.writeYaml(image, "resolution: .inf\n" + rest)); }),
              HasSubstr("found '.inf'"));
}

TEST(RosYamlErrorTest, OriginNeedsThreeItems) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_origin.yaml")); }),
            dataPath("bad_origin.yaml") + ":3:9: origin: expected a list of 3 numbers [x, y, yaw], found 2 items");
}

TEST(RosYamlErrorTest, OriginItemsMustBeNumbers) {
  const TempDir dir;
  const fs::path image = dataPath("room.pgm");
  const std::string rest = "resolution: 0.05\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  EXPECT_THAT(inputError([&] { loadRosMap(dir.writeYaml(image, rest + "origin: [0, zero, 0]\n")); }),
              HasSubstr("map.yaml:5:13: origin[1]: expected a number, found 'zero'"));
  EXPECT_THAT(inputError([&] { loadRosMap(dir.writeYaml(image, rest + "origin: 0\n")); }),
              HasSubstr("map.yaml:5:9: origin: expected a list of 3 numbers [x, y, yaw], found '0'"));
}

TEST(RosYamlErrorTest, NegateMustBeZeroOrOne) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_negate.yaml")); }),
            dataPath("bad_negate.yaml") + ":4:9: negate: expected 0, 1, true or false, found '2'");
}

TEST(RosYamlErrorTest, ThresholdMustLieInZeroToOne) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_threshold.yaml")); }),
            dataPath("bad_threshold.yaml") + ":4:18: occupied_thresh: expected a number in [0, 1], found '1.5'");
}

TEST(RosYamlErrorTest, FreeThresholdMustBeBelowOccupied) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_threshold_order.yaml")); }),
            dataPath("bad_threshold_order.yaml") +
                ":5:14: free_thresh: expected a number below occupied_thresh (0.65), found '0.7'\n"
                "hint: map_server's usual values are free_thresh: 0.196 and occupied_thresh: 0.65");
}

TEST(RosYamlErrorTest, ModeMustBeKnown) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_mode.yaml")); }),
            dataPath("bad_mode.yaml") + ":2:7: mode: expected one of trinary, scale, raw, found 'ternary'");
}

TEST(RosYamlErrorTest, MissingImageIsReportedAtTheImageKey) {
  EXPECT_EQ(inputError([] { loadRosMap(dataPath("bad_missing_image.yaml")); }),
            dataPath("bad_missing_image.yaml") + ":1:8: image: expected an existing file, found nothing at '" +
                dataPath("nowhere.pgm") + "'");
}

TEST(RosYamlErrorTest, ImageMustBeAFileName) {
  const TempDir dir;
  const fs::path yaml = dir.write("map.yaml", "image: [a.pgm, b.pgm]\n" + std::string(TempDir::kGoodKeys));
  EXPECT_EQ(inputError([&] { loadRosMap(yaml); }),
            yaml.string() + ":1:8: image: expected a PGM file name, found a list");
}

// ---------------------------------------------------------------------------------------------
// PGM images that do not load

TEST(PgmErrorTest, WrongMagicNumberGetsAHint) {
  EXPECT_EQ(loadImageError("bad_magic.pgm"),
            dataPath("bad_magic.pgm") +
                ":1:1: magic number: expected 'P5' (binary PGM) or 'P2' (ASCII PGM), found 'P6'\n"
                "hint: save the map as a greyscale PGM, e.g. `convert map.png -colorspace Gray map.pgm`");
}

TEST(PgmErrorTest, BinaryMagicIsShownEscaped) {
  const TempDir dir;
  EXPECT_THAT(loadWrittenImageError(dir, "\x7f" "ELF\x02\x01"), HasSubstr("image.pgm:1:1: magic number: expected "
                                                                         "'P5' (binary PGM) or 'P2' (ASCII PGM), "
                                                                         "found '\\x7fELF\\x02\\x01'"));
  EXPECT_THAT(loadWrittenImageError(dir, ""), HasSubstr("image.pgm:1:1: magic number: expected 'P5' (binary PGM) or "
                                                        "'P2' (ASCII PGM), found an empty file"));
}

TEST(PgmErrorTest, BadWidthNamesLineAndColumn) {
  EXPECT_EQ(loadImageError("bad_width.pgm"),
            dataPath("bad_width.pgm") + ":3:1: width: expected a positive integer, found 'four'");
}

TEST(PgmErrorTest, MaxvalOutOfRange) {
  EXPECT_EQ(loadImageError("bad_maxval.pgm"),
            dataPath("bad_maxval.pgm") + ":3:1: maxval: expected an integer in 1..65535, found '70000'");
  const TempDir dir;
  EXPECT_THAT(loadWrittenImageError(dir, "P2 2 2 0\n0 0 0 0\n"),
              HasSubstr("image.pgm:1:8: maxval: expected an integer in 1..65535, found '0'"));
}

TEST(PgmErrorTest, HeaderCutShort) {
  const TempDir dir;
  EXPECT_THAT(loadWrittenImageError(dir, "P5\n# size\n4 4\n"),
              HasSubstr("image.pgm:4:1: maxval: expected an integer in 1..65535, found the end of the file"));
  EXPECT_THAT(loadWrittenImageError(dir, "P2\n-3 4\n255\n"),
              HasSubstr("image.pgm:2:1: width: expected a positive integer, found '-3'"));
}

TEST(PgmErrorTest, TruncatedBinaryPixels) {
  EXPECT_EQ(loadImageError("truncated.pgm"),
            dataPath("truncated.pgm") +
                ": pixels: expected 16 pixels (4 x 4), found 10\n"
                "hint: the file is cut short, or the width or height in its header is wrong");
}

TEST(PgmErrorTest, TruncatedSixteenBitPixelsCountWholePixels) {
  const TempDir dir;
  EXPECT_THAT(loadWrittenImageError(dir, std::string("P5 2 2 65535\n") + std::string(7, '\xff')),
              HasSubstr("image.pgm: pixels: expected 4 pixels (2 x 2), found 3\n"));
}

TEST(PgmErrorTest, TruncatedAsciiPixels) {
  EXPECT_EQ(loadImageError("truncated_p2.pgm"),
            dataPath("truncated_p2.pgm") +
                ": pixels: expected 6 pixels (3 x 2), found 5\n"
                "hint: the file is cut short, or the width or height in its header is wrong");
}

TEST(PgmErrorTest, AsciiPixelAboveMaxval) {
  EXPECT_EQ(loadImageError("bad_value_p2.pgm"),
            dataPath("bad_value_p2.pgm") + ":6:5: pixel (1, 1): expected a value in 0..255 (maxval), found '300'");
}

TEST(PgmErrorTest, BinaryPixelAboveMaxval) {
  const TempDir dir;
  EXPECT_THAT(loadWrittenImageError(dir, "P5 2 2 100\n\x01\x02\x03\xc8"),
              HasSubstr("image.pgm: pixel (1, 1): expected a value in 0..100 (maxval), found 200"));
}

TEST(PgmErrorTest, ExtraAsciiPixelsAreRejected) {
  const TempDir dir;
  EXPECT_THAT(loadWrittenImageError(dir, "P2\n2 2\n255\n1 1\n1 1 7\n"),
              HasSubstr("image.pgm:5:5: pixels: expected 4 pixels (2 x 2), found more: '7'\n"
                        "hint: check the width and height in the header"));
}

TEST(PgmErrorTest, ImageSmallerThanOneCell) {
  EXPECT_EQ(
      loadImageError("tiny.pgm"),
      dataPath("tiny.pgm") + ": image: expected at least 2 x 2 pixels (one whole cell), found 5 x 1 (width x height)");
}

// ---------------------------------------------------------------------------------------------
// Text maps

TEST(TextMapTest, ParsesCellsAndStarts) {
  const LoadedMap map = parseTextMap(".0..#\n.##.1\n2....\n", "inline");
  EXPECT_EQ(picture(map.grid), "....#\n.##..\n.....\n");
  ASSERT_EQ(map.starts.size(), 3U);
  EXPECT_EQ(map.starts[0].id, 0);
  EXPECT_EQ(map.starts[0].cell, (Cell{0, 1}));
  EXPECT_EQ(map.starts[1].id, 1);
  EXPECT_EQ(map.starts[1].cell, (Cell{1, 4}));
  EXPECT_EQ(map.starts[2].id, 2);
  EXPECT_EQ(map.starts[2].cell, (Cell{2, 0}));
  EXPECT_EQ(map.source, "inline");
}

TEST(TextMapTest, DigitsAndLettersAreIdsSortedById) {
  const LoadedMap map = parseTextMap("Za9\n0zA\n", "inline");
  std::vector<std::pair<int, Cell>> found;
  for (const RobotStart& s : map.starts) found.emplace_back(s.id, s.cell);
  const std::vector<std::pair<int, Cell>> expected{{0, {1, 0}},  {9, {0, 2}},  {10, {0, 1}},
                                                   {35, {1, 1}}, {36, {1, 2}}, {61, {0, 0}}};
  EXPECT_EQ(found, expected);
  EXPECT_EQ(map.grid.freeCount(), 6);
}

TEST(TextMapTest, SkipsCommentsCarriageReturnsAndBlankLinesAtTheEnds) {
  const LoadedMap map = parseTextMap("\n; a comment\n..\r\n; between rows\n#.\r\n\n  \n", "inline");
  EXPECT_EQ(picture(map.grid), "..\n#.\n");
}

TEST(TextMapTest, CellsAreOneMetreFromTheOrigin) {
  const CellGrid grid = parseTextMap("...\n...\n", "inline").grid;
  const GridGeometry& g = grid.geometry();
  EXPECT_DOUBLE_EQ(g.resolution, 0.5);
  EXPECT_DOUBLE_EQ(g.origin_x, 0.0);
  EXPECT_DOUBLE_EQ(g.origin_y, 0.0);
  EXPECT_EQ(g.image_rows, 4);
  EXPECT_DOUBLE_EQ(grid.cellCentre(Cell{0, 0}).x, 0.5);
  EXPECT_DOUBLE_EQ(grid.cellCentre(Cell{0, 0}).y, 1.5);
  EXPECT_DOUBLE_EQ(grid.cellCentre(Cell{1, 2}).x, 2.5);
  EXPECT_DOUBLE_EQ(grid.cellCentre(Cell{1, 2}).y, 0.5);
}

TEST(TextMapTest, LoadsAFile) {
  const LoadedMap map = loadTextMap(dataPath("warehouse.txt"));
  EXPECT_EQ(picture(map.grid), "....#\n.##..\n.....\n");
  ASSERT_EQ(map.starts.size(), 3U);
  EXPECT_EQ(map.starts[2].cell, (Cell{2, 0}));
  EXPECT_EQ(map.source, dataPath("warehouse.txt"));
}

TEST(TextMapTest, LoadsAFileWithCrlfLineEnds) {
  const LoadedMap map = loadTextMap(dataPath("crlf.txt"));
  EXPECT_EQ(picture(map.grid), "..#\n...\n");
  ASSERT_EQ(map.starts.size(), 1U);
  EXPECT_EQ(map.starts[0].cell, (Cell{1, 0}));
}

TEST(TextMapErrorTest, MissingFileNamesThePath) {
  EXPECT_EQ(inputError([] { loadTextMap(dataPath("nowhere.txt")); }),
            dataPath("nowhere.txt") + ": file: expected an existing file, found nothing there");
}

TEST(TextMapErrorTest, MapWithoutRows) {
  const std::string rest =
      ": map: expected at least one row of cells, found none\n"
      "hint: '.' is a free cell, '#' an obstacle, a digit or letter a robot's start";
  EXPECT_EQ(inputError([] { loadTextMap(dataPath("bad_empty.txt")); }), dataPath("bad_empty.txt") + rest);
  EXPECT_EQ(inputError([] { parseTextMap("", "empty"); }), "empty" + rest);
}

TEST(TextMapErrorTest, RaggedRowNamesLineAndWidths) {
  EXPECT_EQ(inputError([] { loadTextMap(dataPath("bad_ragged.txt")); }),
            dataPath("bad_ragged.txt") +
                ":3: row: expected 5 columns like line 1, found 4\nhint: every row needs the same number of cells");
}

TEST(TextMapErrorTest, BlankLineInsideTheMap) {
  EXPECT_EQ(inputError([] { parseTextMap("; map\n..\n\n..\n", "m.txt"); }),
            "m.txt:3: row: expected 2 columns like line 2, found a blank line\n"
            "hint: blank lines may only come before or after the map");
}

TEST(TextMapErrorTest, UnknownCharacterNamesLineAndColumn) {
  EXPECT_EQ(inputError([] { loadTextMap(dataPath("bad_char.txt")); }),
            dataPath("bad_char.txt") + ":2:3: cell: expected one of . # 0-9 a-z A-Z, found '*'");
}

TEST(TextMapErrorTest, SpacesAndTabsGetAHint) {
  EXPECT_EQ(inputError([] { parseTextMap(". .\n", "m.txt"); }),
            "m.txt:1:2: cell: expected one of . # 0-9 a-z A-Z, found ' '\n"
            "hint: spaces are not cells; mark free cells '.' and obstacles '#'");
  EXPECT_THAT(inputError([] { parseTextMap("..\t\n", "m.txt"); }), HasSubstr("m.txt:1:3: cell: expected one of . # "
                                                                             "0-9 a-z A-Z, found '\\t'\nhint:"));
}

TEST(TextMapErrorTest, DuplicateStartNamesBothPlaces) {
  EXPECT_EQ(inputError([] { loadTextMap(dataPath("bad_duplicate_start.txt")); }),
            dataPath("bad_duplicate_start.txt") +
                ":3:3: robot 1: expected one start, found a second one at cell (2, 2); "
                "the first is at line 1, col 2, cell (0, 1)");
}

// ---------------------------------------------------------------------------------------------
// Saving

CellGrid sampleGrid() {
  const std::vector<std::uint8_t> blocked{0, 1, 0, 0,  //
                                          0, 0, 1, 1,  //
                                          1, 0, 0, 0};
  return CellGrid(
      3, 4, blocked,
      GridGeometry{.resolution = 0.05, .origin_x = -3.25, .origin_y = 1.5, .origin_yaw = 0.3, .image_rows = 0});
}

TEST(SaveRosMapTest, RoundTripKeepsCellsAndGeometry) {
  const TempDir dir;
  const CellGrid grid = sampleGrid();
  saveRosMap(grid, dir.path() / "saved.yaml");
  const CellGrid loaded = loadRosMap(dir.path() / "saved.yaml").grid;
  EXPECT_EQ(picture(loaded), picture(grid));
  EXPECT_EQ(loaded.rows(), 3);
  EXPECT_EQ(loaded.cols(), 4);
  EXPECT_DOUBLE_EQ(loaded.geometry().resolution, 0.05);
  EXPECT_DOUBLE_EQ(loaded.geometry().origin_x, -3.25);
  EXPECT_DOUBLE_EQ(loaded.geometry().origin_y, 1.5);
  EXPECT_DOUBLE_EQ(loaded.geometry().origin_yaw, 0.3);
  EXPECT_EQ(loaded.geometry().image_rows, 6);
}

TEST(SaveRosMapTest, WritesMapServerYamlAndBinaryPgm) {
  const TempDir dir;
  saveRosMap(sampleGrid(), dir.path() / "saved.yaml");
  EXPECT_EQ(readBytes(dir.path() / "saved.yaml"),
            "image: \"saved.pgm\"\nmode: trinary\nresolution: 0.05\norigin: [-3.25, 1.5, 0.3]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const std::string pgm = readBytes(dir.path() / "saved.pgm");
  const std::string header = "P5\n# dodge cell grid: free 254, obstacle 0\n8 6\n255\n";
  ASSERT_EQ(pgm.size(), header.size() + 8 * 6);
  EXPECT_EQ(pgm.substr(0, header.size()), header);
  const std::string first_row = pgm.substr(header.size(), 8);
  EXPECT_EQ(first_row, std::string("\xfe\xfe\x00\x00\xfe\xfe\xfe\xfe", 8));
}

TEST(SaveRosMapTest, MapWithADroppedRowKeepsItsWorldPositions) {
  const TempDir dir;
  const CellGrid original = loadRosMap(dataPath("room.yaml")).grid;  // 5 pixel rows, 4 of them used
  saveRosMap(original, dir.path() / "room.yaml");
  const CellGrid loaded = loadRosMap(dir.path() / "room.yaml").grid;
  EXPECT_EQ(picture(loaded), picture(original));
  for (CellId id = 0; id < original.size(); ++id) {
    const WorldPoint a = original.cellCentre(original.cell(id));
    const WorldPoint b = loaded.cellCentre(loaded.cell(id));
    EXPECT_NEAR(a.x, b.x, 1e-12) << "cell " << id;
    EXPECT_NEAR(a.y, b.y, 1e-12) << "cell " << id;
  }
}

TEST(SaveRosMapTest, UnwritableFolderIsReported) {
  const TempDir dir;
  const fs::path yaml = dir.path() / "no" / "such" / "folder" / "map.yaml";
  EXPECT_EQ(inputError([&] { saveRosMap(sampleGrid(), yaml); }),
            (dir.path() / "no" / "such" / "folder" / "map.pgm").string() +
                ": cannot write the file\nhint: check that its folder exists and is writable");
}

TEST(SaveRosMapTest, RefusesAPathThatWouldBeItsOwnImage) {
  const TempDir dir;
  const fs::path yaml = dir.path() / "map.pgm";
  EXPECT_THAT(inputError([&] { saveRosMap(sampleGrid(), yaml); }),
              HasSubstr("map.pgm: expected a .yaml path for the map, found a .pgm one"));
}

// ---------------------------------------------------------------------------------------------
// Robot starts

CellGrid startsGrid() { return parseTextMap("....\n.#..\n....\n", "inline").grid; }

TEST(ValidateStartsTest, AcceptsDistinctRobotsOnFreeCells) {
  EXPECT_NO_THROW(validateStarts(startsGrid(), {{0, {0, 0}}, {1, {2, 3}}, {7, {1, 0}}}, "--starts"));
  EXPECT_NO_THROW(validateStarts(startsGrid(), {}, "--starts"));
}

TEST(ValidateStartsTest, StartOnAnObstacle) {
  EXPECT_EQ(inputError([] {
              validateStarts(startsGrid(), {{0, {0, 0}}, {2, {1, 1}}}, "--starts");
            }),
            "--starts: robot 2: cell (1, 1) is an obstacle");
}

TEST(ValidateStartsTest, StartOffTheMap) {
  EXPECT_EQ(inputError([] {
              validateStarts(startsGrid(), {{0, {3, 0}}}, "--starts");
            }),
            "--starts: robot 0: cell (3, 0) is off the map, which has 3 rows and 4 columns");
  EXPECT_EQ(inputError([] {
              validateStarts(startsGrid(), {{5, {0, -1}}}, "mission.yaml");
            }),
            "mission.yaml: robot 5: cell (0, -1) is off the map, which has 3 rows and 4 columns");
}

TEST(ValidateStartsTest, SameRobotTwice) {
  EXPECT_EQ(inputError([] {
              validateStarts(startsGrid(), {{1, {0, 0}}, {1, {2, 3}}}, "--starts");
            }),
            "--starts: robot 1: listed twice, at cells (0, 0) and (2, 3)");
}

TEST(ValidateStartsTest, TwoRobotsOnOneCell) {
  EXPECT_EQ(inputError([] {
              validateStarts(startsGrid(), {{0, {0, 2}}, {4, {0, 2}}}, "--starts");
            }),
            "--starts: robot 4: cell (0, 2) is already robot 0's start");
}

TEST(ValidateStartsTest, NegativeId) {
  EXPECT_EQ(inputError([] {
              validateStarts(startsGrid(), {{-1, {0, 0}}}, "--starts");
            }),
            "--starts: robot -1: expected an id of 0 or more, found -1");
}

}  // namespace
}  // namespace dodge::map
