// `dodge-monitor`: see dodge::monitor::runMonitor.
#include <atomic>
#include <csignal>
#include <exception>
#include <iostream>

#include "dodge/core/error.hpp"
#include "dodge/monitor/monitor_app.hpp"

namespace {
std::atomic<int> stop_signal{0};
void requestStop(int sig) { stop_signal.store(sig); }
}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  try {
    const auto options = dodge::monitor::parseMonitorArgs(std::vector<std::string>(argv + 1, argv + argc));
    if (!options) {
      std::cout << dodge::monitor::kMonitorUsage;
      return dodge::exit_status::kOk;
    }
    return dodge::monitor::runMonitor(*options, stop_signal, std::cout, std::cerr);
  } catch (const dodge::UsageError& e) {
    std::cerr << e.what() << "\n";
    return dodge::exit_status::kUsage;
  } catch (const dodge::Error& e) {
    std::cerr << e.what() << "\n";
    return dodge::exit_status::kFailed;
  } catch (const std::exception& e) {
    std::cerr << "dodge-monitor: internal error: " << e.what() << "\n";
    return dodge::exit_status::kInternal;
  }
}
