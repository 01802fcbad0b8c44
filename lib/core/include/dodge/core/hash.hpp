#pragma once
// FNV-1a, 64 bit: the project's one fingerprint (terrain checksums, mission hashes, policy-file
// checksums). Values are fed little-endian whatever the machine, so a hash is the same everywhere.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace dodge {

class Fnv1a {
 public:
  void bytes(const std::uint8_t* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) mix(data[i]);
  }
  void bytes(std::string_view data) {
    for (const char ch : data) mix(static_cast<unsigned char>(ch));
  }
  void u64(std::uint64_t value) {
    for (int b = 0; b < 8; ++b) mix(static_cast<std::uint8_t>(value >> (8 * b)));
  }
  void i64(long long value) { u64(static_cast<std::uint64_t>(value)); }
  void f64(double value) { u64(std::bit_cast<std::uint64_t>(value == 0.0 ? 0.0 : value)); }  // -0 is 0
  // Strings carry their length, so no two encodings run into each other.
  void text(std::string_view s) {
    u64(s.size());
    bytes(s);
  }
  std::uint64_t value() const { return hash_; }

 private:
  void mix(std::uint8_t byte) {
    hash_ ^= byte;
    hash_ *= 0x100000001B3ULL;
  }
  std::uint64_t hash_ = 0xCBF29CE484222325ULL;
};

}  // namespace dodge
