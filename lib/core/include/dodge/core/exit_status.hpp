#pragma once
// The exit statuses of dodge, dodge-agent and dodge-monitor, in one table (the README lists it).

#include <exception>

namespace dodge::exit_status {

inline constexpr int kOk = 0;
// Bad input (a map, mission, policy or profile), a plan that cannot be made, or a run that
// missed its goal (coverage incomplete, the mission timed out).
inline constexpr int kFailed = 1;
inline constexpr int kUsage = 2;          // a bad command line
inline constexpr int kStartTimeout = 3;   // dodge-agent: not every robot of the mission was heard in time
inline constexpr int kDeclaredDead = 4;   // dodge-agent: the fleet declared this robot dead
inline constexpr int kInternal = 70;      // an unexpected exception: a bug (EX_SOFTWARE of sysexits.h)
inline constexpr int kSignalBase = 128;   // + the signal that stopped the program before it finished

// kUsage for dodge::UsageError, kFailed for any other dodge::Error, kInternal otherwise.
int of(const std::exception& e);

}  // namespace dodge::exit_status
