#pragma once
// The planners' own options on the command line: each option a planner registers
// (plan::OptionSpec) is spelled --NAME, listed in help under the planners that read it, and
// parsed with the range it declares. dodge plan and dodge bench share this.

#include <set>
#include <string>

#include "dodge/core/args.hpp"
#include "dodge/plan/registry.hpp"

namespace dodge::cli::detail {

// The flags of every registered planner option, except those a command spells itself (`own`).
struct PlannerFlags {
  std::set<std::string> valued;
  std::set<std::string> switches;
};
PlannerFlags plannerFlags(const std::set<std::string>& own = {});

// Help lines for those options, in the commands' "  --name VALUE        text" layout, each
// starting with the planners that read it ("dodge: ...").
std::string plannerOptionsHelp(const std::set<std::string>& own = {});

// "  HEAD" padded to the column where help texts start, for the first line of an entry.
std::string helpHead(const std::string& head);

// The values given for the options `planner` declares, checked against their ranges
// (UsageError "--threads: expected an integer in [1, 1024], found 'x'").
plan::OptionValues plannerOptionValues(const Args& args, const plan::PlannerInfo& planner,
                                       const std::set<std::string>& own = {});

}  // namespace dodge::cli::detail
