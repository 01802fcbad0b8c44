// dodge train: REINFORCE training of the DODGE policy, resumable, with progress on stderr.
#include <chrono>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <utility>

#include "dodge/core/args.hpp"
#include "commands.hpp"
#include "dodge/cli/cli.hpp"
#include "dodge/core/error.hpp"
#include "dodge/policy/policy_file.hpp"
#include "dodge/train/trainer.hpp"

namespace dodge::cli::detail {
namespace {

constexpr const char* kTrainHelp =
    "usage: dodge train [--out DIR] [--episodes N] [--seconds S] [options]\n"
    "\n"
    "Trains the DODGE policy with REINFORCE (paper, section V): 9x9 and 10x10-cell terrains,\n"
    "3 to 8 robots by curriculum, ids drawn in [0, 20). Resumes from DIR/checkpoint.bin when it\n"
    "exists; writes DIR/curve.csv, DIR/curve.svg and DIR/policy.bin. Ctrl-C stops cleanly.\n"
    "\n"
    "options:\n"
    "  --out DIR             run folder (default train-out)\n"
    "  --episodes N          stop when the run has played N episodes (default 100000)\n"
    "  --seconds S           stop after S seconds in this process (default: no limit)\n"
    "  --seed S              run seed (default 1); same seed and threads, same run\n"
    "  --threads N           worker threads (default: one per core)\n"
    "  --batch N             episodes per update (default 32)\n"
    "  --lr X                Adam learning rate (default 3e-4)\n"
    "  --beta X              baseline decay (default 0.9)\n"
    "  --group K             play each terrain K times; an episode's baseline is the mean of\n"
    "                        the other K - 1 (default 1: the EMA baseline); divides --batch;\n"
    "                        may change when resuming\n"
    "  --clip X              gradient-norm clip, 0 for none (default 5)\n"
    "  --all-robots-learn    every robot learns from each episode (default: as the paper, a\n"
    "                        random half of them in teams of more than five); may change\n"
    "                        when resuming\n"
    "  --reward R            what an episode scores: horizon (default, the paper's eq. 4:\n"
    "                        cells uncovered and held twice after N rounds) or largest (it\n"
    "                        goes on to full coverage as a deployment does and scores the\n"
    "                        largest subarea's excess over coverable / m, and cells held\n"
    "                        twice); may change when resuming\n"
    "  --teacher T           what the policy learns from: none (default, REINFORCE on the\n"
    "                        reward) or balanced (imitation of its own episode's subareas\n"
    "                        after the trim and balance passes; episodes scored as with\n"
    "                        --reward largest); may change when resuming\n"
    "  --teacher-weight W    with --teacher balanced, what an episode's labels weigh:\n"
    "                        uniform (default) or excess (its largest subarea's excess\n"
    "                        over coverable / m plus cells held twice, at least 1); may\n"
    "                        change when resuming\n"
    "  --threshold X         add a robot when the baseline reaches -X * coverable cells (0.05)\n"
    "  --stage-episodes N    also add a robot after N episodes in a stage (default 20000)\n"
    "  --min-robots N        first curriculum stage (default 3)\n"
    "  --max-robots N        last curriculum stage (default 8)\n"
    "  --no-curriculum       always --max-robots robots\n"
    "  --mix-sizes           each batch draws its team size from --min-robots to the current\n"
    "                        stage (a baseline per size), so larger teams do not unlearn\n"
    "                        smaller ones; may be switched on when resuming\n"
    "  --map-sizes A,B       square training map sizes in cells (default 9,10)\n"
    "  --no-apf              ablation: no artificial potential field feature\n"
    "  --no-hg               ablation: no heuristic guidance\n"
    "  --gamma X             gamma of heuristic guidance, eq. (10) (default 0.2)\n"
    "  --lookahead F         f of heuristic guidance, eq. (10): potential nodes within F\n"
    "                        steps (default 2, as the paper); may change when resuming\n"
    "  --lookahead-side S    f from each map instead: its longer side / S, rounded (default\n"
    "                        0: the fixed f); may change when resuming\n"
    "  --guide-held          heuristic guidance also on candidates another robot holds (as the\n"
    "                        paper and policy format 1; default: those keep their own score)\n"
    "  --turn-order O        who acts next within a round: ids (default, the paper's order) or\n"
    "                        fewest-free (the robot with the fewest free candidates first)\n"
    "  --no-lazy-with-free   a robot with a candidate nobody holds claims one (the lazy node\n"
    "                        only for a robot with none; default: open to every robot, as the\n"
    "                        paper); may change when resuming\n"
    "  --export FILE         also copy the final policy to FILE\n"
    "  --help                this text\n";

// The value of a two-way option, `fallback` when it is not given.
template <typename E>
E choice(const Args& args, const std::string& option, std::pair<const char*, E> a, std::pair<const char*, E> b,
         E fallback) {
  const auto v = args.value(option);
  if (!v) return fallback;
  if (*v == a.first) return a.second;
  if (*v == b.first) return b.second;
  throw UsageError("dodge train: " + option + ": expected " + a.first + " or " + b.first + ", found '" + *v + "'");
}

std::vector<int> sizes(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const int v = std::stoi(item, &used);
      if (used == item.size() && v >= 2 && v <= 200) {
        out.push_back(v);
        continue;
      }
    } catch (const std::exception&) {
    }
    throw UsageError("dodge train: --map-sizes: expected sizes 2 to 200 separated by commas, found '" + item + "'");
  }
  return out;
}


}  // namespace

int trainCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err) {
  const Args args("dodge train", argv,
                  {"--out", "--episodes", "--seconds", "--seed", "--threads", "--batch", "--lr", "--beta", "--threshold",
                   "--min-robots", "--max-robots", "--stage-episodes", "--map-sizes", "--export", "--gamma",
                   "--lookahead", "--lookahead-side", "--group", "--clip", "--reward", "--turn-order", "--teacher",
                   "--teacher-weight"},
                  {"--help", "--no-curriculum", "--mix-sizes", "--all-robots-learn", "--no-apf", "--no-hg", "--guide-held",
                   "--no-lazy-with-free"});
  if (args.has("--help")) {
    out << kTrainHelp;
    return 0;
  }
  train::TrainOptions o;
  o.out_dir = args.valueOr("--out", "train-out");
  o.episodes = args.integer("--episodes", 1, 1LL << 40, o.episodes);
  o.max_seconds = args.number("--seconds", 0, 1e9, 0);
  o.seed = static_cast<std::uint64_t>(args.integer("--seed", 0, 1LL << 62, 1));
  o.threads = static_cast<int>(args.integer("--threads", 1, 256, 0));
  o.batch = static_cast<int>(args.integer("--batch", 1, 100000, o.batch));
  o.learning_rate = args.number("--lr", 0, 1, o.learning_rate);
  o.beta = args.number("--beta", 0, 1, o.beta);
  o.advance_threshold = args.number("--threshold", 0, 1, o.advance_threshold);
  o.min_robots = static_cast<int>(args.integer("--min-robots", 1, 20, o.min_robots));
  o.max_robots = static_cast<int>(args.integer("--max-robots", 1, 20, o.max_robots));
  o.stage_episodes = args.integer("--stage-episodes", 0, 1LL << 40, o.stage_episodes);
  o.curriculum = !args.has("--no-curriculum");
  o.mix_sizes = args.has("--mix-sizes");
  o.group = static_cast<int>(args.integer("--group", 1, 100000, o.group));
  o.clip_norm = args.number("--clip", 0, 1e9, o.clip_norm);
  o.all_robots_learn = args.has("--all-robots-learn");
  if (const auto s = args.value("--map-sizes")) o.map_sizes = sizes(*s);
  o.reward = choice(args, "--reward", {"horizon", train::Reward::kHorizon}, {"largest", train::Reward::kLargest}, o.reward);
  o.teacher = choice(args, "--teacher", {"none", train::Teacher::kNone}, {"balanced", train::Teacher::kBalanced}, o.teacher);
  o.teacher_weight = choice(args, "--teacher-weight", {"uniform", train::TeacherWeight::kUniform},
                            {"excess", train::TeacherWeight::kExcess}, o.teacher_weight);
  o.policy.use_apf = !args.has("--no-apf");
  o.policy.use_hg = !args.has("--no-hg");
  o.policy.gamma = args.number("--gamma", 0, 1, o.policy.gamma);
  o.policy.lookahead = static_cast<int>(args.integer("--lookahead", 0, 64, o.policy.lookahead));
  o.policy.lookahead_side = static_cast<int>(args.integer("--lookahead-side", 0, 4096, 0));
  o.policy.guide_held = args.has("--guide-held");
  o.policy.lazy_with_free = !args.has("--no-lazy-with-free");
  if (const auto t = args.value("--turn-order")) o.policy.turn_order = policy::parseTurnOrder(*t, "dodge train: --turn-order");

  train::Trainer trainer(o);
  const long long start_episodes = trainer.episodes();
  err << "dodge train: " << o.out_dir.string() << ": " << (start_episodes > 0 ? "resuming at episode " : "starting at episode ")
      << start_episodes << ", target " << o.episodes << ", " << trainer.params().valueCount() << " parameters\n";
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0 - std::chrono::seconds(10);
  trainer.run(stopRequested(), [&](const train::BatchStats& st) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print < std::chrono::seconds(5)) return;
    last_print = now;
    const double session = std::chrono::duration<double>(now - t0).count();
    const double rate = static_cast<double>(st.episodes - start_episodes) / std::max(session, 1e-9);
    const double eta = rate > 0 ? static_cast<double>(o.episodes - st.episodes) / rate : 0;
    char line[256];
    std::snprintf(line, sizeof line,
                  "episodes %lld/%lld  robots %d  %.1f ep/s  reward %.2f  baseline %.2f  uncovered %.2f  overlap %.2f  "
                  "lazy %.0f%%  ETA %s\n",
                  st.episodes, o.episodes, st.robots, rate, st.mean_reward, st.baseline, st.mean_uncovered, st.mean_overlap,
                  100 * st.lazy_share, formatDuration(eta).c_str());
    err << line << std::flush;
  });
  err << "dodge train: stopped at episode " << trainer.episodes() << "; wrote " << (o.out_dir / "policy.bin").string() << '\n';
  if (const auto path = args.value("--export")) {
    policy::savePolicy(*path, o.policy, trainer.params());
    out << "wrote " << *path << '\n';
  }
  return 0;
}

}  // namespace dodge::cli::detail
