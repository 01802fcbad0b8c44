#pragma once
// One error hierarchy for load-time failures (maps, configs, weights, command lines).
// Messages name the place, the field, what was expected and what was found:
//   "configs/maps/yard.yaml:3:13: resolution: expected a positive number, found '-1'"
// main() catches dodge::Error once, prints what() and exits non-zero.

#include <stdexcept>
#include <string>

namespace dodge {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file, its contents or a value read from it is wrong (maps, YAML, images).
class InputError : public Error {
 public:
  using Error::Error;
};

// The user asked for something inconsistent (command-line flags, planner options).
class UsageError : public Error {
 public:
  using Error::Error;
};

// A planner could not produce a plan for a valid input (e.g. an unreachable start).
class PlanningError : public Error {
 public:
  using Error::Error;
};

}  // namespace dodge
