#pragma once
// An in-memory bus for deterministic tests of the protocol: one endpoint (a Transport) per
// robot; publish() queues the message for every other endpoint, and deliverAll() hands the
// queued messages to the attached protocols in a fixed order, optionally shuffled and with
// duplicates (seeded with dodge::Rng), as DDS may deliver them.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <variant>
#include <vector>

#include "dodge/agent/protocol.hpp"
#include "dodge/agent/robot.hpp"
#include "dodge/agent/transport.hpp"
#include "dodge/core/rng.hpp"

namespace dodge::agent {

struct BusOptions {
  std::uint64_t seed = 1;              // for reordering, duplicates, drops and delays
  bool reorder = false;                // shuffle each endpoint's batch before delivery
  double duplicate_probability = 0.0;  // each delivery is repeated with this probability
  double heartbeat_drop_probability = 0.0;  // heartbeats are best effort: each copy may be lost
  int max_delay = 0;                   // each copy waits 0..max_delay extra deliverAll calls
};

class MemoryBus {
 public:
  using Message = agent::Message;
  using Handler = std::function<void(const Message&, Clock::time_point)>;

  explicit MemoryBus(int endpoints, BusOptions options = {});
  ~MemoryBus();
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;

  int endpoints() const { return static_cast<int>(endpoints_.size()); }
  // Endpoint k's transport, to construct robot k's protocol with.
  Transport& endpoint(int k);
  // Who receives what is queued for endpoint k; an endpoint without one discards its messages.
  // A protocol gets heartbeats, choices and digests (Plan and Progress are not its business), a
  // robot everything but Plan.
  void attach(int k, Protocol& protocol);
  void attach(int k, Robot& robot);
  void attach(int k, Handler handler);

  // Delivers what is queued now (messages published meanwhile wait for the next call), endpoint
  // by endpoint in index order, each batch in publication order unless reordered. Returns the
  // number of deliveries made.
  std::size_t deliverAll(Clock::time_point now);
  // Endpoint k's process dies: nothing more is sent from or to it, and each of its messages
  // still queued for another endpoint is lost with `lose_probability` (a reliable writer that
  // dies takes unacknowledged samples with it).
  void kill(int k, double lose_probability);
  // Endpoint k's process starts again (after kill): it sends and receives again, and whoever
  // is attached to it now gets what comes next (nothing of the past: no history is replayed).
  void restart(int k);
  // Endpoint k stops taking deliveries (a stopped process) and gets what waited when resumed.
  void hold(int k, bool held);

  // Messages waiting, over all endpoints.
  std::size_t queued() const;
  // Messages published so far, over all endpoints (each counted once).
  std::size_t published() const { return published_; }

 private:
  class Endpoint;
  void post(int from, const Message& message);

  BusOptions options_;
  Rng rng_;
  std::vector<std::unique_ptr<Endpoint>> endpoints_;
  std::vector<Handler> receivers_;
  struct Queued {
    Message message;
    int from = 0;
    int wait = 0;  // deliverAll calls left before delivery
  };
  std::vector<std::vector<Queued>> queues_;
  std::vector<std::uint8_t> dead_;
  std::vector<std::uint8_t> held_;
  std::size_t published_ = 0;
};

}  // namespace dodge::agent
