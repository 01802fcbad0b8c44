#pragma once
// A small option parser for the command-line tools (dodge, dodge-agent, dodge-monitor): `--name value` and `--flag`, each option known in advance, so a typo
// is an error that names it instead of being silently ignored.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace dodge {

class Args {
 public:
  // valued: options that take a value; flags: options that do not.
  Args(std::string command, const std::vector<std::string>& args, const std::set<std::string>& valued,
       const std::set<std::string>& flags);

  bool has(const std::string& name) const { return values_.count(name) > 0 || flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::string valueOr(const std::string& name, const std::string& fallback) const;
  // Throws UsageError "--robots: expected an integer in [lo, hi], found 'x'".
  long long integer(const std::string& name, long long lo, long long hi, long long fallback) const;
  // Throws UsageError "--lr: expected a number in [lo, hi], found 'x'".
  double number(const std::string& name, double lo, double hi, double fallback) const;
  // Throws UsageError "--speed: expected a positive number, found 'x'".
  double positive(const std::string& name, double fallback) const;

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace dodge
