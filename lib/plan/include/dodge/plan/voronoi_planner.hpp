#pragma once
// Geodesic Voronoi partition, the simplest decentralized baseline (in the spirit of GM-VPC:
// V. Nair, K. Guruprasad, "GM-VPC: an algorithm for multi-robot coverage of known spaces using
// generalized Voronoi partition", Robotica 38, 2020). Every free cell goes to the robot with the
// smallest BFS distance ||(n, g_i)||_s; ties go to the lower robot index. Each robot can compute
// its own cell set from the starts alone, so no negotiation is needed. Subareas are connected:
// a cell's BFS predecessor toward its owner is never closer to (or tied with a lower index of)
// any other robot.

#include "dodge/plan/planner.hpp"

namespace dodge::plan {

class VoronoiPlanner final : public Planner {
 public:
  std::string_view name() const override { return "voronoi"; }
  Partition plan(const Problem& problem) const override;
};

}  // namespace dodge::plan
