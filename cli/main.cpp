// `dodge`: see dodge::cli::run for the commands.
#include <csignal>
#include <iostream>

#include "dodge/cli/cli.hpp"

namespace {
void requestStop(int) { dodge::cli::stopRequested().store(true); }
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  // Only training stops at a checkpoint boundary; every other command keeps the default action,
  // so Ctrl-C or SIGTERM ends a long plan or bench at once.
  if (!args.empty() && args.front() == "train") {
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);
  }
  return dodge::cli::run(args, std::cout, std::cerr);
}
