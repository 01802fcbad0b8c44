#include "dodge/planners/registry.hpp"

#include "dodge/policy/dodge_planner.hpp"

namespace dodge::planners {

const plan::PlannerRegistry& registry() {
  static const plan::PlannerRegistry instance = [] {
    plan::PlannerRegistry r;
    plan::registerBaselinePlanners(r);
    policy::registerDodgePlanner(r);
    return r;
  }();
  return instance;
}

}  // namespace dodge::planners
