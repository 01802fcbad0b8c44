// `dodge-agent`: see dodge::agent::runAgent.
#include <atomic>
#include <csignal>
#include <exception>
#include <iostream>

#include "dodge/agent/daemon.hpp"
#include "dodge/core/error.hpp"

namespace {
std::atomic<int> stop_signal{0};
void requestStop(int sig) { stop_signal.store(sig); }
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  try {
    const auto options = dodge::agent::parseAgentArgs(std::vector<std::string>(argv + 1, argv + argc));
    if (!options) {
      std::cout << dodge::agent::kAgentUsage;
      return dodge::exit_status::kOk;
    }
    return dodge::agent::runAgent(*options, stop_signal, std::cerr);
  } catch (const dodge::UsageError& e) {
    std::cerr << e.what() << "\n";
    return dodge::exit_status::kUsage;
  } catch (const dodge::Error& e) {
    std::cerr << e.what() << "\n";
    return dodge::exit_status::kFailed;
  } catch (const std::exception& e) {
    std::cerr << "dodge-agent: internal error: " << e.what() << "\n";
    return dodge::exit_status::kInternal;
  }
}
