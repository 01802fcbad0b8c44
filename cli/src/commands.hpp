#pragma once
// The commands behind `dodge COMMAND`: each parses its own options and returns the exit status.
// They throw dodge::Error for bad input; cli::run prints it.

#include <iosfwd>
#include <string>
#include <vector>

namespace dodge::cli::detail {

int planCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int trainCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int missionCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int benchCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int securityCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int terrainCommand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// "1h02m03s": for progress lines and ETAs.
std::string formatDuration(double seconds);

}  // namespace dodge::cli::detail
