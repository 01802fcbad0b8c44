#include "dodge/core/args.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "dodge/core/error.hpp"

namespace dodge {

Args::Args(std::string command, const std::vector<std::string>& args, const std::set<std::string>& valued,
           const std::set<std::string>& flags)
    : command_(std::move(command)) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (valued.count(a) > 0) {
      if (i + 1 >= args.size()) throw UsageError(command_ + ": " + a + ": expected a value, found the end of the line");
      if (values_.count(a) > 0) throw UsageError(command_ + ": " + a + ": given twice");
      values_[a] = args[++i];
    } else if (flags.count(a) > 0) {
      flags_.insert(a);
    } else {
      throw UsageError(command_ + ": unknown option '" + a + "'\nhint: " + command_ + " --help lists the options");
    }
  }
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::valueOr(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

long long Args::integer(const std::string& name, long long lo, long long hi, long long fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  long long out = 0;
  const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (v->empty() || ec != std::errc{} || ptr != v->data() + v->size() || out < lo || out > hi) {
    throw UsageError(command_ + ": " + name + ": expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], found '" + *v + "'");
  }
  return out;
}

namespace {

bool parseDouble(const std::string& text, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

double Args::number(const std::string& name, double lo, double hi, double fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  double x = 0;
  if (parseDouble(*v, x) && x >= lo && x <= hi) return x;
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  throw UsageError(command_ + ": " + name + ": expected a number in " + range.str() + ", found '" + *v + "'");
}

double Args::positive(const std::string& name, double fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  double x = 0;
  if (parseDouble(*v, x) && x > 0.0 && std::isfinite(x)) return x;
  throw UsageError(command_ + ": " + name + ": expected a positive number, found '" + *v + "'");
}

}  // namespace dodge
