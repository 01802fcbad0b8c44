#pragma once
// `dodge-monitor`: watches a fleet over DDS. It subscribes to what the robots publish, keeps a
// FleetView of it, shows it live (a full-screen terminal view, or a status line a second for
// logs), publishes the fleet's CoverageState, and when the mission ends writes report.json and
// report.svg. It exits 0 only when every free mini-cell was covered and every robot finished.

#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "dodge/core/exit_status.hpp"

namespace dodge::monitor {

// Exit statuses: dodge/core/exit_status.hpp (0 complete; 1 bad input, a timeout, or the fleet
// fell silent before coverage was complete; 2 usage; 70 internal).

enum class ViewMode { automatic, tty, plain, none };

struct MonitorOptions {
  std::filesystem::path mission;
  int domain = 0;
  std::optional<std::filesystem::path> dds_profile;
  std::filesystem::path out_dir = "out";
  int timeout_s = 600;
  ViewMode view = ViewMode::automatic;
  std::optional<std::string> http;  // --http PORT or ADDR:PORT: serve the browser view there
};

extern const char* const kMonitorUsage;

// Parses the command line (without the program name); nullopt for --help. Throws
// dodge::UsageError naming the option.
std::optional<MonitorOptions> parseMonitorArgs(const std::vector<std::string>& args);

// Runs until the mission ends, the timeout passes or `stop_signal` becomes non-zero (then it
// writes the report and returns 128 + the signal). Frames go to `screen`, log lines to `log`.
int runMonitor(const MonitorOptions& options, const std::atomic<int>& stop_signal, std::ostream& screen,
               std::ostream& log);

}  // namespace dodge::monitor
