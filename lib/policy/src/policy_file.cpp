#include "dodge/policy/policy_file.hpp"

#include <bit>
#include <cmath>
#include <cstdlib>

#include "dodge/core/error.hpp"
#include "dodge/map/terrain.hpp"
#include "dodge/policy/decision_step.hpp"

namespace dodge::policy {
namespace {

// The fixed scenario of the test vectors, and how many decisions are checked.
constexpr int kTestRows = 6;
constexpr int kTestCols = 7;
constexpr std::uint64_t kTestSeed = 20240601;
constexpr int kTestRobots = 3;
constexpr int kTestDecisions = 6;
constexpr float kTestTolerance = 2e-4F;  // float rounding differs between vector ISAs

std::string shapeText(const std::vector<int>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

struct Replay {
  std::vector<float> probs;  // kTestDecisions rows of the first probabilities (padded with -1)
  std::vector<float> actions;
};

constexpr int kProbsPerDecision = 8;

// Plays the test scenario greedily, or along `forced` actions when given, and records the first
// decisions' probabilities.
Replay replay(const PolicyConfig& config, const PolicyParams<float>& params, const std::vector<float>* forced) {
  const map::Terrain t = map::generateTerrain({kTestRows, kTestCols, kTestSeed, kTestRobots});
  std::vector<int> ids;
  for (int k = 0; k < kTestRobots; ++k) ids.push_back((5 * k + 2) % config.max_robots);
  CoverageEnv env(t.grid, t.starts, ids, config.envConfig(false));
  DecisionStep<float> step(config);
  Observation<float> obs;
  std::vector<LstmState<float>> state(static_cast<std::size_t>(kTestRobots));
  SubareaStep<float> next;
  const auto feedNode = [&](int robot, int node) {
    auto& s = state[static_cast<std::size_t>(robot)];
    step.feed(params, env, robot, node, s, next);
    s = next.state;
  };
  for (int r = 0; r < kTestRobots; ++r) {
    state[static_cast<std::size_t>(r)].reset(config.d);
    feedNode(r, env.start(r));
  }
  const ForcedExpansion never(false);  // the vectors were recorded without the rule
  Replay out;
  for (int d = 0; d < kTestDecisions && !env.done(); ++d) {
    const int robot = env.currentRobot();
    const RowVectorIn<float> query = state[static_cast<std::size_t>(robot)].c;
    int action = 0;
    if (forced != nullptr) {
      step.evaluate(params, env, robot, query, obs);
      action = static_cast<int>((*forced)[static_cast<std::size_t>(d)]);
      if (action < 0 || action >= obs.actions()) action = obs.lazyAction();
    } else {
      action = step.decide(params, env, robot, query, never, Decoding::kGreedy, nullptr, obs);
    }
    const auto p = step.probs();
    for (int k = 0; k < kProbsPerDecision; ++k) out.probs.push_back(k < p.size() ? p(k) : -1.0F);
    out.actions.push_back(static_cast<float>(action));
    const int node = obs.node(action, env.lazyNode());
    env.step(node);
    feedNode(robot, node);
  }
  return out;
}

std::int64_t doubleBits(double v) { return std::bit_cast<std::int64_t>(v); }
double bitsDouble(std::int64_t v) { return std::bit_cast<double>(v); }

std::int64_t field(const TensorFile& file, const std::string& name, const std::string& source) {
  const auto it = file.fields.find(name);
  if (it == file.fields.end()) throw InputError(source + ": field '" + name + "': expected it in the policy header, found nothing");
  return it->second;
}

int intField(const TensorFile& file, const std::string& name, const std::string& source, int lo, int hi) {
  const auto v = field(file, name, source);
  if (v < lo || v > hi) {
    throw InputError(source + ": field '" + name + "': expected " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", found " + std::to_string(v));
  }
  return static_cast<int>(v);
}

}  // namespace

std::vector<Tensor> paramsToTensors(const PolicyParams<float>& params, const std::string& prefix) {
  std::vector<Tensor> out;
  params.forEachTensor([&](const std::string& name, const float* data, std::size_t n, const std::vector<int>& shape) {
    out.push_back({prefix + name, shape, std::vector<float>(data, data + n)});
  });
  return out;
}

void tensorsToParams(const TensorFile& file, const std::string& prefix, const std::string& source,
                     PolicyParams<float>& params) {
  params.forEachTensor([&](const std::string& name, float* data, std::size_t n, const std::vector<int>& shape) {
    const Tensor* t = nullptr;
    for (const Tensor& candidate : file.tensors) {
      if (candidate.name == prefix + name) t = &candidate;
    }
    if (t == nullptr) throw InputError(source + ": tensor '" + prefix + name + "': expected shape " + shapeText(shape) + ", found no such tensor");
    if (t->shape != shape) {
      throw InputError(source + ": tensor '" + prefix + name + "': expected shape " + shapeText(shape) + ", found " + shapeText(t->shape));
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(t->data[i])) throw InputError(source + ": tensor '" + prefix + name + "': value " + std::to_string(i) + " is not finite");
    }
    std::copy(t->data.begin(), t->data.end(), data);
    (void)n;
  });
}

TensorFile encodePolicy(const PolicyConfig& config, const PolicyParams<float>& params) {
  TensorFile file;
  file.fields = {{"kind", 1},
                 {"d", config.d},
                 {"d_ff", config.d_ff},
                 {"blocks", config.blocks},
                 {"max_robots", config.max_robots},
                 {"use_apf", config.use_apf ? 1 : 0},
                 {"use_hg", config.use_hg ? 1 : 0},
                 {"gamma_bits", doubleBits(config.gamma)},
                 {"lookahead", config.lookahead},
                 {"lookahead_side", config.lookahead_side},
                 {"format", kPolicyFormat},
                 {"guide_held", config.guide_held ? 1 : 0},
                 {"turn_order", static_cast<int>(config.turn_order)},
                 {"lazy_with_free", config.lazy_with_free ? 1 : 0}};
  file.tensors = paramsToTensors(params, "");
  const Replay r = replay(config, params, nullptr);
  const int decisions = static_cast<int>(r.actions.size());
  file.tests = {{"test.probs", {decisions, kProbsPerDecision}, r.probs}, {"test.actions", {decisions}, r.actions}};
  return file;
}

void savePolicy(const std::filesystem::path& path, const PolicyConfig& config, const PolicyParams<float>& params) {
  writeTensorFile(path, encodePolicy(config, params));
}

LoadedPolicy decodePolicy(const TensorFile& file, const std::string& source) {
  if (field(file, "kind", source) != 1) {
    throw InputError(source + ": field 'kind': expected 1 (a trained policy), found " + std::to_string(field(file, "kind", source)) +
                     "\nhint: a training checkpoint is not a policy; a training run writes its policy beside it, as policy.bin");
  }
  LoadedPolicy out;
  out.source = source;
  PolicyConfig& c = out.config;
  c.d = intField(file, "d", source, 1, 4096);
  c.d_ff = intField(file, "d_ff", source, 1, 16384);
  c.blocks = intField(file, "blocks", source, 1, 64);
  c.max_robots = intField(file, "max_robots", source, 1, 1024);
  c.use_apf = intField(file, "use_apf", source, 0, 1) == 1;
  c.use_hg = intField(file, "use_hg", source, 0, 1) == 1;
  c.gamma = bitsDouble(field(file, "gamma_bits", source));
  if (!(c.gamma >= 0.0 && c.gamma <= 1.0)) throw InputError(source + ": field 'gamma': expected a value in [0, 1], found " + std::to_string(c.gamma));
  c.lookahead = intField(file, "lookahead", source, 0, 64);
  // Format 1 files carry no format field: they guided every candidate.
  const int format = file.fields.contains("format") ? intField(file, "format", source, 1, kPolicyFormat) : 1;
  c.guide_held = format >= 2 ? intField(file, "guide_held", source, 0, 1) == 1 : true;
  c.lookahead_side = format >= 3 ? intField(file, "lookahead_side", source, 0, 4096) : 0;
  c.turn_order = format >= 4 ? static_cast<TurnOrder>(intField(file, "turn_order", source, 0, 1)) : TurnOrder::kIds;
  c.lazy_with_free = format >= 5 ? intField(file, "lazy_with_free", source, 0, 1) == 1 : true;
  out.params.resize(c);
  tensorsToParams(file, "", source, out.params);
  std::size_t expected = 0;
  out.params.forEachTensor([&](const std::string&, const float*, std::size_t, const std::vector<int>&) { ++expected; });
  if (file.tensors.size() != expected) {
    throw InputError(source + ": tensors: expected " + std::to_string(expected) + ", found " + std::to_string(file.tensors.size()));
  }

  const Tensor* probs = nullptr;
  const Tensor* actions = nullptr;
  for (const Tensor& t : file.tests) {
    if (t.name == "test.probs") probs = &t;
    if (t.name == "test.actions") actions = &t;
  }
  if (probs == nullptr || actions == nullptr) throw InputError(source + ": test vectors: expected test.probs and test.actions, found them missing");
  const Replay r = replay(c, out.params, &actions->data);
  if (r.probs.size() != probs->data.size()) {
    throw InputError(source + ": test vectors: expected " + std::to_string(probs->data.size() / kProbsPerDecision) +
                     " decisions, found " + std::to_string(r.probs.size() / kProbsPerDecision));
  }
  for (std::size_t i = 0; i < r.probs.size(); ++i) {
    if (std::abs(r.probs[i] - probs->data[i]) > kTestTolerance) {
      throw InputError(source + ": test vectors: decision " + std::to_string(i / kProbsPerDecision) + ", action " +
                       std::to_string(i % kProbsPerDecision) + ": expected probability " + std::to_string(probs->data[i]) +
                       ", found " + std::to_string(r.probs[i]) +
                       "\nhint: the weights do not reproduce what they were saved with (corrupt or edited file)");
    }
  }
  return out;
}

LoadedPolicy loadPolicy(const std::filesystem::path& path) { return decodePolicy(readTensorFile(path), path.string()); }

}  // namespace dodge::policy
