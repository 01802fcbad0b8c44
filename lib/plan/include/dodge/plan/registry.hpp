#pragma once
// Planners by name, in the style of nav2's planner plugins: each planner registers its name, a
// one-line summary, the options it reads and a factory. Front ends (dodge plan, dodge bench)
// list, describe and build planners only through a registry, so adding a planner is its own file
// plus one registration (planners::registry(), lib/planners).
//
// Options are named in kebab case ("keep-overlap"); a front end decides how a user spells them
// (the command line as --NAME). A planner reads only the options it declares and takes its own
// default for any not given.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dodge/plan/planner.hpp"

namespace dodge::plan {

struct OptionSpec {
  enum class Kind { kSwitch, kText, kInteger };
  std::string name;
  Kind kind = Kind::kSwitch;
  std::string value_name;         // how help shows the value ("FILE"); empty for a switch
  std::vector<std::string> help;  // lines of help, without the option's name
  long long min = 0;              // kInteger: the accepted range
  long long max = 0;
};

// The values a user gave for options, already checked against their OptionSpec.
class OptionValues {
 public:
  void setSwitch(std::string name);
  void setText(std::string name, std::string value);
  void setInteger(std::string name, long long value);

  bool has(std::string_view name) const { return values_.find(name) != values_.end(); }
  // The value of a text or integer option given; nullopt when not given. Throws std::logic_error
  // when the option was given with the other kind (a registration error, not the user's).
  std::optional<std::string> text(std::string_view name) const;
  std::optional<long long> integer(std::string_view name) const;

 private:
  std::map<std::string, std::variant<bool, std::string, long long>, std::less<>> values_;
};

struct PlannerInfo {
  std::string name;
  std::string summary;  // one line
  std::vector<OptionSpec> options;
  // Builds the planner; throws dodge::UsageError for a bad option value and dodge::InputError
  // for a file the planner cannot load.
  std::function<std::unique_ptr<Planner>(const OptionValues&)> make;

  const OptionSpec* option(std::string_view option_name) const;
};

class PlannerRegistry {
 public:
  // Throws std::logic_error for a name registered twice, or an option declared with another
  // kind than a planner registered before declared it (front ends parse an option once).
  void add(PlannerInfo info);

  // In registration order.
  const std::vector<PlannerInfo>& planners() const { return planners_; }
  std::vector<std::string> names() const;
  const PlannerInfo* find(std::string_view name) const;
  // Throws dodge::UsageError "FIELD: expected one of voronoi, darp, ..., found 'x'", with
  // `field` where the name came from (a front end names its option).
  const PlannerInfo& at(std::string_view name, std::string_view field = "planner") const;
  std::unique_ptr<Planner> make(std::string_view name, const OptionValues& values = {}) const;

  // Every option any planner declares, first declaration of each name, in registration order.
  std::vector<OptionSpec> allOptions() const;

 private:
  std::vector<PlannerInfo> planners_;
};

// voronoi, darp, mfc, awstc: the baselines, which read no options.
void registerBaselinePlanners(PlannerRegistry& registry);

}  // namespace dodge::plan
