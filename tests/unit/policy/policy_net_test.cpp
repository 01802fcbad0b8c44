#include "dodge/policy/policy_net.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

namespace dodge::policy {
namespace {

PolicyConfig smallConfig() {
  PolicyConfig c;
  c.d = 6;  // tensor sizes that are not multiples of the alignment, so padding is exercised
  c.d_ff = 5;
  c.blocks = 2;
  c.max_robots = 3;
  return c;
}

bool inside(std::span<const float> buffer, const float* data, std::size_t n) {
  return data >= buffer.data() && data + n <= buffer.data() + buffer.size();
}

// Every tensor views the flat buffer, in forEachTensor's order, on Eigen's alignment, and what
// lies between tensors is zero padding.
TEST(PolicyParams, TensorsTileOneAlignedBufferInTheirOrder) {
  Rng rng(1);
  PolicyParams<float> p;
  p.initialize(smallConfig(), rng);
  const std::span<const float> buffer = std::as_const(p).values();
  const float* end = buffer.data();
  std::size_t covered = 0;
  p.forEachTensor([&](const std::string& name, const float* data, std::size_t n, const std::vector<int>&) {
    EXPECT_TRUE(inside(buffer, data, n)) << name;
    EXPECT_GE(data, end) << name << " overlaps or precedes the tensor before it";
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(data) % EIGEN_MAX_ALIGN_BYTES, 0U) << name;
    for (const float* pad = end; pad < data; ++pad) EXPECT_EQ(*pad, 0.0F) << "padding before " << name;
    end = data + n;
    covered += n;
  });
  EXPECT_EQ(covered, p.valueCount());
  EXPECT_LT(covered, buffer.size());
}

TEST(PolicyParams, CopiesOwnTheirBufferAndMovesKeepTheirViews) {
  Rng rng(2);
  PolicyParams<float> p;
  p.initialize(smallConfig(), rng);
  PolicyParams<float> copy = p;
  EXPECT_NE(copy.values().data(), p.values().data());
  EXPECT_TRUE(inside(copy.values(), copy.blocks[1].w2.data(), static_cast<std::size_t>(copy.blocks[1].w2.size())));
  EXPECT_EQ(copy.dec_v, p.dec_v);
  copy.dec_v.setZero();
  EXPECT_NE(p.dec_v.norm(), 0.0F);

  const float* data = p.values().data();
  const float first = p.embed_w(0, 0);
  PolicyParams<float> moved = std::move(p);
  EXPECT_EQ(moved.values().data(), data);
  EXPECT_EQ(moved.embed_w.data(), data);
  EXPECT_EQ(moved.embed_w(0, 0), first);
  EXPECT_TRUE(p.values().empty());  // NOLINT(bugprone-use-after-move): a move leaves it empty

  copy = moved;  // copy assignment onto a set of another value
  EXPECT_EQ(copy.dec_v, moved.dec_v);
  EXPECT_TRUE(inside(copy.values(), copy.lstm_b.data(), static_cast<std::size_t>(copy.lstm_b.size())));
}

}  // namespace
}  // namespace dodge::policy
