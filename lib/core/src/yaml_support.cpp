#include "dodge/core/yaml_support.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "dodge/core/error.hpp"

namespace dodge::detail {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Messages

std::string toString(const Place& at) {
  std::string s = at.file;
  if (at.line > 0) s += ':' + std::to_string(at.line);
  if (at.line > 0 && at.col > 0) s += ':' + std::to_string(at.col);
  return s;
}

void fail(const Place& at, std::string_view field, std::string_view what, std::string_view hint) {
  std::string message = toString(at) + ": ";
  if (!field.empty()) message.append(field).append(": ");
  message.append(what);
  if (!hint.empty()) message.append("\nhint: ").append(hint);
  throw InputError(message);
}

std::string inQuotes(std::string_view text, std::size_t max_shown) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s = "'";
  for (const char ch : text.substr(0, max_shown)) {
    const auto byte = static_cast<unsigned char>(ch);
    if (ch == '\t') {
      s += "\\t";
    } else if (byte < 0x20 || byte >= 0x7f) {
      s.append("\\x").append(1, kHex[byte >> 4]).append(1, kHex[byte & 0xf]);
    } else {
      s += ch;
    }
  }
  if (text.size() > max_shown) s += "...";
  return s + "'";
}

std::string lowerCase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return text;
}

std::optional<long long> parseInteger(std::string_view text) {
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<std::uint64_t> parseUnsigned(std::string_view text) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<double> parseNumber(std::string_view text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string formatNumber(double value) {
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), end);
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closestNameHint(std::string_view name, std::span<const std::string_view> names) {
  constexpr std::size_t kMaxTypos = 3;
  std::string_view best;
  std::size_t best_distance = kMaxTypos + 1;
  for (const std::string_view candidate : names) {
    const std::size_t d = editDistance(name, candidate);
    if (d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best_distance > kMaxTypos ? std::string() : "did you mean '" + std::string(best) + "'?";
}

// ---------------------------------------------------------------------------------------------
// Files

void requireFile(const fs::path& path, const Place& at, std::string_view field) {
  const std::string where = at.file == path.string() ? "there" : "at " + inQuotes(path.string());
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) fail(at, field, "expected an existing file, found nothing " + where);
  if (fs::is_directory(status)) fail(at, field, "expected a file, found a directory " + where);
  if (!std::ifstream(path, std::ios::binary)) {
    fail(at, field, "expected a readable file, found one that cannot be opened " + where);
  }
}

std::string readFile(const fs::path& path, const Place& at, std::string_view field) {
  requireFile(path, at, field);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream contents;
  contents << in.rdbuf();
  return std::move(contents).str();
}

// ---------------------------------------------------------------------------------------------
// YAML values

Place placeOf(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return Place{file};
  return Place{file, mark.line + 1, mark.column + 1};  // yaml-cpp marks are 0-based
}

std::string describe(const YAML::Node& node) {
  if (node.IsNull()) return "an empty value";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return inQuotes(node.Scalar());
}

YAML::Node parseYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail(placeOf(file, e.mark), "YAML", "expected well-formed YAML, found a syntax error (" + e.msg + ")");
  }
}

namespace {

[[noreturn]] void failNode(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected) {
  fail(at, field, "expected " + std::string(expected) + ", found " + describe(node));
}

}  // namespace

double readNumber(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected) {
  const std::optional<double> parsed = node.IsScalar() ? parseNumber(node.Scalar()) : std::nullopt;
  if (!parsed) failNode(node, at, field, expected);
  return *parsed;
}

long long readInteger(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected,
                      long long min, long long max) {
  const std::optional<long long> parsed = node.IsScalar() ? parseInteger(node.Scalar()) : std::nullopt;
  if (!parsed || *parsed < min || *parsed > max) failNode(node, at, field, expected);
  return *parsed;
}

std::uint64_t readUnsigned(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected) {
  const std::optional<std::uint64_t> parsed = node.IsScalar() ? parseUnsigned(node.Scalar()) : std::nullopt;
  if (!parsed) failNode(node, at, field, expected);
  return *parsed;
}

bool readBool(const YAML::Node& node, const Place& at, std::string_view field, std::string_view expected) {
  const std::string text = node.IsScalar() ? lowerCase(node.Scalar()) : std::string();
  if (text == "true") return true;
  if (text == "false") return false;
  failNode(node, at, field, expected);
}

void requireList(const YAML::Node& node, std::size_t count, const Place& at, std::string_view field,
                 std::string_view expected) {
  if (!node.IsSequence()) failNode(node, at, field, expected);
  if (node.size() != count) {
    const std::string found = std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
    fail(at, field, "expected " + std::string(expected) + ", found " + found);
  }
}

// ---------------------------------------------------------------------------------------------
// YamlMap

YamlMap::YamlMap(const YAML::Node& node, std::span<const KeySpec> keys, std::string file, std::string path, Place at,
                 std::string missing_hint, bool ignore_unknown)
    : keys_(keys),
      file_(std::move(file)),
      path_(std::move(path)),
      at_(std::move(at)),
      missing_hint_(std::move(missing_hint)) {
  const std::string what = path_.empty() ? "top level" : path_;
  if (!node.IsMap()) {
    const std::string found = node.IsNull() && path_.empty() ? "an empty document" : describe(node);
    fail(node.IsNull() ? at_ : atNode(node), what, "expected a map with keys " + knownKeys() + ", found " + found);
  }
  std::vector<std::string_view> names;
  for (const KeySpec& k : keys_) names.push_back(k.name);
  const std::string key_field = path_.empty() ? "key" : "key in " + path_;
  for (const auto& kv : node) {
    const YAML::Node key = kv.first;
    if (!key.IsScalar()) fail(atNode(key), key_field, "expected one of " + knownKeys() + ", found " + describe(key));
    const std::string& name = key.Scalar();
    if (std::find(names.begin(), names.end(), name) == names.end() && ignore_unknown) {
      ignored_.push_back(name + " (line " + std::to_string(atNode(key).line) + ")");
      ignored_names_.push_back(name);
      ignored_lines_.push_back(static_cast<std::size_t>(atNode(key).line));
      continue;
    }
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      fail(atNode(key), key_field, "expected one of " + knownKeys() + ", found " + inQuotes(name),
           closestNameHint(name, names));
    }
    const auto [it, inserted] = entries_.emplace(name, Entry{key, kv.second});
    if (!inserted) {
      fail(atNode(key), field(name),
           "expected the key once, found it again (first on line " + std::to_string(atNode(it->second.key).line) + ")");
    }
  }
}

std::string YamlMap::field(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string YamlMap::knownKeys() const {
  std::string list;
  for (const KeySpec& key : keys_) list.append(list.empty() ? "" : ", ").append(key.name);
  return list;
}

const KeySpec& YamlMap::spec(std::string_view key) const {
  const auto it = std::find_if(keys_.begin(), keys_.end(), [&](const KeySpec& k) { return k.name == key; });
  if (it == keys_.end()) throw std::logic_error("YamlMap: '" + std::string(key) + "' is not a declared key");
  return *it;
}

bool YamlMap::has(std::string_view key) const { return entries_.find(key) != entries_.end(); }

const YAML::Node& YamlMap::value(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    // A missing key has no mark of its own; its parent's place stands in. An ignored key that is
    // a near miss of it is most likely a typo of it.
    std::string hint = missing_hint_;
    for (std::size_t k = 0; k < ignored_names_.size(); ++k) {
      const std::string_view name(key);
      if (!closestNameHint(ignored_names_[k], std::span<const std::string_view>(&name, 1)).empty()) {
        hint = "line " + std::to_string(ignored_lines_[k]) + " has '" + ignored_names_[k] + "', ignored as unknown: did you mean '" +
               std::string(key) + "'?";
        break;
      }
    }
    fail(at_, field(key), "expected " + std::string(spec(key).expected) + ", found no '" + std::string(key) + "' key", hint);
  }
  return it->second.value;
}

Place YamlMap::keyPlace(std::string_view key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? at_ : atNode(it->second.key);
}

Place YamlMap::atKey(std::string_view key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) return at_;
  return atNode(it->second.value.IsNull() ? it->second.key : it->second.value);
}

void YamlMap::failValue(std::string_view key) const {
  failNode(value(key), atKey(key), field(key), spec(key).expected);
}

double YamlMap::number(std::string_view key) const {
  return readNumber(value(key), atKey(key), field(key), spec(key).expected);
}

long long YamlMap::integer(std::string_view key, long long min, long long max) const {
  return readInteger(value(key), atKey(key), field(key), spec(key).expected, min, max);
}

std::uint64_t YamlMap::unsignedInteger(std::string_view key) const {
  return readUnsigned(value(key), atKey(key), field(key), spec(key).expected);
}

bool YamlMap::boolean(std::string_view key) const {
  return readBool(value(key), atKey(key), field(key), spec(key).expected);
}

}  // namespace dodge::detail
