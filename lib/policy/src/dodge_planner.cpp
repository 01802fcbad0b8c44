#include "dodge/policy/dodge_planner.hpp"

#include <numeric>
#include <string>

#include "dodge/core/error.hpp"
#include "dodge/core/yaml_support.hpp"

namespace dodge::policy {

DodgePlanner::DodgePlanner(DodgeOptions options)
    : options_(std::move(options)), policy_(loadPolicy(options_.policy.empty() ? defaultPolicyPath() : options_.policy)) {
  if (options_.threads < 1) throw UsageError("threads: expected at least 1, found " + std::to_string(options_.threads));
  if (options_.gamma) policy_.config.gamma = *options_.gamma;
  if (options_.lookahead_side) policy_.config.lookahead_side = *options_.lookahead_side;
  if (options_.lookahead) {
    policy_.config.lookahead = *options_.lookahead;
    policy_.config.lookahead_side = 0;
  }
  if (options_.guide_held) policy_.config.guide_held = *options_.guide_held;
  if (options_.turn_order) policy_.config.turn_order = *options_.turn_order;
  if (options_.lazy_with_free) policy_.config.lazy_with_free = *options_.lazy_with_free;
}

int DodgePlanner::blockSize(const plan::Problem& problem) const {
  if (problem.grid == nullptr) throw PlanningError("plan: no grid given");
  return plan::chooseBlockSize(*problem.grid, static_cast<int>(problem.starts.size()), options_.block);
}

DodgePlanner::Detail DodgePlanner::planDetail(const plan::Problem& problem,
                                              const std::function<void(int, int)>& progress) const {
  if (problem.grid == nullptr) throw PlanningError("plan: no grid given");
  const int m = static_cast<int>(problem.starts.size());
  Detail out;
  out.block = blockSize(problem);
  // On blocks the environment checks the coarse problem only; the cells' own checks come first.
  if (out.block > 1) plan::validateProblem(problem);
  const plan::BlockGrid blocks(*problem.grid, out.block);
  // Block size 1 plans on the grid itself, exactly as the cell-level planner always has.
  const map::CellGrid& grid = out.block == 1 ? *problem.grid : blocks.coarse();
  std::vector<map::CellId> starts = out.block == 1 ? problem.starts : blocks.blocksOf(problem.starts);
  std::vector<int> ids(static_cast<std::size_t>(m));
  std::iota(ids.begin(), ids.end(), 0);
  EnvConfig env_config = policy_.config.envConfig(false);
  env_config.shared_starts = out.block > 1;
  env_config.wide_teams = true;  // beyond C_l robots: each sees its nearest peers (environment.hpp)
  CoverageEnv env(grid, std::move(starts), ids, env_config);
  EpisodeRunner<float> runner(policy_.config);
  runner.net().setThreads(options_.threads);
  Rng rng(problem.seed);
  HorizonReport& h = out.horizon;
  h.horizon = env.horizon();
  h.uncovered = env.uncovered();
  // A lazy choice changes no cell, so whether its robot had a free candidate can be read after it.
  int robot = env.currentRobot();  // who acts next, and what it holds before its choice
  std::size_t held = env.chosen(robot).size();
  int overlap = env.overlap();
  int round = env.round();
  std::function<void(const CoverageEnv&)> after = [&](const CoverageEnv& e) {
    if (round <= h.horizon) {
      if (e.chosen(robot).size() == held) {
        ++(e.freeCandidates(robot) > 0 ? h.lazy_free : h.lazy_enclosed);
      } else {
        ++h.claims;
        if (e.overlap() > overlap) ++h.overlap_claims;
      }
      if (e.round() > h.horizon || e.done()) h.uncovered = e.uncovered();
    }
    overlap = e.overlap();
    if (!e.done()) {
      robot = e.currentRobot();
      held = e.chosen(robot).size();
    }
    round = e.round();
    if (progress) progress(e.uncovered(), e.grid().freeCount());
  };
  runner.play(policy_.params, env, options_.sample ? Decoding::kSample : Decoding::kGreedy, &rng, false, after);
  out.coarse = env.partition();
  if (out.block == 1) {
    out.chosen = out.coarse;
  } else {
    plan::Projection projected = plan::projectBlocks(blocks, problem.starts, out.coarse);
    out.chosen = std::move(projected.partition);
    out.handed_over = projected.handed_over;
  }
  out.partition = out.chosen;
  out.post = plan::runPostPass(*problem.grid, problem.starts, out.partition, options_.post_pass);
  return out;
}

plan::Partition DodgePlanner::plan(const plan::Problem& problem) const { return planDetail(problem).partition; }

int parseBlockSize(const std::string& text, const std::string& field) {
  if (text == "auto") return 0;
  const auto v = detail::parseNumber(text);
  if (!v || *v < 1 || *v > 4096 || *v != static_cast<double>(static_cast<int>(*v))) {
    throw UsageError(field + ": expected auto or a whole number of cells in [1, 4096], found '" + text + "'");
  }
  return static_cast<int>(*v);
}

namespace {

// A yes|no option: nullopt when it is not given.
std::optional<bool> yesNo(const plan::OptionValues& values, const std::string& name) {
  const auto v = values.text(name);
  if (!v) return std::nullopt;
  if (*v != "yes" && *v != "no") throw UsageError(name + ": expected yes or no, found '" + *v + "'");
  return *v == "yes";
}

}  // namespace

void registerDodgePlanner(plan::PlannerRegistry& registry) {
  using Kind = plan::OptionSpec::Kind;
  plan::PlannerInfo info;
  info.name = "dodge";
  info.summary = "DODGE: the learned policy, robots expanding their subareas round by round";
  info.options = {
      {"policy", Kind::kText, "FILE", {"trained policy (default configs/policy/dodge.policy,", "or $DODGE_POLICY)"}},
      {"sample", Kind::kSwitch, "", {"sample actions (seeded by the plan's seed) instead of greedy"}},
      {"threads", Kind::kInteger, "T", {"threads per decision (default 1); the plan does not", "depend on it"}, 1, 1024},
      {"keep-overlap",
       Kind::kSwitch,
       "",
       {"keep cells the policy claimed twice in every holder", "(default: each is kept in one subarea where the others stay",
        "connected without it)"}},
      {"gamma", Kind::kText, "G", {"gamma of heuristic guidance, eq. (10), in [0, 1]", "(default: the policy file's)"}},
      {"lookahead",
       Kind::kInteger,
       "F",
       {"f of heuristic guidance, eq. (10): potential nodes within F", "steps (default: the policy file's)"},
       0,
       64},
      {"lookahead-side",
       Kind::kInteger,
       "S",
       {"f from the map instead: the planning grid's longer side / S,", "rounded; 0: the fixed f (default: the policy file's)"},
       0,
       4096},
      {"guide-held",
       Kind::kText,
       "yes|no",
       {"heuristic guidance also on candidates another robot holds", "(default: the policy file's; format 1 files: yes)"}},
      {"lazy-with-free",
       Kind::kText,
       "yes|no",
       {"whether a robot with a candidate nobody holds may choose the lazy node", "(no: it claims one; default: the policy file's; before format 5: yes)"}},
      {"turn-order",
       Kind::kText,
       "O",
       {"who acts next within a round: ids (the paper's order) or", "fewest-free (fewest free candidates first; default: the",
        "policy file's)"}},
      {"block",
       Kind::kText,
       "auto|N",
       {"plan on blocks of N x N cells, projected onto cells after", "(default auto: the smallest N with at most " +
        std::to_string(plan::kAutoBlockNodes) + " blocks,", "or " + std::to_string(plan::kAutoBlocksPerRobot) + " per robot for larger teams; 1: cell level)"}},
      {"no-balance",
       Kind::kSwitch,
       "",
       {"leave the subareas as large as the policy made them", "(default: border cells move from larger to smaller",
        "neighbouring subareas until the sizes are even)"}},
  };
  info.make = [](const plan::OptionValues& values) {
    DodgeOptions o;
    o.policy = values.text("policy").value_or("");
    o.sample = values.has("sample");
    o.post_pass.trim = !values.has("keep-overlap");
    o.post_pass.balance = !values.has("no-balance");
    o.threads = static_cast<int>(values.integer("threads").value_or(1));
    if (const auto g = values.text("gamma")) {
      const auto v = detail::parseNumber(*g);
      if (!v || *v < 0.0 || *v > 1.0) throw UsageError("gamma: expected a number in [0, 1], found '" + *g + "'");
      o.gamma = *v;
    }
    if (const auto f = values.integer("lookahead")) o.lookahead = static_cast<int>(*f);
    if (const auto s = values.integer("lookahead-side")) o.lookahead_side = static_cast<int>(*s);
    if (const auto t = values.text("turn-order")) o.turn_order = parseTurnOrder(*t, "turn-order");
    if (const auto b = values.text("block")) o.block = parseBlockSize(*b, "block");
    o.guide_held = yesNo(values, "guide-held");
    o.lazy_with_free = yesNo(values, "lazy-with-free");
    return std::make_unique<DodgePlanner>(std::move(o));
  };
  registry.add(std::move(info));
}

}  // namespace dodge::policy
