// `dodge` as a process: Ctrl-C (SIGINT) and SIGTERM end a long plan or bench at once; training
// stops at its next batch with a checkpoint written.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "temp_dir.hpp"

namespace {

using dodge::testing_support::ChildProcess;
using dodge::testing_support::TempDir;
using namespace std::chrono_literals;

class DodgeSignals : public testing::TestWithParam<int> {};

// Starts `dodge ARGS...`, which would run for minutes, signals it after a second and expects it
// to be ended by that signal within seconds.
void expectEndedAtOnce(const std::vector<std::string>& args, int sig, const TempDir& dir) {
  std::vector<std::string> argv{DODGE_CLI_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess dodge(argv, dir.path() / "dodge.log");
  std::this_thread::sleep_for(1s);
  ASSERT_FALSE(dodge.poll()) << dodge.output();
  dodge.signal(sig);
  const auto status = dodge.waitFor(10s);
  ASSERT_TRUE(status) << args.front() << ": still running 10 s after signal " << sig;
  EXPECT_EQ(*status, 128 + sig) << dodge.output();
}

// A 49x49 learned plan at cell level on one thread takes minutes, a bench of them longer.
TEST_P(DodgeSignals, EndALongPlanOrBenchAtOnce) {
  const TempDir dir;
  expectEndedAtOnce({"plan", "--terrain", "49x49:1", "--robots", "8", "--planner", "dodge", "--threads", "1", "--block", "1"},
                    GetParam(), dir);
  expectEndedAtOnce({"bench", "table1", "--runs", "2", "--planners", "dodge", "--threads", "1", "--block", "1", "--out",
                     (dir.path() / "bench").string()},
                    GetParam(), dir);
}

// Training catches the signal, finishes the batch in hand, writes its checkpoint and exits 0.
TEST_P(DodgeSignals, StopTrainingWithACheckpoint) {
  const TempDir dir;
  ChildProcess train({DODGE_CLI_BIN, "train", "--out", (dir.path() / "run").string(), "--episodes", "100000000", "--threads", "1"},
                     dir.path() / "train.log");
  std::this_thread::sleep_for(2s);
  ASSERT_FALSE(train.poll()) << train.output();
  train.signal(GetParam());
  const auto status = train.waitFor(30s);
  ASSERT_TRUE(status) << "still training 30 s after signal " << GetParam();
  EXPECT_EQ(*status, 0) << train.output();
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "run" / "checkpoint.bin")) << train.output();
}

INSTANTIATE_TEST_SUITE_P(Signals, DodgeSignals, testing::Values(SIGINT, SIGTERM),
                         [](const testing::TestParamInfo<int>& p) { return p.param == SIGINT ? "Interrupt" : "Terminate"; });

}  // namespace
