#pragma once
// An SVG picture of a plan, so a person sees the partition at a glance: obstacles in dark grey,
// each robot's subarea in its own colour, cells held by more than one robot cross-hatched in
// red, routes as lines through mini-cell centres, starts as labelled dots.

#include <string>

#include "dodge/io/plan_json.hpp"

namespace dodge::io {

// Fill colour of robot k's subarea (distinct for the first 20, then golden-angle hues).
std::string robotColour(int k);

std::string planToSvg(const PlanRecord& record);

}  // namespace dodge::io
