#pragma once
// `dodge-agent`: one robot's daemon. It reads the mission file every robot shares, joins the
// fleet over DDS (DdsNode), plans its subarea with the others (Robot: the protocol, then the
// executor), writes its route in world coordinates, drives it in simulation publishing
// progress, and stays until the fleet has settled. Everything runs on one thread; DDS threads
// only queue received samples.

#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "dodge/core/exit_status.hpp"

namespace dodge::agent {

// Exit statuses: dodge/core/exit_status.hpp (also in --help).

struct AgentOptions {
  std::filesystem::path mission;
  int id = -1;
  int domain = 0;
  std::optional<std::filesystem::path> dds_profile;
  std::filesystem::path out_dir = "out";
  int threads = 1;  // per policy decision; more only helps a daemon alone on a multi-core computer
  std::string frame_id = "map";  // frame of the published route path's poses
};

extern const char* const kAgentUsage;

// Parses the command line (without the program name). Returns nullopt for --help. Throws
// dodge::UsageError naming the option.
std::optional<AgentOptions> parseAgentArgs(const std::vector<std::string>& args);

// Runs the robot until the fleet has settled, the start-up timeout passes, or `stop_signal`
// becomes non-zero (then it announces that it leaves and returns exit_status::kSignalBase + signal).
// Log lines go to `log`. Throws dodge::Error for bad input (caught by main).
int runAgent(const AgentOptions& options, const std::atomic<int>& stop_signal, std::ostream& log);

}  // namespace dodge::agent
