#include "dodge/agent/executor.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dodge::agent {

Executor::Executor(const config::Mission& mission, std::uint64_t mission_hash, std::uint32_t epoch, int robot_id,
                   std::vector<map::CellId> subarea, route::Route route, std::uint64_t replica_digest)
    : mission_(&mission), route_(std::move(route)) {
  plan_.mission_hash = mission_hash;
  plan_.epoch = epoch;
  plan_.robot_id = static_cast<std::uint32_t>(robot_id);
  plan_.subarea_cells.assign(subarea.begin(), subarea.end());
  plan_.route.reserve(route_.waypoints.size());
  for (const auto& m : route_.waypoints) plan_.route.push_back(MiniCell{m.row, m.col});
  plan_.replica_digest = replica_digest;
}

void Executor::start(Transport& transport, Clock::time_point now) {
  if (started_) return;
  started_ = true;
  started_at_ = now;
  covered_ = 1;
  transport.publish(plan_);
  publishProgress(transport);
}

void Executor::pause(Clock::time_point now) {
  if (paused_) return;
  paused_ = true;
  paused_at_ = now;
}

void Executor::resume(Clock::time_point now) {
  if (!paused_) return;
  paused_ = false;
  started_at_ += now - paused_at_;
}

void Executor::tick(Transport& transport, Clock::time_point now) {
  if (!started_ || paused_ || finished()) return;
  const double seconds = std::chrono::duration<double>(now - started_at_).count();
  const double steps = std::floor(std::max(0.0, seconds) * mission_->execution.speed_cells_per_s);
  const std::size_t reached = std::min(plan_.route.size(), 1 + static_cast<std::size_t>(std::min(steps, 1e15)));
  if (reached <= covered_) return;
  covered_ = reached;
  publishProgress(transport);
}

void Executor::publishProgress(Transport& transport) {
  Progress progress;
  progress.mission_hash = plan_.mission_hash;
  progress.epoch = plan_.epoch;
  progress.robot_id = plan_.robot_id;
  progress.mini_cells_covered = static_cast<std::uint32_t>(covered_);
  progress.current = plan_.route[covered_ - 1];
  transport.publish(progress);
}

}  // namespace dodge::agent
