#include "dodge/plan/registry.hpp"

#include <stdexcept>

#include "dodge/core/error.hpp"
#include "dodge/plan/awstc_planner.hpp"
#include "dodge/plan/darp_planner.hpp"
#include "dodge/plan/mfc_planner.hpp"
#include "dodge/plan/voronoi_planner.hpp"

namespace dodge::plan {

void OptionValues::setSwitch(std::string name) { values_[std::move(name)] = true; }
void OptionValues::setText(std::string name, std::string value) { values_[std::move(name)] = std::move(value); }
void OptionValues::setInteger(std::string name, long long value) { values_[std::move(name)] = value; }

std::optional<std::string> OptionValues::text(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  if (const auto* v = std::get_if<std::string>(&it->second)) return *v;
  throw std::logic_error("option " + std::string(name) + " was not given as text");
}

std::optional<long long> OptionValues::integer(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  if (const auto* v = std::get_if<long long>(&it->second)) return *v;
  throw std::logic_error("option " + std::string(name) + " was not given as an integer");
}

const OptionSpec* PlannerInfo::option(std::string_view option_name) const {
  for (const auto& o : options) {
    if (o.name == option_name) return &o;
  }
  return nullptr;
}

void PlannerRegistry::add(PlannerInfo info) {
  if (find(info.name) != nullptr) throw std::logic_error("planner " + info.name + " registered twice");
  for (const auto& o : info.options) {
    for (const auto& known : allOptions()) {
      if (known.name == o.name && known.kind != o.kind) {
        throw std::logic_error("planner " + info.name + ": option " + o.name + " declared with another kind before");
      }
    }
  }
  planners_.push_back(std::move(info));
}

std::vector<std::string> PlannerRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& p : planners_) out.push_back(p.name);
  return out;
}

const PlannerInfo* PlannerRegistry::find(std::string_view name) const {
  for (const auto& p : planners_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

const PlannerInfo& PlannerRegistry::at(std::string_view name, std::string_view field) const {
  if (const PlannerInfo* p = find(name)) return *p;
  std::string known;
  for (const auto& p : planners_) known += (known.empty() ? "" : ", ") + p.name;
  throw UsageError(std::string(field) + ": expected one of " + known + ", found '" + std::string(name) + "'");
}

std::unique_ptr<Planner> PlannerRegistry::make(std::string_view name, const OptionValues& values) const {
  return at(name).make(values);
}

std::vector<OptionSpec> PlannerRegistry::allOptions() const {
  std::vector<OptionSpec> out;
  for (const auto& p : planners_) {
    for (const auto& o : p.options) {
      bool seen = false;
      for (const auto& k : out) seen = seen || k.name == o.name;
      if (!seen) out.push_back(o);
    }
  }
  return out;
}

namespace {

template <typename P>
PlannerInfo baseline(std::string name, std::string summary) {
  return {std::move(name), std::move(summary), {}, [](const OptionValues&) { return std::make_unique<P>(); }};
}

}  // namespace

void registerBaselinePlanners(PlannerRegistry& registry) {
  registry.add(baseline<VoronoiPlanner>("voronoi", "each free cell to the robot with the nearest start (geodesic)"));
  PlannerInfo darp{"darp", "DARP: distance-based regions balanced iteratively to equal sizes", {}, {}};
  darp.options = {{"darp-variant",
                   OptionSpec::Kind::kText,
                   "V",
                   {"dodge (default): Euclidean distances, rounds that carry on,",
                    "the goal relaxed until met; what it meets is balanced on the",
                    "way and it ends when that is as good as the map allows;",
                    "reference: the choices of the authors' Python implementation;",
                    "geodesic: this project's DARP before it used Euclidean distances"}},
                  {"darp-own",
                   OptionSpec::Kind::kSwitch,
                   "",
                   {"DARP's own assignment, without the balance pass that the", "dodge variant adds"}}};
  darp.make = [](const OptionValues& values) {
    DarpOptions options = darpVariant(values.text("darp-variant").value_or("dodge"), "darp-variant");
    if (values.has("darp-own")) options.balance = false;
    return std::make_unique<DarpPlanner>(options);
  };
  registry.add(std::move(darp));
  registry.add(baseline<MfcPlanner>("mfc", "MFC: multi-robot forest coverage, a rooted min-max tree cover"));
  registry.add(baseline<AwstcPlanner>("awstc", "AWSTC: artificially weighted spanning tree coverage"));
}

}  // namespace dodge::plan
