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

 private:
  MemoryBus* bus_;
  int index_;
};

MemoryBus::MemoryBus(int endpoints, BusOptions options)
    : options_(options),
      rng_(options.seed),
      receivers_(static_cast<std::size_t>(endpoints)),
      queues_(static_cast<std::size_t>(endpoints)) {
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
  attach(k, [r = &robot](const Message& message, Clock::time_point now) { r->receive(message, now); });
}

void MemoryBus::attach(int k, Handler handler) { receivers_.at(static_cast<std::size_t>(k)) = std::move(handler); }

void MemoryBus::post(int from, const Message& message) {
  ++published_;
  for (std::size_t k = 0; k < queues_.size(); ++k) {
    if (static_cast<int>(k) != from) queues_[k].push_back(message);
  }
}

std::size_t MemoryBus::queued() const {
  std::size_t n = 0;
  for (const auto& q : queues_) n += q.size();
  return n;
}

std::size_t MemoryBus::deliverAll(Clock::time_point now) {
  std::vector<std::vector<Message>> batches;
  batches.swap(queues_);
  queues_.resize(batches.size());
  std::size_t delivered = 0;
  for (std::size_t k = 0; k < batches.size(); ++k) {
    auto& batch = batches[k];
    if (options_.reorder) rng_.shuffle(std::span<Message>(batch));
    const Handler& to = receivers_[k];
    for (const Message& message : batch) {
      const int copies = options_.duplicate_probability > 0.0 && rng_.unit() < options_.duplicate_probability ? 2 : 1;
      for (int c = 0; c < copies && to; ++c) {
        to(message, now);
        ++delivered;
      }
    }
  }
  return delivered;
}

}  // namespace dodge::agent
