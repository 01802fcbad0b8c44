#include "dodge/cli/cli.hpp"

#include <charconv>
#include <cstdio>
#include <ostream>

#include "commands.hpp"
#include "dodge/core/error.hpp"
#include "dodge/core/exit_status.hpp"

namespace dodge::cli {

namespace {

constexpr const char* kUsage =
    "dodge: decentralized multi-robot coverage path planning\n"
    "\n"
    "usage: dodge COMMAND [OPTIONS]\n"
    "\n"
    "commands:\n"
    "  plan      partition a map among robots, build STC routes, print the metrics\n"
    "  terrain   generate an outdoor-like terrain and write it as a map\n"
    "  mission   write a mission file for dodge-agent from another (robots, starts, speed)\n"
    "  train     train the DODGE policy (REINFORCE, curriculum, checkpoints)\n"
    "  security  make the fleet's DDS Security files (CA, identities, governance, permissions)\n"
    "  bench     reproduce the paper's experiments (table1, extension, ablation) for every planner\n"
    "  help      this text\n"
    "\n"
    "`dodge COMMAND --help` describes each command.\n";

}  // namespace

namespace detail {

std::string formatDuration(double seconds) {
  char buf[32];
  const long long s = static_cast<long long>(seconds);
  std::snprintf(buf, sizeof buf, "%lldh%02lldm%02llds", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace detail

std::atomic<bool>& stopRequested() {
  static std::atomic<bool> stop{false};
  return stop;
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    (args.empty() ? err : out) << kUsage;
    return args.empty() ? exit_status::kUsage : exit_status::kOk;
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "plan") return detail::planCommand(rest, out, err);
    if (command == "terrain") return detail::terrainCommand(rest, out, err);
    if (command == "mission") return detail::missionCommand(rest, out, err);
    if (command == "train") return detail::trainCommand(rest, out, err);
    if (command == "bench") return detail::benchCommand(rest, out, err);
    if (command == "security") return detail::securityCommand(rest, out, err);
    err << "dodge: unknown command '" << command << "'\n\n" << kUsage;
    return exit_status::kUsage;
  } catch (const Error& e) {
    err << "dodge " << command << ": error: " << e.what() << '\n';
    return exit_status::of(e);
  } catch (const std::exception& e) {
    err << "dodge " << command << ": internal error: " << e.what() << '\n';
    return exit_status::kInternal;
  }
}

}  // namespace dodge::cli
