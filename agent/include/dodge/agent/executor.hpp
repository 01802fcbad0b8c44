#pragma once
// The execution stage: once planning has ended, a robot covers its subarea along its Spanning
// Tree Coverage route (Gabriely and Rimon, 2001; route/stc.hpp). Driving is simulated at the
// mission's execution.speed_cells_per_s: the robot is on route[0] when it starts and reaches
// route[k] k / speed seconds later. It publishes its Plan once and a Progress whenever it has
// moved, through the same Transport as the protocol. No DDS, no threads: the daemon calls
// tick() with the time.

#include <cstdint>
#include <vector>

#include "dodge/agent/messages.hpp"
#include "dodge/agent/protocol.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/route/stc.hpp"

namespace dodge::agent {

class Executor {
 public:
  // Drives `route`, the STC route through `subarea` (ascending: this robot's cells of the final
  // replica) as the fleet's ledger built it (replan.hpp), from its start cell in the mission or
  // where it stood when re-planning began. `mission` must outlive the executor.
  Executor(const config::Mission& mission, std::uint64_t mission_hash, std::uint32_t epoch, int robot_id,
           std::vector<map::CellId> subarea, route::Route route, std::uint64_t replica_digest);

  const Plan& plan() const { return plan_; }
  const route::Route& route() const { return route_; }

  // Starts driving at `now`: publishes the Plan and the first Progress (route[0] covered).
  void start(Transport& transport, Clock::time_point now);
  // Moves along the route as far as the time allows and publishes a Progress when it moved.
  void tick(Transport& transport, Clock::time_point now);

  // Stops driving (re-planning) and goes on from where it stopped.
  void pause(Clock::time_point now);
  void resume(Clock::time_point now);
  bool paused() const { return paused_; }

  bool started() const { return started_; }
  bool finished() const { return started_ && covered_ == plan_.route.size(); }
  // Route mini-cells driven so far (0 before start()).
  std::uint32_t covered() const { return static_cast<std::uint32_t>(covered_); }

 private:
  void publishProgress(Transport& transport);

  const config::Mission* mission_;
  route::Route route_;
  Plan plan_;
  bool started_ = false;
  Clock::time_point started_at_{};  // moved on by the time spent paused
  bool paused_ = false;
  Clock::time_point paused_at_{};
  std::size_t covered_ = 0;
};

}  // namespace dodge::agent
