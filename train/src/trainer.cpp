#include "dodge/train/trainer.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "dodge/core/error.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/plan/balance.hpp"
#include "dodge/policy/episode.hpp"
#include "dodge/policy/policy_file.hpp"

namespace dodge::train {
namespace {

using policy::PolicyParams;

constexpr std::int64_t kCheckpointKind = 2;

std::int64_t bits(double v) { return std::bit_cast<std::int64_t>(v); }
double fromBits(std::int64_t v) { return std::bit_cast<double>(v); }

// What one episode contributed to a batch.
struct EpisodeResult {
  double reward = 0;
  int uncovered = 0;
  int overlap = 0;
  int lazy = 0;
  int decisions = 0;
  int coverable = 0;
};

struct Scenario {
  map::Terrain terrain;
  std::vector<int> ids;
};

Scenario drawScenario(Rng& rng, const std::vector<int>& sizes, int robots, int max_robots) {
  const int size = sizes[static_cast<std::size_t>(rng.below(sizes.size()))];
  Scenario s{map::generateTerrain({size, size, rng.next(), robots}), {}};
  std::vector<int> pool(static_cast<std::size_t>(max_robots));
  for (int i = 0; i < max_robots; ++i) pool[static_cast<std::size_t>(i)] = i;
  for (int k = 0; k < robots; ++k) {
    const auto j = static_cast<std::size_t>(k) + static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(max_robots - k)));
    std::swap(pool[static_cast<std::size_t>(k)], pool[j]);
    s.ids.push_back(pool[static_cast<std::size_t>(k)]);
  }
  return s;
}

Rng episodeRng(std::uint64_t seed, long long episode) {
  return Rng(seed * kGoldenGamma + static_cast<std::uint64_t>(episode) + 1);
}

// REINFORCE coefficients of one episode: R - b for every robot, except that with more than five
// robots a random half of them learn from it (section V-B) unless `all` robots do.
void learnerCoefficients(std::vector<float>& coef, double advantage, bool all, Rng& rng) {
  const int team_size = static_cast<int>(coef.size());
  std::fill(coef.begin(), coef.end(), static_cast<float>(advantage));
  if (all || team_size <= 5) return;
  std::vector<int> order(static_cast<std::size_t>(team_size));
  for (int i = 0; i < team_size; ++i) order[static_cast<std::size_t>(i)] = i;
  rng.shuffle(std::span<int>(order));
  for (int i = team_size / 2; i < team_size; ++i) coef[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = 0.0F;
}

// Plays one episode of `runner` on `env` and scores it by `reward`. uncovered_at_horizon: the
// cells uncovered after round N (so the curve's column means the same under either reward).
double playEpisode(policy::EpisodeRunner<float>& runner, const PolicyParams<float>& params, policy::CoverageEnv& env,
                   Reward reward, policy::Decoding decoding, Rng* rng, bool record, int& uncovered_at_horizon) {
  if (reward == Reward::kHorizon) {
    runner.play(params, env, decoding, rng, record);
    uncovered_at_horizon = env.uncovered();
    return env.reward();
  }
  // An episode covered before round N ends (horizon 0 included) leaves nothing at N.
  uncovered_at_horizon = 0;
  bool past = false;
  runner.play(params, env, decoding, rng, record, [&](const policy::CoverageEnv& e) {
    if (past || e.round() <= e.horizon()) return;
    past = true;
    uncovered_at_horizon = e.uncovered();
  });
  return largestSubareaReward(env);
}

Reward playedReward(const TrainOptions& o) { return o.teacher == Teacher::kBalanced ? Reward::kLargest : o.reward; }

policy::EnvConfig episodeConfig(const TrainOptions& o) { return o.policy.envConfig(playedReward(o) == Reward::kHorizon); }

// Teacher::kBalanced: the label set of each decision of the episode `runner` recorded on `env`.
// Where the lazy node is closed to a robot with a free candidate (PolicyConfig::lazy_with_free) and
// the balanced partition gives it none of them, E is every free candidate: the claim it must make.
std::vector<std::vector<int>> balancedLabels(const policy::EpisodeRunner<float>& runner, const policy::CoverageEnv& env,
                                             std::span<const map::CellId> starts, bool lazy_with_free) {
  plan::Partition partition = env.partition();
  plan::runPostPass(env.grid(), starts, partition, plan::PostPass{});
  std::vector<int> owner(static_cast<std::size_t>(env.cells()), -1);
  for (std::size_t k = 0; k < partition.subareas.size(); ++k) {
    for (const map::CellId c : partition.subareas[k].cells) owner[static_cast<std::size_t>(c)] = static_cast<int>(k);
  }
  std::vector<std::vector<int>> labels(static_cast<std::size_t>(runner.decisions()));
  for (int t = 0; t < runner.decisions(); ++t) {
    const auto& obs = runner.observation(t);
    const int robot = runner.robotOf(t);
    auto& set = labels[static_cast<std::size_t>(t)];
    for (int a = 0; a < obs.lazyAction(); ++a) {
      const auto c = static_cast<std::size_t>(obs.candidates[static_cast<std::size_t>(a)]);
      if (obs.candidate_free[static_cast<std::size_t>(a)] != 0 && owner[c] == robot) set.push_back(a);
    }
    if (set.empty() && !lazy_with_free) {
      for (int a = 0; a < obs.lazyAction(); ++a) {
        if (obs.candidate_free[static_cast<std::size_t>(a)] != 0) set.push_back(a);
      }
    }
    if (set.empty()) set.push_back(obs.lazyAction());
  }
  return labels;
}

}  // namespace

double largestSubareaReward(const policy::CoverageEnv& env) {
  std::size_t largest = 0;
  for (int k = 0; k < env.robots(); ++k) largest = std::max(largest, env.chosen(k).size());
  const double ideal = static_cast<double>(env.grid().freeCount()) / env.robots();
  return -(static_cast<double>(largest) - ideal) - env.overlap();
}

struct Trainer::State {
  TrainOptions options;
  int threads = 1;
  PolicyParams<float> params, adam_m, adam_v, grad;
  std::vector<PolicyParams<float>> worker_grads;
  std::vector<policy::EpisodeRunner<float>> runners;  // group runners per worker, worker-major
  long long update = 0;
  long long episodes = 0;
  long long adam_step = 0;
  int robots = 3;
  long long stage_start = 0;  // episode at which the current curriculum stage began
  // The EMA baseline b of eq. (13), one per team size (index: robots).
  std::vector<double> baselines;
  std::vector<std::uint8_t> baseline_valid;
  double elapsed_before = 0;  // seconds of earlier sessions
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();

  std::filesystem::path checkpointPath() const { return options.out_dir / "checkpoint.bin"; }
  // The parts of one update, in order (Trainer::step).
  int drawTeamSize() const;
  std::vector<EpisodeResult> rollout(int team_size, bool learn, double baseline);
  void reduceGradients();
  double gradientNorm() const;
  void adamStep(float clip);
  void updateBaseline(std::size_t team, bool learn, double mean_reward);
  void advanceCurriculum(int team_size, bool learn, double coverable);
  double elapsed() const {
    return elapsed_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  void saveCheckpoint() const;
  void loadCheckpoint();
};

void Trainer::State::saveCheckpoint() const {
  policy::TensorFile f;
  const auto& c = options.policy;
  f.fields = {{"kind", kCheckpointKind},  {"d", c.d},
              {"d_ff", c.d_ff},           {"blocks", c.blocks},
              {"max_robots", c.max_robots}, {"use_apf", c.use_apf ? 1 : 0},
              {"use_hg", c.use_hg ? 1 : 0}, {"seed", static_cast<std::int64_t>(options.seed)},
              {"threads", threads},       {"batch", options.batch},
              {"update", update},         {"episodes", episodes},
              {"adam_step", adam_step},   {"robots", robots},
              {"baseline_bits", bits(baselines[static_cast<std::size_t>(robots)])},
              {"baseline_valid", baseline_valid[static_cast<std::size_t>(robots)]},
              {"elapsed_bits", bits(elapsed())}, {"stage_start", stage_start},
              // Like the learning rate, gamma, f, the guidance and lazy rules and the turn order may change when a run
              // resumes; recorded so that a checkpoint says what it was last trained with.
              {"gamma_bits", bits(c.gamma)}, {"lookahead", c.lookahead},
              {"lookahead_side", c.lookahead_side}, {"guide_held", c.guide_held ? 1 : 0},
              {"turn_order", static_cast<int>(c.turn_order)},
              {"lazy_with_free", c.lazy_with_free ? 1 : 0},
              {"group", options.group},
              {"all_robots_learn", options.all_robots_learn ? 1 : 0},
              {"reward", options.reward == Reward::kLargest ? 1 : 0},
              {"teacher", options.teacher == Teacher::kBalanced ? 1 : 0}};
  for (std::size_t m = 1; m < baselines.size(); ++m) {
    if (!baseline_valid[m] || static_cast<int>(m) == robots) continue;
    f.fields["baseline_bits_" + std::to_string(m)] = bits(baselines[m]);
  }
  f.tensors = policy::paramsToTensors(params, "p.");
  for (auto& t : policy::paramsToTensors(adam_m, "m.")) f.tensors.push_back(std::move(t));
  for (auto& t : policy::paramsToTensors(adam_v, "v.")) f.tensors.push_back(std::move(t));
  policy::writeTensorFile(checkpointPath(), f);
}

void Trainer::State::loadCheckpoint() {
  const std::string source = checkpointPath().string();
  const policy::TensorFile f = policy::readTensorFile(checkpointPath());
  const auto get = [&](const std::string& name) {
    const auto it = f.fields.find(name);
    if (it == f.fields.end()) throw InputError(source + ": field '" + name + "': expected it in the checkpoint, found nothing");
    return it->second;
  };
  const auto& c = options.policy;
  const std::pair<const char*, std::int64_t> must_match[] = {
      {"kind", kCheckpointKind}, {"d", c.d}, {"d_ff", c.d_ff}, {"blocks", c.blocks}, {"max_robots", c.max_robots},
      {"use_apf", c.use_apf ? 1 : 0}, {"use_hg", c.use_hg ? 1 : 0}, {"seed", static_cast<std::int64_t>(options.seed)},
      {"threads", threads}, {"batch", options.batch}};
  for (const auto& [name, value] : must_match) {
    if (get(name) != value) {
      throw UsageError(source + ": field '" + name + "': expected " + std::to_string(value) + " (this run's options), found " +
                       std::to_string(get(name)) + "\nhint: resume with the options the run started with, or train into another output folder");
    }
  }
  tensorsToParams(f, "p.", source, params);
  tensorsToParams(f, "m.", source, adam_m);
  tensorsToParams(f, "v.", source, adam_v);
  update = get("update");
  episodes = get("episodes");
  adam_step = get("adam_step");
  const std::int64_t stage_field = get("robots");
  if (stage_field < 1 || stage_field >= static_cast<std::int64_t>(baselines.size())) {
    throw InputError(source + ": field 'robots': expected a team size from 1 to " + std::to_string(baselines.size() - 1) +
                     ", found " + std::to_string(stage_field));
  }
  const auto stage = static_cast<std::size_t>(stage_field);
  stage_start = get("stage_start");
  baselines[stage] = fromBits(get("baseline_bits"));
  baseline_valid[stage] = get("baseline_valid") != 0 ? 1 : 0;
  // Other sizes' baselines (mixed team sizes); a checkpoint without them has the stage's only.
  for (std::size_t m = 1; m < baselines.size(); ++m) {
    const auto it = f.fields.find("baseline_bits_" + std::to_string(m));
    if (it == f.fields.end() || m == stage) continue;
    baselines[m] = fromBits(it->second);
    baseline_valid[m] = 1;
  }
  // Without a curriculum the stage is --max-robots, whatever stage the checkpoint reached.
  robots = options.curriculum ? static_cast<int>(stage) : options.max_robots;
  elapsed_before = fromBits(get("elapsed_bits"));
}

Trainer::Trainer(TrainOptions options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.options = std::move(options);
  const TrainOptions& o = s.options;
  if (o.batch < 1) throw UsageError("train: batch (episodes per update): expected at least 1, found " + std::to_string(o.batch));
  if (o.min_robots < 1 || o.max_robots < o.min_robots || o.max_robots > o.policy.max_robots) {
    throw UsageError("train: robots: expected 1 <= min <= max <= C_l (" + std::to_string(o.policy.max_robots) + "), found " +
                     std::to_string(o.min_robots) + " to " + std::to_string(o.max_robots));
  }
  if (o.map_sizes.empty()) throw UsageError("train: map sizes: expected at least one size");
  if (o.group < 1 || o.batch % o.group != 0) {
    throw UsageError("train: group (episodes per terrain): expected a divisor of the batch (" + std::to_string(o.batch) +
                     "), found " + std::to_string(o.group));
  }
  s.threads = o.threads > 0 ? o.threads : std::max(1U, std::thread::hardware_concurrency());
  s.threads = std::min(s.threads, o.batch / o.group);
  s.robots = o.curriculum ? o.min_robots : o.max_robots;
  s.baselines.assign(static_cast<std::size_t>(o.policy.max_robots) + 1, 0.0);
  s.baseline_valid.assign(static_cast<std::size_t>(o.policy.max_robots) + 1, 0);
  Rng init(o.seed);
  s.params.initialize(o.policy, init);
  s.adam_m.resize(o.policy);
  s.adam_v.resize(o.policy);
  s.grad.resize(o.policy);
  s.worker_grads.resize(static_cast<std::size_t>(s.threads));
  for (auto& g : s.worker_grads) g.resize(o.policy);
  for (int r = 0; r < s.threads * o.group; ++r) s.runners.emplace_back(o.policy);
  std::filesystem::create_directories(o.out_dir);
  if (std::filesystem::exists(s.checkpointPath())) s.loadCheckpoint();
}

Trainer::~Trainer() = default;

const PolicyParams<float>& Trainer::params() const { return state_->params; }
const TrainOptions& Trainer::options() const { return state_->options; }
long long Trainer::episodes() const { return state_->episodes; }
int Trainer::robots() const { return state_->robots; }

int Trainer::State::drawTeamSize() const {
  if (!options.mix_sizes || robots <= options.min_robots) return robots;
  // Drawn from the run seed and the update number: the same run on any thread count.
  Rng pick(streamSeed(options.seed, static_cast<std::uint64_t>(update)));
  return options.min_robots + static_cast<int>(pick.below(static_cast<std::uint64_t>(robots - options.min_robots + 1)));
}

// Plays the batch, worker w taking the terrains (groups of `group` episodes) w, w + W, ...; with
// `learn`, each worker sums the REINFORCE gradient of its episodes into its own worker_grads
// entry. Episode e = g * K + k of a batch plays terrain g; its samples come from the terrain's
// generator for k = 0 (so K = 1 is the run without groups) and from a stream of it otherwise.
std::vector<EpisodeResult> Trainer::State::rollout(int team_size, bool learn, double baseline) {
  const TrainOptions& o = options;
  const int group = o.group;
  std::vector<EpisodeResult> results(static_cast<std::size_t>(o.batch));
  const long long first = episodes;
  const auto work = [&](int w) {
    auto& worker_grad = worker_grads[static_cast<std::size_t>(w)];
    worker_grad.setZero();
    std::vector<float> coef(static_cast<std::size_t>(team_size));
    std::vector<Rng> rngs;
    for (int g = w; g * group < o.batch; g += threads) {
      Rng terrain_rng = episodeRng(o.seed, first + static_cast<long long>(g) * group);
      Scenario sc = drawScenario(terrain_rng, o.map_sizes, team_size, o.policy.max_robots);
      rngs.assign(1, terrain_rng);
      const std::uint64_t member_seed = Rng(terrain_rng).next();
      for (int k = 1; k < group; ++k) rngs.emplace_back(streamSeed(member_seed, static_cast<std::uint64_t>(k)));
      double group_sum = 0;
      for (int k = 0; k < group; ++k) {
        auto& runner = runners[static_cast<std::size_t>(w * group + k)];
        policy::CoverageEnv env(sc.terrain.grid, sc.terrain.starts, sc.ids, episodeConfig(o));
        EpisodeResult& r = results[static_cast<std::size_t>(g * group + k)];
        r.reward = playEpisode(runner, params, env, playedReward(o), policy::Decoding::kSample,
                               &rngs[static_cast<std::size_t>(k)], learn, r.uncovered);
        r.overlap = env.overlap();
        r.lazy = runner.lazyDecisions();
        r.decisions = runner.decisions();
        r.coverable = sc.terrain.grid.freeCount();
        group_sum += r.reward;
        if (learn && o.teacher == Teacher::kBalanced) {
          const double weight = o.teacher_weight == TeacherWeight::kExcess ? std::max(1.0, -r.reward) : 1.0;
          std::fill(coef.begin(), coef.end(), static_cast<float>(weight));
          runner.labelGradient(params, balancedLabels(runner, env, sc.terrain.starts, o.policy.lazy_with_free), coef, worker_grad);
        }
      }
      if (!learn || o.teacher != Teacher::kNone) continue;
      for (int k = 0; k < group; ++k) {
        const double reward = results[static_cast<std::size_t>(g * group + k)].reward;
        const double b = group > 1 ? (group_sum - reward) / (group - 1) : baseline;
        learnerCoefficients(coef, reward - b, o.all_robots_learn, rngs[static_cast<std::size_t>(k)]);
        runners[static_cast<std::size_t>(w * group + k)].gradient(params, coef, worker_grad);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  return results;
}

// grad = the workers' gradients summed in worker order (deterministic), averaged over the batch.
void Trainer::State::reduceGradients() {
  grad.setZero();
  const std::span<float> g = grad.values();
  const auto batch = static_cast<float>(options.batch);
  for (const auto& worker_grad : worker_grads) {
    const std::span<const float> w = worker_grad.values();
    for (std::size_t i = 0; i < g.size(); ++i) g[i] += w[i] / batch;
  }
}

double Trainer::State::gradientNorm() const {
  double norm2 = 0;
  for (const float v : grad.values()) norm2 += static_cast<double>(v) * v;
  return std::sqrt(norm2);
}

// Adam (Kingma and Ba, 2015) with bias correction, on the gradient scaled by `clip`.
void Trainer::State::adamStep(float clip) {
  ++adam_step;
  const double b1 = 0.9;
  const double b2 = 0.999;
  const double lr_t = options.learning_rate * std::sqrt(1 - std::pow(b2, static_cast<double>(adam_step))) /
                      (1 - std::pow(b1, static_cast<double>(adam_step)));
  const std::span<const float> g = grad.values();
  const std::span<float> p = params.values();
  const std::span<float> mm = adam_m.values();
  const std::span<float> vv = adam_v.values();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const float gi = g[i] * clip;
    mm[i] = static_cast<float>(b1 * mm[i] + (1 - b1) * gi);
    vv[i] = static_cast<float>(b2 * vv[i] + (1 - b2) * gi * gi);
    p[i] -= static_cast<float>(lr_t * mm[i] / (std::sqrt(static_cast<double>(vv[i])) + 1e-8));
  }
}

// The EMA baseline of eq. (13); a batch of a size without one yet sets it.
void Trainer::State::updateBaseline(std::size_t team, bool learn, double mean_reward) {
  if (learn) {
    baselines[team] = options.beta * baselines[team] + (1 - options.beta) * mean_reward;
  } else {
    baselines[team] = mean_reward;
    baseline_valid[team] = 1;
  }
}

// Adds a robot when the stage's own team size has passed the threshold or the stage is over.
void Trainer::State::advanceCurriculum(int team_size, bool learn, double coverable) {
  const TrainOptions& o = options;
  const bool passed = learn && team_size == robots &&
                      baselines[static_cast<std::size_t>(team_size)] >= -o.advance_threshold * coverable;
  const bool stage_over = o.stage_episodes > 0 && episodes - stage_start >= o.stage_episodes;
  if (o.curriculum && robots < o.max_robots && (passed || stage_over)) {
    ++robots;
    stage_start = episodes;
    baseline_valid[static_cast<std::size_t>(robots)] = 0;
  }
}

BatchStats Trainer::step() {
  State& s = *state_;
  const auto t0 = std::chrono::steady_clock::now();
  const int batch = s.options.batch;
  const int robots = s.drawTeamSize();
  const auto team = static_cast<std::size_t>(robots);
  // A batch of a size without a baseline yet only measures it (eq. 13 needs b); groups carry
  // their own baselines.
  const bool had_baseline = s.baseline_valid[team] != 0;
  const bool learn = had_baseline || s.options.group > 1 || s.options.teacher != Teacher::kNone;
  const std::vector<EpisodeResult> results = s.rollout(robots, learn, s.baselines[team]);

  BatchStats st;
  double coverable = 0;
  long long lazy = 0;
  long long decisions = 0;
  for (const auto& r : results) {
    st.mean_reward += r.reward / batch;
    st.mean_uncovered += static_cast<double>(r.uncovered) / batch;
    st.mean_overlap += static_cast<double>(r.overlap) / batch;
    coverable += static_cast<double>(r.coverable) / batch;
    lazy += r.lazy;
    decisions += r.decisions;
  }
  st.lazy_share = decisions > 0 ? static_cast<double>(lazy) / static_cast<double>(decisions) : 0.0;

  if (learn) {
    s.reduceGradients();
    st.grad_norm = s.gradientNorm();
    const double clip_norm = s.options.clip_norm;
    s.adamStep(clip_norm > 0 && st.grad_norm > clip_norm ? static_cast<float>(clip_norm / st.grad_norm) : 1.0F);
  }
  s.updateBaseline(team, had_baseline, st.mean_reward);
  s.episodes += batch;
  ++s.update;
  st.update = s.update;
  st.episodes = s.episodes;
  st.robots = robots;
  st.baseline = s.baselines[team];
  s.advanceCurriculum(robots, learn, coverable);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.episodes_per_second = dt > 0 ? batch / dt : 0.0;
  st.elapsed_seconds = s.elapsed();
  return st;
}

double Trainer::evaluate(int count, std::uint64_t seed, int robots, int size) const {
  const State& s = *state_;
  policy::EpisodeRunner<float> runner(s.options.policy);
  double total = 0;
  for (int k = 0; k < count; ++k) {
    Rng rng = episodeRng(seed, k);
    Scenario sc = drawScenario(rng, {size}, robots, s.options.policy.max_robots);
    policy::CoverageEnv env(sc.terrain.grid, sc.terrain.starts, sc.ids, episodeConfig(s.options));
    int uncovered = 0;
    total += playEpisode(runner, s.params, env, playedReward(s.options), policy::Decoding::kGreedy, nullptr, false, uncovered);
  }
  return total / count;
}

void Trainer::run(const std::atomic<bool>& stop, const std::function<void(const BatchStats&)>& progress) {
  State& s = *state_;
  const TrainOptions& o = s.options;
  s.started = std::chrono::steady_clock::now();
  const auto session_start = s.started;
  const std::filesystem::path csv = o.out_dir / "curve.csv";
  const bool fresh = !std::filesystem::exists(csv);
  std::ofstream curve(csv, std::ios::app);
  if (!curve) throw InputError(csv.string() + ": cannot open the learning curve for writing");
  if (fresh) curve << "update,episodes,robots,mean_reward,baseline,mean_uncovered,mean_overlap,lazy_share,grad_norm,episodes_per_s,elapsed_s\n";
  while (!stop && s.episodes < o.episodes) {
    if (o.max_seconds > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count() >= o.max_seconds) {
      break;
    }
    const BatchStats st = step();
    char line[256];
    std::snprintf(line, sizeof line, "%lld,%lld,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.2f,%.1f\n", st.update, st.episodes,
                  st.robots, st.mean_reward, st.baseline, st.mean_uncovered, st.mean_overlap, st.lazy_share, st.grad_norm,
                  st.episodes_per_second, st.elapsed_seconds);
    curve << line << std::flush;
    if (progress) progress(st);
    if (s.update % o.checkpoint_every == 0) {
      s.saveCheckpoint();
      policy::savePolicy(o.out_dir / "policy.bin", o.policy, s.params);
    }
  }
  s.saveCheckpoint();
  policy::savePolicy(o.out_dir / "policy.bin", o.policy, s.params);
  curve.close();
  plotCurve(csv, o.out_dir / "curve.svg");
}

namespace {

// The columns of curve.csv that the plot shows.
struct Curve {
  std::vector<double> x, reward, base;
  std::vector<int> robots;
};

Curve readCurve(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  Curve c;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::atof(cell.c_str()));
    if (v.size() < 5) continue;
    c.x.push_back(v[1]);
    c.robots.push_back(static_cast<int>(v[2]));
    c.reward.push_back(v[3]);
    c.base.push_back(v[4]);
  }
  return c;
}

}  // namespace

void plotCurve(const std::filesystem::path& csv, const std::filesystem::path& svg) {
  const Curve curve = readCurve(csv);
  const std::vector<double>& x = curve.x;
  const std::vector<double>& reward = curve.reward;
  const std::vector<int>& robots = curve.robots;
  const double w = 800, h = 400, left = 60, right = 20, top = 30, bottom = 40;
  double xmax = 1, ymin = 0;
  for (double v : x) xmax = std::max(xmax, v);
  for (double v : reward) ymin = std::min(ymin, v);
  ymin = std::floor(ymin);
  if (ymin >= 0) ymin = -1;
  const auto px = [&](double v) { return left + (w - left - right) * v / xmax; };
  const auto py = [&](double v) { return top + (h - top - bottom) * (v / ymin); };
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << left << "\" y=\"18\" font-size=\"14\">Team reward R_m per batch (grey), EMA baseline (blue); red ticks: curriculum adds a robot</text>\n";
  const auto label = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v == 0.0 ? 0.0 : v);
    return std::string(buf);
  };
  for (int k = 0; k <= 4; ++k) {
    const double v = std::round(ymin * k / 4.0);
    out << "<line x1=\"" << left << "\" x2=\"" << w - right << "\" y1=\"" << py(v) << "\" y2=\"" << py(v) << "\" stroke=\"#ddd\"/>"
        << "<text x=\"" << left - 6 << "\" y=\"" << py(v) + 4 << "\" text-anchor=\"end\">" << label(v) << "</text>\n";
    const double e = std::round(xmax * k / 4.0);
    out << "<text x=\"" << px(e) << "\" y=\"" << h - bottom + 14 << "\" text-anchor=\"middle\">" << label(e) << "</text>\n";
  }
  out << "<text x=\"" << (w / 2) << "\" y=\"" << h - 6 << "\" text-anchor=\"middle\">episodes</text>\n";
  const auto poly = [&](const std::vector<double>& ys, const char* colour, double width) {
    out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\" points=\"";
    for (std::size_t i = 0; i < x.size(); ++i) out << px(x[i]) << ',' << py(ys[i]) << ' ';
    out << "\"/>\n";
  };
  poly(reward, "#aaa", 0.8);
  poly(curve.base, "#1f77b4", 1.8);
  for (std::size_t i = 1; i < robots.size(); ++i) {
    if (robots[i] != robots[i - 1]) {
      out << "<line x1=\"" << px(x[i]) << "\" x2=\"" << px(x[i]) << "\" y1=\"" << top << "\" y2=\"" << h - bottom
          << "\" stroke=\"#d62728\" stroke-dasharray=\"3,3\"/><text x=\"" << px(x[i]) + 3 << "\" y=\"" << top + 12 << "\" fill=\"#d62728\">"
          << robots[i] << "</text>\n";
    }
  }
  out << "</svg>\n";
  std::ofstream(svg) << out.str();
}

}  // namespace dodge::train
