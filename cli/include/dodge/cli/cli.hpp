#pragma once
// The `dodge` command-line tool. Commands run in-process so tests can drive them with
// arguments and capture what they print.

#include <atomic>
#include <iosfwd>
#include <string>
#include <vector>

namespace dodge::cli {

// args excludes the program name: {"plan", "--planner", "darp"}. Returns the exit status of
// dodge/core/exit_status.hpp: 0 success; 1 bad input, a planning error or a run that failed its
// goal (e.g. incomplete coverage); 2 a bad command line; 70 an internal error.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Set by main's SIGINT/SIGTERM handler during `dodge train`, which stops cleanly (checkpoint
// written) when it turns true; the other commands are ended by those signals at once.
std::atomic<bool>& stopRequested();

}  // namespace dodge::cli
