#pragma once
// For dodge's own file readers (ROS maps, missions), not a public API: what they share so that
// every bad input is reported in one form, "file:line:col: field: expected ..., found ..."
// with an optional "hint:" line (STYLE.md, errors). The yaml-cpp traps are handled here once: marks are 0-based,
// parser errors carry no file name, a missing key has no mark (its parent's place is used),
// non-const operator[] inserts keys (values are only read through YamlMap), and unknown keys are
// silently ignored unless rejected (YamlMap rejects them, with a did-you-mean hint).

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace dodge::detail {

// ---------------------------------------------------------------------------------------------
// Messages

// Where a message points; line and col are 1-based, 0 when not known.
struct Place {
  std::string file;
  int line = 0;
  int col = 0;
};

// "file", "file:line" or "file:line:col".
std::string toString(const Place& at);

// Throws dodge::InputError "place: field: what" plus "\nhint: ..." when a hint is given.
[[noreturn]] void fail(const Place& at, std::string_view field, std::string_view what, std::string_view hint = {});

// Quotes text for a message; bytes a terminal would not show are escaped, text past max_shown is cut.
std::string inQuotes(std::string_view text, std::size_t max_shown = std::string_view::npos);
std::string lowerCase(std::string text);

// Whole-text parses (no sign for unsigned, no spaces, finite numbers only); nullopt otherwise.
std::optional<long long> parseInteger(std::string_view text);
std::optional<std::uint64_t> parseUnsigned(std::string_view text);
std::optional<double> parseNumber(std::string_view text);
// Shortest text that reads back as the same double.
std::string formatNumber(double value);

std::size_t editDistance(std::string_view a, std::string_view b);
// "did you mean 'x'?" for the name in `names` closest to `name` within 3 edits; empty when none is.
std::string closestNameHint(std::string_view name, std::span<const std::string_view> names);

// ---------------------------------------------------------------------------------------------
// Files

// Fails at `at`, naming `field`, unless `path` is an existing, readable file.
void requireFile(const std::filesystem::path& path, const Place& at, std::string_view field);
// The whole file, bytes as they are; fails like requireFile.
std::string readFile(const std::filesystem::path& path, const Place& at, std::string_view field);

// ---------------------------------------------------------------------------------------------
// YAML

// A yaml-cpp mark as a 1-based place in `file`; just the file when the mark is null.
Place placeOf(const std::string& file, const YAML::Mark& mark);
// A node as a message shows what was found: 'text', a list, a map, an empty value.
std::string describe(const YAML::Node& node);
// The first document of `text`; a syntax error fails at its line and column in `file`.
YAML::Node parseYaml(const std::string& text, const std::string& file);

// Each value read from a node checks itself and fails as "at: field: expected <expected>, found ...".
double readNumber(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected);
long long readInteger(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected,
                      long long min, long long max);
std::uint64_t readUnsigned(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected);
// true/false in any case.
bool readBool(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected);
// Fails unless `node` is a list of `count` items ("found a map", "found 2 items").
void requireList(const YAML::Node& node, std::size_t count, const Place& at, std::string_view field,
                 std::string_view expected);

struct KeySpec {
  std::string_view name;
  std::string_view expected;  // the "expected ..." part of a message about its value
};

// One YAML map checked against the keys it may hold: anything but a map, an unknown key (with a
// did-you-mean hint) and a key given twice (naming the first line) fail when it is built. Values
// are read from the entries collected then, never through operator[], so nothing is inserted and
// a missing key is told apart from an empty one.
class YamlMap {
 public:
  // `path` names the map in messages: "" for the whole document ("top level"), else e.g. "map" or
  // "robots[2].start", so its keys read "map.file". `at` is where the map as a whole is reported
  // (a missing key, an empty value): the file for the document, the parent's key otherwise.
  // `missing_hint` is the hint line under a missing key's message. `keys` must outlive the YamlMap.
  // With `ignore_unknown`, unknown keys are kept aside (ignoredKeys) instead of failing: files
  // of other tools (a navigation stack's map YAML) may carry keys we do not read.
  YamlMap(const YAML::Node& node, std::span<const KeySpec> keys, std::string file, std::string path, Place at,
          std::string missing_hint = {}, bool ignore_unknown = false);

  // The unknown keys met with ignore_unknown, as "name (line N)", in file order.
  const std::vector<std::string>& ignoredKeys() const { return ignored_; }

  const std::string& file() const { return file_; }
  const Place& place() const { return at_; }
  // The dotted name of a key in messages: "map.terrain.rows".
  std::string field(std::string_view key) const;
  // The keys this map may hold, comma separated, in declaration order.
  std::string knownKeys() const;
  const KeySpec& spec(std::string_view key) const;

  bool has(std::string_view key) const;
  // The value of a key; a missing one fails at place(), with the missing-key hint.
  const YAML::Node& value(std::string_view key) const;
  // Where the key itself is.
  Place keyPlace(std::string_view key) const;
  // Where a key's value is; for an empty value, whose mark points past the key (often at the next
  // line), the key.
  Place atKey(std::string_view key) const;
  Place atNode(const YAML::Node& node) const { return placeOf(file_, node.Mark()); }

  // "expected <spec's expected>, found <what the value is>", at the value.
  [[noreturn]] void failValue(std::string_view key) const;

  // Typed values checked against spec(key).expected; a missing key fails like value().
  double number(std::string_view key) const;
  long long integer(std::string_view key, long long min, long long max) const;
  std::uint64_t unsignedInteger(std::string_view key) const;
  bool boolean(std::string_view key) const;

 private:
  struct Entry {
    YAML::Node key;
    YAML::Node value;
  };

  std::span<const KeySpec> keys_;
  std::string file_;
  std::string path_;
  Place at_;
  std::string missing_hint_;
  std::map<std::string, Entry, std::less<>> entries_;
  std::vector<std::string> ignored_;
  std::vector<std::string> ignored_names_;  // the same keys, bare
  std::vector<std::size_t> ignored_lines_;
};

}  // namespace dodge::detail
