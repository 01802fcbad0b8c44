#include "dodge/map/map_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dodge/core/yaml_support.hpp"
#include "dodge/core/error.hpp"

namespace dodge::map {
namespace {

namespace fs = std::filesystem;

// The shared message, file and YAML helpers (dodge/core/yaml_support.hpp).

using detail::fail;
using detail::formatNumber;  // shortest round-trip text, so a saved map keeps its exact geometry
using detail::inQuotes;
using detail::KeySpec;
using detail::lowerCase;
using detail::parseInteger;
using detail::Place;
using detail::readFile;

void writeFile(const fs::path& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.close();
  if (!out) fail(Place{path.string()}, {}, "cannot write the file", "check that its folder exists and is writable");
}

// ---------------------------------------------------------------------------------------------
// PGM images (netpbm P5 binary and P2 ASCII)

struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 0;
  std::vector<std::uint16_t> pixels;  // row-major, top row first
};

class PgmReader {
 public:
  // A token of a binary file may run on through pixel bytes; messages show its start only.
  static constexpr std::size_t kMaxTokenShown = 16;

  PgmReader(std::string data, std::string file) : data_(std::move(data)), file_(std::move(file)) {}

  PgmImage read() {
    readMagic();
    PgmImage image;
    image.width = headerInteger("width", 1, std::numeric_limits<int>::max(), "a positive integer");
    image.height = headerInteger("height", 1, std::numeric_limits<int>::max(), "a positive integer");
    image.maxval = headerInteger("maxval", 1, 65535, "an integer in 1..65535");
    checkSize(image);
    if (binary_) {
      readBinaryPixels(image);
    } else {
      readAsciiPixels(image);
    }
    return image;
  }

 private:
  static bool isSpace(char ch) { return std::isspace(static_cast<unsigned char>(ch)) != 0; }

  Place placeAt(std::size_t offset) const {
    const std::string_view before = std::string_view(data_).substr(0, offset);
    const std::size_t last_newline = before.rfind('\n');
    const auto line = static_cast<int>(std::count(before.begin(), before.end(), '\n')) + 1;
    const auto col = static_cast<int>(last_newline == std::string_view::npos ? offset + 1 : offset - last_newline);
    return {file_, line, col};
  }

  void skipSpaceAndComments() {
    while (pos_ < data_.size()) {
      if (data_[pos_] == '#') {
        pos_ = std::min(data_.find('\n', pos_), data_.size());
      } else if (isSpace(data_[pos_])) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  std::string_view nextToken() {
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !isSpace(data_[pos_])) ++pos_;
    return std::string_view(data_).substr(start, pos_ - start);
  }

  void readMagic() {
    const std::string_view magic = nextToken();
    if (magic == "P5" || magic == "P2") {
      binary_ = magic == "P5";
      return;
    }
    // Nav2's map_saver can write PNG; dodge reads PGM only (no image library in its stack).
    if (data_.rfind("\x89PNG", 0) == 0) {
      fail(Place{file_, 1, 1}, "magic number", "expected 'P5' (binary PGM) or 'P2' (ASCII PGM), found a PNG image",
           "PNG is not read here: save the map as PGM (map_saver's default, or `convert map.png -colorspace Gray map.pgm`)");
    }
    fail(Place{file_, 1, 1}, "magic number",
         "expected 'P5' (binary PGM) or 'P2' (ASCII PGM), found " +
             (magic.empty() ? "an empty file" : inQuotes(magic, kMaxTokenShown)),
         "save the map as a greyscale PGM, e.g. `convert map.png -colorspace Gray map.pgm`");
  }

  int headerInteger(std::string_view field, long long min, long long max, std::string_view expected) {
    skipSpaceAndComments();
    const std::size_t start = pos_;
    const std::string_view token = nextToken();
    if (token.empty()) {
      fail(placeAt(start), field, std::string("expected ").append(expected).append(", found the end of the file"));
    }
    const std::optional<long long> value = parseInteger(token);
    if (!value || *value < min || *value > max) {
      fail(placeAt(start), field,
           std::string("expected ").append(expected).append(", found ").append(inQuotes(token, kMaxTokenShown)));
    }
    return static_cast<int>(*value);
  }

  void checkSize(const PgmImage& image) const {
    const std::string size = std::to_string(image.width) + " x " + std::to_string(image.height);
    if (image.width < 2 || image.height < 2) {
      fail(Place{file_}, "image",
           "expected at least 2 x 2 pixels (one whole cell), found " + size + " (width x height)");
    }
    if (static_cast<long long>(image.width) * image.height > std::numeric_limits<int>::max()) {
      fail(Place{file_}, "image",
           "expected at most " + std::to_string(std::numeric_limits<int>::max()) + " pixels, found " + size +
               " (width x height)");
    }
  }

  static std::string pixelCount(const PgmImage& image) {
    return std::to_string(static_cast<long long>(image.width) * image.height) + " pixels (" +
           std::to_string(image.width) + " x " + std::to_string(image.height) + ")";
  }

  [[noreturn]] void failTruncated(const PgmImage& image, std::size_t found) const {
    fail(Place{file_}, "pixels", "expected " + pixelCount(image) + ", found " + std::to_string(found),
         "the file is cut short, or the width or height in its header is wrong");
  }

  [[noreturn]] void failValue(const PgmImage& image, std::size_t index, const Place& at, std::string_view found) const {
    const Cell pixel{static_cast<int>(index / static_cast<std::size_t>(image.width)),
                     static_cast<int>(index % static_cast<std::size_t>(image.width))};
    fail(at, "pixel " + cellText(pixel),
         "expected a value in 0.." + std::to_string(image.maxval) + " (maxval), found " + std::string(found));
  }

  void readBinaryPixels(PgmImage& image) {
    // Exactly one whitespace byte ends the header; the pixels after it may look like whitespace.
    ++pos_;
    const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
    const std::size_t bytes_per_pixel = image.maxval > 255 ? 2 : 1;
    const std::size_t available = pos_ < data_.size() ? (data_.size() - pos_) / bytes_per_pixel : 0;
    image.pixels.reserve(count);
    if (available < count) failTruncated(image, available);
    for (std::size_t i = 0; i < count; ++i) {
      const auto* p = reinterpret_cast<const unsigned char*>(data_.data() + pos_ + i * bytes_per_pixel);
      const auto value = static_cast<std::uint16_t>(bytes_per_pixel == 2 ? (p[0] << 8) | p[1] : p[0]);  // big-endian
      if (value > image.maxval) failValue(image, i, Place{file_}, std::to_string(value));
      image.pixels.push_back(value);
    }
  }

  void readAsciiPixels(PgmImage& image) {
    const std::size_t count = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
    image.pixels.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
      skipSpaceAndComments();
      const std::size_t start = pos_;
      const std::string_view token = nextToken();
      if (token.empty()) failTruncated(image, i);
      const std::optional<long long> value = parseInteger(token);
      if (!value || *value < 0 || *value > image.maxval) {
        failValue(image, i, placeAt(start), inQuotes(token, kMaxTokenShown));
      }
      image.pixels.push_back(static_cast<std::uint16_t>(*value));
    }
    skipSpaceAndComments();
    // Extra numbers usually mean the header's width or height is wrong, so they are not ignored.
    if (pos_ < data_.size()) {
      const std::size_t start = pos_;
      fail(placeAt(start), "pixels",
           "expected " + pixelCount(image) + ", found more: " + inQuotes(nextToken(), kMaxTokenShown),
           "check the width and height in the header");
    }
  }

  std::string data_;
  std::string file_;
  std::size_t pos_ = 0;
  bool binary_ = false;
};

// ---------------------------------------------------------------------------------------------
// ROS map_server YAML

enum class Mode { trinary, scale, raw };

struct RosMapSpec {
  fs::path image;
  Place image_place;
  double resolution = 0.0;
  std::array<double, 3> origin{};
  bool negate = false;
  double occupied_thresh = 0.0;
  double free_thresh = 0.0;
  Mode mode = Mode::trinary;
};

constexpr std::array<KeySpec, 7> kRosKeys{{
    {"image", "a PGM file name"},
    {"resolution", "a positive number (metres per pixel)"},
    {"origin", "a list of 3 numbers [x, y, yaw]"},
    {"negate", "0, 1, true or false"},
    {"occupied_thresh", "a number in [0, 1]"},
    {"free_thresh", "a number in [0, 1]"},
    {"mode", "one of trinary, scale, raw"},
}};

// Reads the top-level map of a map_server YAML through detail::YamlMap, which rejects unknown and
// repeated keys and never inserts any.
class RosYaml {
 public:
  RosYaml(const std::string& text, const std::string& file)
      : yaml_(detail::parseYaml(text, file), kRosKeys, file, "", Place{file},
              "a map_server YAML needs image, resolution, origin, occupied_thresh and free_thresh", true) {}

  const std::vector<std::string>& ignoredKeys() const { return yaml_.ignoredKeys(); }

  RosMapSpec spec(const fs::path& yaml_dir) const {
    RosMapSpec spec;
    readImage(yaml_dir, spec);
    spec.resolution = yaml_.number("resolution");
    if (spec.resolution <= 0.0) yaml_.failValue("resolution");
    spec.origin = origin();
    spec.negate = negate();
    spec.occupied_thresh = threshold("occupied_thresh");
    spec.free_thresh = threshold("free_thresh");
    if (spec.free_thresh >= spec.occupied_thresh) {
      fail(yaml_.atKey("free_thresh"), "free_thresh",
           "expected a number below occupied_thresh (" + yaml_.value("occupied_thresh").Scalar() + "), found " +
               detail::describe(yaml_.value("free_thresh")),
           "map_server's usual values are free_thresh: 0.196 and occupied_thresh: 0.65");
    }
    spec.mode = mode();
    return spec;
  }

 private:
  double threshold(std::string_view key) const {
    const double t = yaml_.number(key);
    if (t < 0.0 || t > 1.0) yaml_.failValue(key);
    return t;
  }

  void readImage(const fs::path& yaml_dir, RosMapSpec& spec) const {
    const YAML::Node& node = yaml_.value("image");
    if (!node.IsScalar() || node.Scalar().empty()) yaml_.failValue("image");
    const fs::path image(node.Scalar());
    spec.image = image.is_absolute() ? image : yaml_dir / image;
    spec.image_place = yaml_.atKey("image");
  }

  std::array<double, 3> origin() const {
    const YAML::Node& node = yaml_.value("origin");
    detail::requireList(node, 3, yaml_.atKey("origin"), "origin", yaml_.spec("origin").expected);
    std::array<double, 3> xyz{};
    for (std::size_t i = 0; i < 3; ++i) {
      const YAML::Node& item = node[i];
      xyz[i] = detail::readNumber(item, yaml_.atNode(item), "origin[" + std::to_string(i) + "]", "a number");
    }
    return xyz;
  }

  bool negate() const {
    if (!yaml_.has("negate")) return false;
    const YAML::Node& node = yaml_.value("negate");
    const std::string text = node.IsScalar() ? lowerCase(node.Scalar()) : std::string();
    if (text == "0" || text == "false") return false;
    if (text == "1" || text == "true") return true;
    yaml_.failValue("negate");
  }

  Mode mode() const {
    if (!yaml_.has("mode")) return Mode::trinary;
    const YAML::Node& node = yaml_.value("mode");
    const std::string text = node.IsScalar() ? node.Scalar() : std::string();
    if (text == "trinary") return Mode::trinary;
    if (text == "scale") return Mode::scale;
    if (text == "raw") return Mode::raw;
    yaml_.failValue("mode");
  }

  detail::YamlMap yaml_;
};

// map_server's reading of a pixel (ROS wiki, map_server "Value Interpretation"). Unknown pixels,
// between the thresholds, block like obstacles, so only the free threshold decides.
bool pixelIsFree(std::uint16_t x, int maxval, const RosMapSpec& spec) {
  if (spec.mode == Mode::raw) return x == 0;
  const double value = 255.0 * x / maxval;
  const double p = spec.negate ? value / 255.0 : (255.0 - value) / 255.0;
  return p < spec.free_thresh;
}

std::vector<std::uint8_t> obstacleMask(const PgmImage& image, const RosMapSpec& spec) {
  std::vector<std::uint8_t> obstacle(image.pixels.size());
  std::transform(image.pixels.begin(), image.pixels.end(), obstacle.begin(), [&](std::uint16_t x) {
    return static_cast<std::uint8_t>(pixelIsFree(x, image.maxval, spec) ? 0 : 1);
  });
  return obstacle;
}

// ---------------------------------------------------------------------------------------------
// Text maps

struct TextRow {
  int line = 0;  // 1-based line in the source
  std::string_view text;
};

bool isBlank(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char ch) { return ch == ' ' || ch == '\t'; });
}

// The map's rows: comment lines dropped, a trailing '\r' cut, blank lines before and after trimmed.
std::vector<TextRow> textRows(std::string_view text) {
  std::vector<TextRow> rows;
  int line = 0;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string_view row = text.substr(start, end - start);
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    ++line;
    if (row.empty() || row.front() != ';') rows.push_back({line, row});
    start = end + 1;
  }
  while (!rows.empty() && isBlank(rows.back().text)) rows.pop_back();
  const auto first = std::find_if(rows.begin(), rows.end(), [](const TextRow& r) { return !isBlank(r.text); });
  rows.erase(rows.begin(), first);
  return rows;
}

// '0'-'9' are robots 0-9, 'a'-'z' 10-35, 'A'-'Z' 36-61; anything else is no robot (-1).
int robotId(char ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'z') return 10 + (ch - 'a');
  if (ch >= 'A' && ch <= 'Z') return 36 + (ch - 'A');
  return -1;
}

class TextMapParser {
 public:
  explicit TextMapParser(std::string_view source) : source_(source) {}

  LoadedMap parse(std::string_view text) {
    const std::vector<TextRow> rows = textRows(text);
    if (rows.empty()) {
      fail(Place{source_}, "map", "expected at least one row of cells, found none",
           "'.' is a free cell, '#' an obstacle, a digit or letter a robot's start");
    }
    for (std::size_t r = 0; r < rows.size(); ++r) parseRow(rows[r], rows.front(), static_cast<int>(r));
    const auto row_count = static_cast<int>(rows.size());
    const auto col_count = static_cast<int>(rows.front().text.size());
    // Resolution 0.5 m per mini-cell makes a cell 1 m, so cell coordinates read as metres.
    const GridGeometry geometry{
        .resolution = 0.5, .origin_x = 0.0, .origin_y = 0.0, .origin_yaw = 0.0, .image_rows = 2 * row_count};
    LoadedMap map{CellGrid(row_count, col_count, std::move(blocked_), geometry), {}, source_, {}};
    for (const auto& [id, start] : starts_) map.starts.push_back({id, start.cell});
    return map;
  }

 private:
  struct FoundStart {
    Cell cell;
    Place place;
  };

  void parseRow(const TextRow& row, const TextRow& first, int r) {
    if (isBlank(row.text)) {
      fail(Place{source_, row.line}, "row",
           "expected " + std::to_string(first.text.size()) + " columns like line " + std::to_string(first.line) +
               ", found a blank line",
           "blank lines may only come before or after the map");
    }
    for (std::size_t c = 0; c < row.text.size(); ++c) parseCell(row, Cell{r, static_cast<int>(c)});
    if (row.text.size() != first.text.size()) {
      fail(Place{source_, row.line}, "row",
           "expected " + std::to_string(first.text.size()) + " columns like line " + std::to_string(first.line) +
               ", found " + std::to_string(row.text.size()),
           "every row needs the same number of cells");
    }
  }

  void parseCell(const TextRow& row, Cell cell) {
    const char ch = row.text[static_cast<std::size_t>(cell.col)];
    const Place place{source_, row.line, cell.col + 1};
    const int id = robotId(ch);
    if (ch != '.' && ch != '#' && id < 0) {
      fail(place, "cell", "expected one of . # 0-9 a-z A-Z, found " + inQuotes(std::string_view(&ch, 1)),
           ch == ' ' || ch == '\t' ? "spaces are not cells; mark free cells '.' and obstacles '#'" : "");
    }
    blocked_.push_back(ch == '#' ? 1 : 0);
    if (id >= 0) addStart(id, cell, place);
  }

  void addStart(int id, Cell cell, const Place& place) {
    const auto [it, inserted] = starts_.emplace(id, FoundStart{cell, place});
    if (inserted) return;
    const FoundStart& first = it->second;
    fail(place, "robot " + std::to_string(id),
         "expected one start, found a second one at cell " + cellText(cell) + "; the first is at line " +
             std::to_string(first.place.line) + ", col " + std::to_string(first.place.col) + ", cell " +
             cellText(first.cell));
  }

  std::string source_;
  std::vector<std::uint8_t> blocked_;
  std::map<int, FoundStart> starts_;  // sorted by id, as LoadedMap::starts wants
};

// ---------------------------------------------------------------------------------------------
// Saving

std::string pgmBytes(const CellGrid& grid) {
  constexpr char kFree = static_cast<char>(254);
  constexpr char kObstacle = 0;
  std::string bytes = "P5\n# dodge cell grid: free 254, obstacle 0\n" + std::to_string(grid.miniCols()) + " " +
                      std::to_string(grid.miniRows()) + "\n255\n";
  for (int r = 0; r < grid.miniRows(); ++r) {
    for (int c = 0; c < grid.miniCols(); ++c) bytes += grid.blocked(grid.id(Cell{r / 2, c / 2})) ? kObstacle : kFree;
  }
  return bytes;
}

// The image holds whole cells only. When the grid came from an image with a dropped odd row, its
// lower-left corner sits higher than the original one; moving the origin there keeps every cell
// at the same world position.
std::array<double, 2> savedOrigin(const CellGrid& grid) {
  const GridGeometry& g = grid.geometry();
  const double lift = (g.image_rows - grid.miniRows()) * g.resolution;
  return {g.origin_x - std::sin(g.origin_yaw) * lift, g.origin_y + std::cos(g.origin_yaw) * lift};
}

std::string yamlQuoted(const std::string& text) {
  std::string s = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') s += '\\';
    s += ch;
  }
  return s + "\"";
}

std::string yamlText(const CellGrid& grid, const std::string& image_name) {
  const GridGeometry& g = grid.geometry();
  const std::array<double, 2> origin = savedOrigin(grid);
  return "image: " + yamlQuoted(image_name) + "\nmode: trinary\nresolution: " + formatNumber(g.resolution) +
         "\norigin: [" + formatNumber(origin[0]) + ", " + formatNumber(origin[1]) + ", " + formatNumber(g.origin_yaw) +
         "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API

LoadedMap loadMap(const std::filesystem::path& path, const Footprint& footprint) {
  const std::string ext = lowerCase(path.extension().string());
  return ext == ".yaml" || ext == ".yml" ? loadRosMap(path, footprint) : withFootprint(loadTextMap(path), footprint);
}

LoadedMap loadRosMap(const std::filesystem::path& yaml_path, const Footprint& footprint) {
  const std::string file = yaml_path.string();
  const RosYaml yaml(readFile(yaml_path, Place{file}, "file"), file);
  const RosMapSpec spec = yaml.spec(yaml_path.parent_path());
  const std::string image_file = spec.image.string();
  const PgmImage image = PgmReader(readFile(spec.image, spec.image_place, "image"), image_file).read();
  const GridGeometry geometry{.resolution = spec.resolution,
                              .origin_x = spec.origin[0],
                              .origin_y = spec.origin[1],
                              .origin_yaw = spec.origin[2],
                              .image_rows = image.height};
  MiniCellMask mask{image.height, image.width, obstacleMask(image, spec), geometry};
  if (footprint.any()) mask = applyFootprint(mask, footprint, file);
  LoadedMap out{CellGrid::fromMiniCells(mask.rows, mask.cols, mask.obstacle, mask.geometry), {}, file, {}};
  if (!yaml.ignoredKeys().empty()) {
    std::string keys;
    for (const std::string& k : yaml.ignoredKeys()) keys += (keys.empty() ? "" : ", ") + k;
    out.warnings.push_back(file + ": ignored keys that map_server does not read: " + keys);
  }
  return out;
}

LoadedMap loadTextMap(const std::filesystem::path& path) {
  const std::string file = path.string();
  return parseTextMap(readFile(path, Place{file}, "file"), file);
}

LoadedMap parseTextMap(std::string_view text, std::string_view source) { return TextMapParser(source).parse(text); }

LoadedMap withFootprint(const LoadedMap& map, const Footprint& footprint) {
  if (!footprint.any()) return map;
  const MiniCellMask mask = applyFootprint(miniCellsOf(map.grid), footprint, map.source);
  LoadedMap out{CellGrid::fromMiniCells(mask.rows, mask.cols, mask.obstacle, mask.geometry), {}, map.source, map.warnings};
  for (const RobotStart& s : map.starts) {
    const WorldPoint p = map.grid.cellCentre(s.cell);
    const Cell c = out.grid.cellAt(p);
    if (!out.grid.inside(c) || out.grid.blocked(out.grid.id(c))) {
      std::ostringstream pose;
      pose << "[" << p.x << ", " << p.y << "]";
      fail(Place{map.source}, "start", "robot " + std::to_string(s.id) + " at pose " + pose.str() + ": expected a free cell with the robot's footprint, found " +
           (out.grid.inside(c) ? "cell " + cellText(c) + " blocked" : std::string("no cell")),
           "a smaller robot radius or tool width, or another start");
    }
    out.starts.push_back({s.id, c});
  }
  return out;
}

void saveRosMap(const CellGrid& grid, const std::filesystem::path& yaml_path) {
  if (grid.size() == 0) throw std::invalid_argument("saveRosMap: the grid has no cells");
  fs::path pgm_path = yaml_path;
  pgm_path.replace_extension(".pgm");
  if (pgm_path == yaml_path) {
    fail(Place{yaml_path.string()}, {}, "expected a .yaml path for the map, found a .pgm one",
         "the image is written beside the YAML with the extension .pgm");
  }
  writeFile(pgm_path, pgmBytes(grid));
  writeFile(yaml_path, yamlText(grid, pgm_path.filename().string()));
}

void validateStarts(const CellGrid& grid, const std::vector<RobotStart>& starts, std::string_view source) {
  std::map<int, Cell> cell_of_robot;
  std::map<CellId, int> robot_on_cell;
  for (const RobotStart& start : starts) {
    const std::string robot = "robot " + std::to_string(start.id);
    const Place at{std::string(source)};
    if (start.id < 0) fail(at, robot, "expected an id of 0 or more, found " + std::to_string(start.id));
    if (const auto it = cell_of_robot.find(start.id); it != cell_of_robot.end()) {
      fail(at, robot, "listed twice, at cells " + cellText(it->second) + " and " + cellText(start.cell));
    }
    if (!grid.inside(start.cell)) {
      fail(at, robot,
           "cell " + cellText(start.cell) + " is off the map, which has " + std::to_string(grid.rows()) + " rows and " +
               std::to_string(grid.cols()) + " columns");
    }
    const CellId id = grid.id(start.cell);
    if (grid.blocked(id)) fail(at, robot, "cell " + cellText(start.cell) + " is an obstacle");
    if (const auto it = robot_on_cell.find(id); it != robot_on_cell.end()) {
      fail(at, robot, "cell " + cellText(start.cell) + " is already robot " + std::to_string(it->second) + "'s start");
    }
    cell_of_robot.emplace(start.id, start.cell);
    robot_on_cell.emplace(id, start.id);
  }
}

std::string formatTextMap(const CellGrid& grid, const std::vector<RobotStart>& starts) {
  std::string text;
  text.reserve(static_cast<std::size_t>(grid.rows()) * static_cast<std::size_t>(grid.cols() + 1));
  for (CellId id = 0; id < grid.size(); ++id) {
    text += grid.blocked(id) ? '#' : '.';
    if ((id + 1) % grid.cols() == 0) text += '\n';
  }
  constexpr std::string_view kSymbols = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  for (const RobotStart& s : starts) {
    if (s.id < 0 || s.id >= static_cast<int>(kSymbols.size())) {
      throw UsageError("text map: robot " + std::to_string(s.id) + ": expected an id in [0, 61] to mark it, found " +
                       std::to_string(s.id));
    }
    if (!grid.inside(s.cell) || grid.blocked(grid.id(s.cell))) {
      throw UsageError("text map: robot " + std::to_string(s.id) + ": start is not a free cell of the grid");
    }
    text[static_cast<std::size_t>(s.cell.row) * static_cast<std::size_t>(grid.cols() + 1) + static_cast<std::size_t>(s.cell.col)] =
        kSymbols[static_cast<std::size_t>(s.id)];
  }
  return text;
}

}  // namespace dodge::map
