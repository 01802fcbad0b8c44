#include "dodge/policy/policy_file.hpp"

#include <gtest/gtest.h>

#include <bit>

#include "dodge/core/error.hpp"
#include "dodge/core/hash.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/policy/episode.hpp"

namespace dodge::policy {
namespace {

PolicyConfig smallConfig() {
  PolicyConfig c;
  c.d = 16;
  c.d_ff = 24;
  c.blocks = 2;
  return c;
}

PolicyParams<float> randomParams(const PolicyConfig& c) {
  Rng rng(3);
  PolicyParams<float> p;
  p.initialize(c, rng);
  return p;
}

std::string decodeError(const TensorFile& f) {
  try {
    decodePolicy(f, "p.policy");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PolicyFile, RoundTripKeepsConfigParametersAndBehaviour) {
  const PolicyConfig c = smallConfig();
  const PolicyParams<float> p = randomParams(c);
  const TensorFile f = decodeTensorFile(encodeTensorFile(encodePolicy(c, p)), "p.policy");
  const LoadedPolicy back = decodePolicy(f, "p.policy");
  EXPECT_EQ(back.config.d, 16);
  EXPECT_EQ(back.config.d_ff, 24);
  EXPECT_EQ(back.config.blocks, 2);
  EXPECT_EQ(back.config.max_robots, 20);
  EXPECT_DOUBLE_EQ(back.config.gamma, 0.2);
  EXPECT_FALSE(back.config.guide_held);
  EXPECT_TRUE(back.params.embed_w.isApprox(p.embed_w, 0.0F));
  EXPECT_TRUE(back.params.blocks[1].w2.isApprox(p.blocks[1].w2, 0.0F));
  EXPECT_EQ(back.params.dec_v, p.dec_v);
}

// A format 1 file (no format field) guided every candidate; format 2 says which rule it has;
// format 3 whether f follows the grid's size (before it, f was fixed); format 4 the turn order
// (before it, ids); format 5 whether the lazy node is open beside a free candidate (before it,
// yes).
TEST(PolicyFile, FormatOneGuidesHeldCandidatesAndFormatTwoSaysWhether) {
  PolicyConfig c = smallConfig();
  c.guide_held = true;
  TensorFile f = encodePolicy(c, randomParams(c));
  EXPECT_EQ(f.fields.at("format"), kPolicyFormat);
  EXPECT_TRUE(decodePolicy(f, "p.policy").config.guide_held);
  f.fields.erase("format");
  f.fields.erase("guide_held");
  f.fields.erase("lookahead_side");
  f.fields.erase("turn_order");
  f.fields.erase("lazy_with_free");
  EXPECT_TRUE(decodePolicy(f, "p.policy").config.guide_held);
  f.fields["format"] = 6;
  EXPECT_EQ(decodeError(f), "p.policy: field 'format': expected 1 to 5, found 6");
  f.fields["format"] = 2;
  EXPECT_EQ(decodeError(f), "p.policy: field 'guide_held': expected it in the policy header, found nothing");
  f.fields["guide_held"] = 1;
  EXPECT_EQ(decodePolicy(f, "p.policy").config.lookahead_side, 0);
  f.fields["format"] = 3;
  EXPECT_EQ(decodeError(f), "p.policy: field 'lookahead_side': expected it in the policy header, found nothing");
  f.fields["lookahead_side"] = 0;
  EXPECT_EQ(decodePolicy(f, "p.policy").config.turn_order, TurnOrder::kIds);
  f.fields["format"] = 4;
  EXPECT_EQ(decodeError(f), "p.policy: field 'turn_order': expected it in the policy header, found nothing");
  f.fields["turn_order"] = 2;
  EXPECT_EQ(decodeError(f), "p.policy: field 'turn_order': expected 0 to 1, found 2");
  f.fields["turn_order"] = 0;
  EXPECT_TRUE(decodePolicy(f, "p.policy").config.lazy_with_free);
  f.fields["format"] = 5;
  EXPECT_EQ(decodeError(f), "p.policy: field 'lazy_with_free': expected it in the policy header, found nothing");
  f.fields["lazy_with_free"] = 3;
  EXPECT_EQ(decodeError(f), "p.policy: field 'lazy_with_free': expected 0 to 1, found 3");
}

// Without the lazy node beside a free candidate the file says so, and its test vectors are
// recorded and replayed under that rule.
TEST(PolicyFile, KeepsWhetherTheLazyNodeIsOpenBesideAFreeCandidate) {
  PolicyConfig c = smallConfig();
  c.lazy_with_free = false;
  const TensorFile f = encodePolicy(c, randomParams(c));
  EXPECT_EQ(f.fields.at("lazy_with_free"), 0);
  EXPECT_FALSE(decodePolicy(f, "p.policy").config.lazy_with_free);
}

// The turn order is kept, and the test vectors are recorded and replayed under it.
TEST(PolicyFile, KeepsTheTurnOrder) {
  PolicyConfig c = smallConfig();
  c.turn_order = TurnOrder::kFewestFreeFirst;
  const PolicyParams<float> p = randomParams(c);
  const TensorFile f = encodePolicy(c, p);
  EXPECT_EQ(decodePolicy(f, "p.policy").config.turn_order, TurnOrder::kFewestFreeFirst);
  TensorFile other = f;
  other.fields["turn_order"] = 0;
  EXPECT_EQ(decodeError(other).find("test vectors"), std::string("p.policy: ").size());
}

TEST(PolicyFile, KeepsTheLookaheadFromTheGridsSize) {
  PolicyConfig c = smallConfig();
  c.lookahead_side = 4;
  const LoadedPolicy back = decodePolicy(encodePolicy(c, randomParams(c)), "p.policy");
  EXPECT_EQ(back.config.lookahead_side, 4);
  EXPECT_EQ(back.config.lookahead, 2);
}

TEST(PolicyFile, RefusesATensorOfAnotherShape) {
  TensorFile f = encodePolicy(smallConfig(), randomParams(smallConfig()));
  for (Tensor& t : f.tensors) {
    if (t.name == "block0.wq") t.shape = {8, 32};
  }
  EXPECT_EQ(decodeError(f), "p.policy: tensor 'block0.wq': expected shape [16, 16], found [8, 32]");
}

TEST(PolicyFile, RefusesAMissingTensor) {
  TensorFile f = encodePolicy(smallConfig(), randomParams(smallConfig()));
  std::erase_if(f.tensors, [](const Tensor& t) { return t.name == "lstm.wh"; });
  EXPECT_EQ(decodeError(f), "p.policy: tensor 'lstm.wh': expected shape [16, 64], found no such tensor");
}

TEST(PolicyFile, RefusesAnExtraTensor) {
  TensorFile f = encodePolicy(smallConfig(), randomParams(smallConfig()));
  f.tensors.push_back({"stray", {1}, {0.0F}});
  EXPECT_NE(decodeError(f).find("tensors: expected"), std::string::npos);
}

TEST(PolicyFile, RefusesABadOrMissingField) {
  TensorFile f = encodePolicy(smallConfig(), randomParams(smallConfig()));
  f.fields["use_hg"] = 7;
  EXPECT_EQ(decodeError(f), "p.policy: field 'use_hg': expected 0 to 1, found 7");
  f.fields.erase("use_hg");
  EXPECT_EQ(decodeError(f), "p.policy: field 'use_hg': expected it in the policy header, found nothing");
}

TEST(PolicyFile, RefusesACheckpointAsAPolicy) {
  TensorFile f = encodePolicy(smallConfig(), randomParams(smallConfig()));
  f.fields["kind"] = 2;
  EXPECT_NE(decodeError(f).find("field 'kind': expected 1 (a trained policy), found 2"), std::string::npos);
}

// An edited weight with a valid checksum still fails: the test vectors no longer match.
TEST(PolicyFile, RefusesWeightsThatDoNotReproduceTheTestVectors) {
  TensorFile f = encodePolicy(smallConfig(), randomParams(smallConfig()));
  for (Tensor& t : f.tensors) {
    if (t.name == "dec.v") {
      for (float& v : t.data) v *= 3.0F;
    }
  }
  EXPECT_NE(decodeError(f).find("test vectors: decision 0"), std::string::npos) << decodeError(f);
}

TEST(PolicyFile, RefusesNonFiniteWeights) {
  TensorFile f = encodePolicy(smallConfig(), randomParams(smallConfig()));
  f.tensors[0].data[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(decodeError(f), "p.policy: tensor 'embed.w': value 3 is not finite");
}

// The format 1 policy (shipped until format 2; configs/policy/v1/) still loads (its test vectors
// replay), with the values it was trained to, guides every candidate as it was trained to, and
// plays the episode it played when this test was written (recorded before the parameters moved
// into one flat buffer).
TEST(PolicyFile, TheFormatOnePolicyLoadsAndDecidesAsRecorded) {
  const auto path = std::filesystem::path(DODGE_TEST_DATA_DIR) / ".." / ".." / "configs" / "policy" / "v1" / "dodge.policy";
  const LoadedPolicy p = loadPolicy(path);
  EXPECT_TRUE(p.config.guide_held);
  EXPECT_EQ(p.params.valueCount(), 131840U);
  Fnv1a values;
  p.params.forEachTensor([&](const std::string& name, const float* data, std::size_t n, const std::vector<int>&) {
    values.text(name);
    for (std::size_t i = 0; i < n; ++i) values.u64(std::bit_cast<std::uint32_t>(data[i]));
  });
  EXPECT_EQ(values.value(), 0x93094B28E0564CDEULL);

  const map::Terrain t = map::generateTerrain({12, 12, 4, 4});
  CoverageEnv env(t.grid, t.starts, {0, 1, 2, 3}, p.config.envConfig(false));
  EpisodeRunner<float> runner(p.config);
  runner.play(p.params, env, Decoding::kGreedy, nullptr, false);
  Fnv1a chosen;
  for (int r = 0; r < 4; ++r) {
    for (const int cell : env.chosen(r)) chosen.i64(cell);
  }
  EXPECT_TRUE(env.fullCoverage());
  EXPECT_EQ(runner.decisions(), 135);
  EXPECT_EQ(chosen.value(), 0x57C7AE0A295CC0C6ULL);
}

// The shipped policy is format 5: guidance only on candidates nobody holds, the paper's gamma, f
// a quarter of the map's longer side, the most hemmed-in robot first, the lazy node only for a
// robot with no free candidate; it covers a small terrain without a cell held twice, as chosen.
TEST(PolicyFile, TheShippedPolicyIsFormatFiveAndPlansWithoutOverlap) {
  const auto path = std::filesystem::path(DODGE_TEST_DATA_DIR) / ".." / ".." / "configs" / "policy" / "dodge.policy";
  EXPECT_EQ(readTensorFile(path).fields.at("format"), 5);
  const LoadedPolicy p = loadPolicy(path);
  EXPECT_FALSE(p.config.guide_held);
  EXPECT_DOUBLE_EQ(p.config.gamma, 0.2);
  EXPECT_EQ(p.config.lookahead_side, 4);
  EXPECT_EQ(p.config.turn_order, TurnOrder::kFewestFreeFirst);
  EXPECT_FALSE(p.config.lazy_with_free);
  const map::Terrain t = map::generateTerrain({12, 12, 4, 4});
  CoverageEnv env(t.grid, t.starts, {0, 1, 2, 3}, p.config.envConfig(false));
  EpisodeRunner<float> runner(p.config);
  runner.play(p.params, env, Decoding::kGreedy, nullptr, false);
  EXPECT_TRUE(env.fullCoverage());
  EXPECT_EQ(env.overlap(), 0);
}

}  // namespace
}  // namespace dodge::policy
