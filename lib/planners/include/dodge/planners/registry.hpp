#pragma once
// Every planner this build knows, registered once: the baselines (plan) and the learned planner
// (policy). The front ends (dodge plan, dodge bench, the benchmarks) build planners only here.

#include "dodge/plan/registry.hpp"

namespace dodge::planners {

// Built on first use; the order is the one help texts list.
const plan::PlannerRegistry& registry();

}  // namespace dodge::planners
