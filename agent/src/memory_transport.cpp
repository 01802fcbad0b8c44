#include "dodge/agent/memory_transport.hpp"

#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace dodge::agent {

class MemoryBus::Endpoint final : public Transport {
 public:
  Endpoint(MemoryBus& bus, int index) : bus_(&bus), index_(index) {}
  void publish(const Heartbeat& message) override { bus_->post(index_, message); }
  void publish(const NodeChoice& message) override { bus_->post(index_, message); }
  void publish(const ReplicaDigest& message) override { bus_->post(index_, message); }
  void publish(const Plan& message) override { bus_->post(index_, message); }
  void publish(const Progress& message) override { bus_->post(index_, message); }
  void publish(const ReplanAck& message) override { bus_->post(index_, message); }
  void publish(const ReplanCommit& message) override { bus_->post(index_, message); }

 private:
  MemoryBus* bus_;
  int index_;
};

MemoryBus::MemoryBus(int endpoints, BusOptions options)
    : options_(options),
      rng_(options.seed),
      receivers_(static_cast<std::size_t>(endpoints)),
      queues_(static_cast<std::size_t>(endpoints)),
      dead_(static_cast<std::size_t>(endpoints), 0),
      held_(static_cast<std::size_t>(endpoints), 0) {
  if (endpoints < 1) throw std::invalid_argument("MemoryBus: endpoints must be positive, got " + std::to_string(endpoints));
  for (int k = 0; k < endpoints; ++k) endpoints_.push_back(std::make_unique<Endpoint>(*this, k));
}

MemoryBus::~MemoryBus() = default;

Transport& MemoryBus::endpoint(int k) { return *endpoints_.at(static_cast<std::size_t>(k)); }

void MemoryBus::attach(int k, Protocol& protocol) {
  attach(k, [p = &protocol](const Message& message, Clock::time_point now) {
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, Heartbeat>) p->onHeartbeat(m, now);
          else if constexpr (std::is_same_v<M, NodeChoice>) p->onChoice(m, now);
          else if constexpr (std::is_same_v<M, ReplicaDigest>) p->onDigest(m, now);
        },
        message);
  });
}

void MemoryBus::attach(int k, Robot& robot) {
  // Plans are the monitor's business (robot.hpp): a robot is not handed them.
  attach(k, [r = &robot](const Message& message, Clock::time_point now) {
    if (!std::holds_alternative<Plan>(message)) r->receive(message, now);
  });
}

void MemoryBus::attach(int k, Handler handler) { receivers_.at(static_cast<std::size_t>(k)) = std::move(handler); }

void MemoryBus::post(int from, const Message& message) {
  if (dead_[static_cast<std::size_t>(from)]) return;
  ++published_;
  const bool beat = std::holds_alternative<Heartbeat>(message);
  for (std::size_t k = 0; k < queues_.size(); ++k) {
    if (static_cast<int>(k) == from || dead_[k]) continue;
    if (beat && options_.heartbeat_drop_probability > 0.0 && rng_.unit() < options_.heartbeat_drop_probability) continue;
    const int wait = options_.max_delay > 0 ? static_cast<int>(rng_.below(static_cast<std::uint64_t>(options_.max_delay) + 1)) : 0;
    queues_[k].push_back({message, from, wait});
  }
}

void MemoryBus::kill(int k, double lose_probability) {
  dead_.at(static_cast<std::size_t>(k)) = 1;
  queues_[static_cast<std::size_t>(k)].clear();
  for (auto& queue : queues_) {
    std::erase_if(queue, [&](const Queued& q) { return q.from == k && rng_.unit() < lose_probability; });
  }
}

void MemoryBus::restart(int k) { dead_.at(static_cast<std::size_t>(k)) = 0; }

void MemoryBus::hold(int k, bool held) { held_.at(static_cast<std::size_t>(k)) = held ? 1 : 0; }

std::size_t MemoryBus::queued() const {
  std::size_t n = 0;
  for (const auto& q : queues_) n += q.size();
  return n;
}

std::size_t MemoryBus::deliverAll(Clock::time_point now) {
  std::vector<std::vector<Queued>> batches(queues_.size());
  for (std::size_t k = 0; k < queues_.size(); ++k) {
    if (held_[k]) continue;
    std::vector<Queued> later;
    for (auto& q : queues_[k]) {
      if (q.wait > 0) {
        --q.wait;
        later.push_back(std::move(q));
      } else {
        batches[k].push_back(std::move(q));
      }
    }
    queues_[k] = std::move(later);
  }
  std::size_t delivered = 0;
  for (std::size_t k = 0; k < batches.size(); ++k) {
    auto& batch = batches[k];
    if (options_.reorder) rng_.shuffle(std::span<Queued>(batch));
    for (const Queued& q : batch) {
      const int copies = options_.duplicate_probability > 0.0 && rng_.unit() < options_.duplicate_probability ? 2 : 1;
      for (int c = 0; c < copies && receivers_[k] && !dead_[k]; ++c) {
        receivers_[k](q.message, now);
        ++delivered;
      }
    }
  }
  return delivered;
}

}  // namespace dodge::agent
