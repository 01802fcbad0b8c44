#include "dodge/train/trainer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <vector>

#include "dodge/core/error.hpp"
#include "dodge/policy/policy_file.hpp"
#include "dodge/policy/tensor_file.hpp"
#include "temp_dir.hpp"

namespace dodge::train {
namespace {

using testing_support::TempDir;

TrainOptions smallRun(const std::filesystem::path& out) {
  TrainOptions o;
  o.policy.d = 32;
  o.policy.d_ff = 32;
  o.policy.blocks = 2;
  o.threads = 2;
  o.batch = 16;
  o.learning_rate = 1e-3;
  o.curriculum = false;
  o.max_robots = 3;
  o.map_sizes = {6};
  o.out_dir = out;
  o.checkpoint_every = 1000;
  return o;
}

// 120 updates of a small run must raise the greedy team reward on fixed scenarios it never
// trained on.
void expectAShortRunLearns(const TrainOptions& options, const char* label) {
  Trainer trainer(options);
  const double before = trainer.evaluate(24, 777, 3, 6);
  for (int u = 0; u < 120; ++u) trainer.step();
  const double after = trainer.evaluate(24, 777, 3, 6);
  std::printf("[ trainer  ] %s: greedy team reward on 24 fixed 6x6 scenarios: %.2f -> %.2f\n", label, before, after);
  EXPECT_GT(after, before + 3.0);
}

TEST(Trainer, ShortRunRaisesTheRewardOfTheUntrainedPolicy) {
  TempDir dir;
  expectAShortRunLearns(smallRun(dir.path()), "EMA baseline");
}

// The leave-one-out baseline of groups learns too, from its first batch (it needs no EMA).
TEST(Trainer, GroupsOfEpisodesPerTerrainRaiseTheReward) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.group = 4;
  expectAShortRunLearns(o, "groups of 4");
}

// The largest-subarea reward plays on to full coverage and learns as well.
TEST(Trainer, TheLargestSubareaRewardRaisesItself) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.group = 4;
  o.reward = Reward::kLargest;
  expectAShortRunLearns(o, "largest subarea, groups of 4");
}

// Imitating the balanced version of its own subareas raises the largest-subarea score.
TEST(Trainer, ImitatingItsBalancedSubareasRaisesTheLargestSubareaReward) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.teacher = Teacher::kBalanced;
  expectAShortRunLearns(o, "balanced teacher");
}

// Weighing each episode's labels by its excess learns too, and is another run than uniform
// weights: an untrained policy's 6x6 episodes end more than one cell over the ideal size.
TEST(Trainer, WeighingEpisodesByTheirExcessLearnsAndChangesTheRun) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.teacher = Teacher::kBalanced;
  o.teacher_weight = TeacherWeight::kExcess;
  expectAShortRunLearns(o, "balanced teacher, episodes weighed by their excess");

  std::vector<policy::LoadedPolicy> policies;
  for (const TeacherWeight w : {TeacherWeight::kUniform, TeacherWeight::kExcess}) {
    TrainOptions run = smallRun(dir.path() / (w == TeacherWeight::kUniform ? "uniform" : "excess"));
    run.teacher = Teacher::kBalanced;
    run.teacher_weight = w;
    run.episodes = 16 * 2;
    Trainer t(run);
    std::atomic<bool> stop{false};
    t.run(stop, {});
    policies.push_back(policy::loadPolicy(run.out_dir / "policy.bin"));
  }
  EXPECT_FALSE(policies[0].params.dec_v.isApprox(policies[1].params.dec_v, 0.0F));
}

// With the lazy node closed beside a free candidate, imitation labels such a decision with its
// free candidates where the balanced partition gives it none, and learns as well.
TEST(Trainer, ImitationLearnsWithTheLazyNodeClosedBesideAFreeCandidate) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.teacher = Teacher::kBalanced;
  o.policy.lazy_with_free = false;
  expectAShortRunLearns(o, "balanced teacher, lazy only when enclosed");
}

// Scored by hand: robots at both ends of a 1x6 corridor, one takes four cells and the other two.
TEST(Trainer, TheLargestSubareaRewardIsTheExcessOverTheIdealSize) {
  const map::CellGrid grid(1, 6, std::vector<std::uint8_t>(6, 0));
  policy::EnvConfig config;
  policy::CoverageEnv env(grid, {0, 5}, {0, 1}, config);
  env.claim(0, 1);
  env.claim(0, 2);
  EXPECT_DOUBLE_EQ(largestSubareaReward(env), 0.0);
  env.claim(0, 3);
  EXPECT_DOUBLE_EQ(largestSubareaReward(env), -1.0);
  env.claim(1, 4);
  EXPECT_TRUE(env.fullCoverage());
  EXPECT_DOUBLE_EQ(largestSubareaReward(env), -1.0);
  // A cell held twice costs one more.
  policy::CoverageEnv twice(grid, {0, 5}, {0, 1}, config);
  for (const map::CellId c : {1, 2, 3, 4}) twice.claim(0, c);
  twice.claim(1, 4);
  EXPECT_DOUBLE_EQ(largestSubareaReward(twice), -(5.0 - 3.0) - 1.0);
}

TEST(Trainer, RefusesAGroupThatDoesNotDivideTheBatch) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.group = 3;
  try {
    Trainer t(o);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("group (episodes per terrain): expected a divisor of the batch (16), found 3"),
              std::string::npos)
        << e.what();
  }
}

// Two updates of `options` with and without every robot learning; whether the policies differ.
bool everyRobotLearningChangesTheRun(TrainOptions options, const std::filesystem::path& a, const std::filesystem::path& b) {
  options.episodes = 16 * 2;
  std::vector<policy::LoadedPolicy> policies;
  for (int all = 0; all < 2; ++all) {
    options.all_robots_learn = all == 1;
    options.out_dir = all == 1 ? b : a;
    Trainer t(options);
    std::atomic<bool> stop{false};
    t.run(stop, {});
    policies.push_back(policy::loadPolicy(options.out_dir / "policy.bin"));
  }
  return !policies[0].params.dec_v.isApprox(policies[1].params.dec_v, 0.0F) ||
         !policies[0].params.embed_w.isApprox(policies[1].params.embed_w, 0.0F);
}

// Half of a team of more than five learns from an episode (section V-B) unless every robot does;
// smaller teams are the same run either way.
TEST(Trainer, EveryRobotLearningChangesOnlyTeamsOfMoreThanFive) {
  TempDir a;
  TempDir b;
  TrainOptions small = smallRun(a.path());
  small.group = 4;
  EXPECT_FALSE(everyRobotLearningChangesTheRun(small, a.path() / "3", b.path() / "3"));
  TrainOptions large = small;
  large.min_robots = 7;
  large.max_robots = 7;
  large.map_sizes = {8};
  EXPECT_TRUE(everyRobotLearningChangesTheRun(large, a.path() / "7", b.path() / "7"));
}

// Checkpoint and resume: the same seed and threads give the same run, interrupted or not.
TEST(Trainer, ResumingFromACheckpointContinuesTheSameRun) {
  for (const int group : {1, 4}) {
    TempDir a;
    TempDir b;
    TrainOptions oa = smallRun(a.path());
    oa.group = group;
    oa.episodes = 16 * 6;
    {
      Trainer t(oa);
      std::atomic<bool> stop{false};
      t.run(stop, {});
    }
    TrainOptions ob = smallRun(b.path());
    ob.group = group;
    ob.episodes = 16 * 3;
    {
      Trainer t(ob);
      std::atomic<bool> stop{false};
      t.run(stop, {});
    }
    ob.episodes = 16 * 6;
    Trainer resumed(ob);
    EXPECT_EQ(resumed.episodes(), 48);
    std::atomic<bool> stop{false};
    resumed.run(stop, {});
    const auto pa = policy::loadPolicy(a.path() / "policy.bin");
    const auto pb = policy::loadPolicy(b.path() / "policy.bin");
    EXPECT_TRUE(pa.params.embed_w.isApprox(pb.params.embed_w, 0.0F));
    EXPECT_TRUE(pa.params.dec_v.isApprox(pb.params.dec_v, 0.0F));
    EXPECT_TRUE(std::filesystem::exists(a.path() / "curve.csv"));
    EXPECT_TRUE(std::filesystem::exists(a.path() / "curve.svg"));
  }
}

// f of eq. (10) and the turn order may change when a run resumes: a resume that plays no episode
// keeps the weights and writes them with the new f and order, in the policy and in the checkpoint.
TEST(Trainer, ResumingWithAnotherLookaheadKeepsTheWeights) {
  TempDir a;
  TrainOptions o = smallRun(a.path());
  o.episodes = 16 * 2;
  {
    Trainer t(o);
    std::atomic<bool> stop{false};
    t.run(stop, {});
  }
  const auto before = policy::loadPolicy(a.path() / "policy.bin");
  EXPECT_EQ(before.config.lookahead, 2);
  o.policy.lookahead = 5;
  o.policy.lookahead_side = 3;
  o.policy.turn_order = policy::TurnOrder::kFewestFreeFirst;
  {
    Trainer t(o);
    EXPECT_EQ(t.episodes(), 32);
    std::atomic<bool> stop{false};
    t.run(stop, {});
    EXPECT_EQ(t.episodes(), 32);
  }
  const auto after = policy::loadPolicy(a.path() / "policy.bin");
  EXPECT_EQ(after.config.lookahead, 5);
  EXPECT_EQ(after.config.lookahead_side, 3);
  EXPECT_EQ(after.config.turn_order, policy::TurnOrder::kFewestFreeFirst);
  EXPECT_TRUE(after.params.embed_w.isApprox(before.params.embed_w, 0.0F));
  EXPECT_TRUE(after.params.dec_v.isApprox(before.params.dec_v, 0.0F));
  const policy::TensorFile checkpoint = policy::readTensorFile(a.path() / "checkpoint.bin");
  EXPECT_EQ(checkpoint.fields.at("lookahead"), 5);
  EXPECT_EQ(checkpoint.fields.at("lookahead_side"), 3);
  EXPECT_EQ(checkpoint.fields.at("turn_order"), 1);
}

// Mixed team sizes: batches draw sizes from the first stage up to the current one, the same on
// any thread count, and only the stage's own size can end the stage by its baseline.
TEST(Trainer, MixedSizesDrawEveryTeamSizeUpToTheStage) {
  TempDir a;
  TempDir b;
  std::vector<int> seen[2];
  for (int run = 0; run < 2; ++run) {
    TrainOptions o = smallRun(run == 0 ? a.path() : b.path());
    o.curriculum = true;
    o.mix_sizes = true;
    o.min_robots = 1;
    o.max_robots = 3;
    o.threads = run == 0 ? 1 : 2;
    o.stage_episodes = 16 * 4;
    o.advance_threshold = 0.0;  // stages end by the episode cap only
    Trainer t(o);
    for (int u = 0; u < 24; ++u) {
      const int stage = t.robots();
      const BatchStats st = t.step();
      EXPECT_GE(st.robots, 1);
      EXPECT_LE(st.robots, stage);
      seen[run].push_back(st.robots);
    }
    EXPECT_EQ(t.robots(), 3);
  }
  EXPECT_EQ(seen[0], seen[1]);
  EXPECT_EQ(std::set<int>(seen[0].begin(), seen[0].end()), (std::set<int>{1, 2, 3}));
}

// A run resumed without the curriculum plays --max-robots, not the stage its checkpoint reached,
// and keeps the baseline that stage had.
TEST(Trainer, ResumingWithoutTheCurriculumPlaysTheLargestTeam) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.curriculum = true;
  o.min_robots = 2;
  o.max_robots = 3;
  o.episodes = 16 * 2;
  {
    Trainer t(o);
    std::atomic<bool> stop{false};
    t.run(stop, {});
    EXPECT_EQ(t.robots(), 2);
  }
  o.curriculum = false;
  o.mix_sizes = true;
  o.episodes = 16 * 3;
  Trainer resumed(o);
  EXPECT_EQ(resumed.robots(), 3);
  const BatchStats st = resumed.step();
  EXPECT_GE(st.robots, 2);
  EXPECT_LE(st.robots, 3);
}

TEST(Trainer, RefusesToResumeWithOtherOptions) {
  TempDir dir;
  TrainOptions o = smallRun(dir.path());
  o.episodes = 16;
  {
    Trainer t(o);
    std::atomic<bool> stop{false};
    t.run(stop, {});
  }
  o.seed = 2;
  try {
    Trainer t(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("field 'seed': expected 2 (this run's options), found 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dodge::train
