#pragma once
// Counts what went wrong with messages by reason, so that a daemon logs the first of each
// reason and counts the rest instead of flooding its log: the protocol's and the monitor's
// dropped messages, the DDS adaptor's failed writes. Across the network exceptions do not
// travel; a bad message is counted, logged once and dropped.
//
// `Reason` is an enum with the values 0 .. Kinds-1 and a toString(Reason) found by ADL.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace dodge::agent {

template <typename Reason, std::size_t Kinds>
class ReasonCounter {
 public:
  static constexpr std::size_t kKinds = Kinds;

  // Counts one more for `reason`; true when it is the first of its reason (the one to log).
  bool count(Reason reason) { return counts_[index(reason)]++ == 0; }

  std::uint64_t operator[](Reason reason) const { return counts_[index(reason)]; }

  std::uint64_t total() const {
    std::uint64_t sum = 0;
    for (const auto n : counts_) sum += n;
    return sum;
  }

  // "0", or the total and each reason seen: "3 (other mission 2, stale round 1)".
  std::string summary() const {
    std::string out = std::to_string(total());
    if (total() == 0) return out;
    out += " (";
    bool first = true;
    for (std::size_t k = 0; k < Kinds; ++k) {
      if (counts_[k] == 0) continue;
      out += (first ? "" : ", ") + std::string(toString(static_cast<Reason>(k))) + " " + std::to_string(counts_[k]);
      first = false;
    }
    return out + ")";
  }

 private:
  static std::size_t index(Reason reason) { return static_cast<std::size_t>(reason); }

  std::array<std::uint64_t, Kinds> counts_{};
};

}  // namespace dodge::agent
