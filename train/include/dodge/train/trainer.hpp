#pragma once
// REINFORCE for the DODGE policy (paper, section V):
//   loss L_i = -E[R_m] (eq. 12), gradient -(R_m - b) grad log pi(l_i) (eq. 13), with the
//   exponential-moving-average baseline b <- beta b + (1 - beta) R (b = R at the first update
//   and again when the curriculum adds a robot, since the reward scale changes with the team);
//   parameter sharing: one policy for every robot;
//   training maps of 9x9 and 10x10 cells with 10% obstacles, 3 to 8 robots by curriculum (start
//   at 3, add one when the baseline passes a threshold), ids drawn at random in [0, C_l);
//   for more than 5 robots only half of the robots' experiences update the policy; Adam.
// TrainOptions::group replaces the EMA baseline by the other episodes on the same terrain.
// Episodes of a batch run in parallel, one single-threaded worker per core; episode e of the
// run is drawn from a generator seeded by (seed, e), and worker w always takes the episodes
// e = w mod W of a batch, so the same seed and thread count give the same run.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dodge/policy/policy_net.hpp"

namespace dodge::train {

// What an episode scores.
enum class Reward {
  // R_m of eq. (4): minus the cells uncovered and held twice after the training horizon N (the
  // paper).
  kHorizon,
  // The episode goes on to full coverage under the deployment's rules (forced expansion after
  // a round of lazy choices) and scores what the deployment's ratio measures: minus the excess
  // of the largest subarea over coverable / m, minus the cells held twice.
  kLargest,
};

// What the policy learns from.
enum class Teacher {
  // REINFORCE on the reward, eqs. (12)-(13) (the paper).
  kNone,
  // Imitation of the balanced version of its own subareas: each episode is played to full
  // coverage under the deployment's rules, its partition trimmed and balanced (plan::runPostPass,
  // the passes of the default plan), and every decision learns -log pi(E), E being the decision's
  // candidates nobody held that the balanced partition gives to the deciding robot, or the lazy
  // node where there is none. The states are the policy's own (sampled), so it learns what to do
  // where its own choices lead (DAgger, Ross et al. 2011). The reward is then only reported.
  kBalanced,
};

// How much each episode's labels weigh under Teacher::kBalanced.
enum class TeacherWeight {
  // Every episode alike.
  kUniform,
  // An episode weighs its largest subarea's excess over coverable / m plus its cells held twice
  // (minus its Reward::kLargest score), at least 1: most episodes end one cell over the ideal
  // size, and the few with several cells over are where the ratio mean is lost.
  kExcess,
};

// The kLargest score of an episode played to its end.
double largestSubareaReward(const policy::CoverageEnv& env);

struct TrainOptions {
  policy::PolicyConfig policy;
  std::uint64_t seed = 1;
  int threads = 0;            // 0: one per core
  int batch = 32;             // episodes per update
  double learning_rate = 3e-4;
  double beta = 0.9;          // baseline decay
  double clip_norm = 5.0;     // global gradient-norm clip, 0 for none
  // Episodes per terrain. 1: every episode has its own terrain and the EMA baseline of eq. (13).
  // K > 1: a batch is batch / K terrains, each played K times with its own samples, and each
  // episode's baseline is the mean reward of the other K - 1 on its terrain (leave-one-out,
  // Kool et al. 2019), so a hard terrain does not read as a bad choice. batch must be a
  // multiple of K; may change when a run resumes.
  int group = 1;
  // Every robot's decisions learn from each episode. Off, as the paper has it (section V-B): with
  // more than five robots a random half of them do. May change when a run resumes.
  bool all_robots_learn = false;
  // May change when a run resumes (recorded in the checkpoint).
  Reward reward = Reward::kHorizon;
  // May change when a run resumes (recorded in the checkpoint). kBalanced plays and scores
  // episodes as Reward::kLargest does, whatever `reward` says.
  Teacher teacher = Teacher::kNone;
  // May change when a run resumes (not recorded in the checkpoint).
  TeacherWeight teacher_weight = TeacherWeight::kUniform;
  int min_robots = 3;
  int max_robots = 8;
  bool curriculum = true;     // false: always max_robots robots
  // Add a robot when the baseline reaches -threshold * coverable cells (the mean team reward
  // of recent batches, as a share of the map).
  double advance_threshold = 0.05;
  // The paper gives no threshold; so that a threshold set too high cannot stall the run, a stage
  // also ends after this many episodes (0: never).
  long long stage_episodes = 20000;
  // Each batch draws its team size uniformly from min_robots up to the current stage (one EMA
  // baseline per size), so that training larger teams does not unlearn smaller ones. Off: every
  // batch has the stage's size (the paper's curriculum). May be switched on when resuming.
  bool mix_sizes = false;
  std::vector<int> map_sizes{9, 10};  // square maps, one drawn per episode
  long long episodes = 100000;        // stop after this many in total (resumed runs included)
  double max_seconds = 0;             // stop after this long in this process, 0 for no limit
  std::filesystem::path out_dir = "train-out";
  int checkpoint_every = 50;          // updates
};

struct BatchStats {
  long long update = 0;
  long long episodes = 0;
  int robots = 0;
  double mean_reward = 0;
  double baseline = 0;
  double mean_uncovered = 0;
  double mean_overlap = 0;
  double lazy_share = 0;
  double grad_norm = 0;
  double episodes_per_second = 0;
  double elapsed_seconds = 0;  // over the whole run, resumed sessions included
};

class Trainer {
 public:
  // Resumes from out_dir/checkpoint.bin when it exists (its configuration must match).
  explicit Trainer(TrainOptions options);

  // Trains until options.episodes, max_seconds, or `stop` becomes true; checkpoints every
  // checkpoint_every updates and at the end; appends to out_dir/curve.csv and rewrites
  // out_dir/curve.svg; exports out_dir/policy.bin. `progress` sees every batch.
  void run(const std::atomic<bool>& stop, const std::function<void(const BatchStats&)>& progress);

  // One update (a batch of episodes and an Adam step); exposed for tests.
  BatchStats step();

  const policy::PolicyParams<float>& params() const;
  const TrainOptions& options() const;
  long long episodes() const;
  int robots() const;

  // Mean greedy reward (options().reward) of the current policy on `count` fixed evaluation
  // scenarios (seeded by `seed`, `robots` robots, square maps of `size` cells).
  double evaluate(int count, std::uint64_t seed, int robots, int size) const;

  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Writes the learning curve (episodes vs mean reward and baseline) of curve.csv as an SVG.
void plotCurve(const std::filesystem::path& csv, const std::filesystem::path& svg);

}  // namespace dodge::train
