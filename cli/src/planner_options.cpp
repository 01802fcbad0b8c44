#include "planner_options.hpp"

#include "dodge/planners/registry.hpp"

namespace dodge::cli::detail {
namespace {

using Kind = plan::OptionSpec::Kind;

constexpr std::size_t kTextColumn = 24;  // where the commands' help texts start

std::string flagOf(const plan::OptionSpec& o) { return "--" + o.name; }

// "dodge" or "dodge, other": the planners that read option `name`.
std::string readers(const std::string& name) {
  std::string out;
  for (const auto& p : planners::registry().planners()) {
    if (p.option(name) != nullptr) out += (out.empty() ? "" : ", ") + p.name;
  }
  return out;
}

}  // namespace

PlannerFlags plannerFlags(const std::set<std::string>& own) {
  PlannerFlags flags;
  for (const auto& o : planners::registry().allOptions()) {
    if (own.count(o.name) > 0) continue;
    (o.kind == Kind::kSwitch ? flags.switches : flags.valued).insert(flagOf(o));
  }
  return flags;
}

std::string helpHead(const std::string& head) {
  std::string out = "  " + head;
  out.append(out.size() < kTextColumn ? kTextColumn - out.size() : 1, ' ');
  return out;
}

std::string plannerOptionsHelp(const std::set<std::string>& own) {
  std::string out;
  for (const auto& o : planners::registry().allOptions()) {
    if (own.count(o.name) > 0) continue;
    const std::string head = helpHead(flagOf(o) + (o.value_name.empty() ? "" : " " + o.value_name));
    for (std::size_t i = 0; i < o.help.size(); ++i) {
      out += (i == 0 ? head + readers(o.name) + ": " : std::string(kTextColumn, ' ')) + o.help[i] + "\n";
    }
  }
  return out;
}

plan::OptionValues plannerOptionValues(const Args& args, const plan::PlannerInfo& planner, const std::set<std::string>& own) {
  plan::OptionValues values;
  for (const auto& o : planner.options) {
    const std::string flag = flagOf(o);
    if (own.count(o.name) > 0 || !args.has(flag)) continue;
    switch (o.kind) {
      case Kind::kSwitch: values.setSwitch(o.name); break;
      case Kind::kText: values.setText(o.name, *args.value(flag)); break;
      case Kind::kInteger: values.setInteger(o.name, args.integer(flag, o.min, o.max, o.min)); break;
    }
  }
  return values;
}

}  // namespace dodge::cli::detail
