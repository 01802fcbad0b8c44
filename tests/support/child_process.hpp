#pragma once
// Processes started by multi-process tests, each owned by an object that kills (SIGKILL) and
// reaps it, and anything it started, when it goes, so a failing assertion never leaves a daemon
// running. Output (stdout and stderr together) goes to a log file that the test prints when it
// fails.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace dodge::testing_support {

class ChildProcess {
 public:
  // Starts argv[0] with the arguments argv[1..], this process's environment plus `env`
  // ("NAME=value" entries, which win), output appended to `log_file`.
  ChildProcess(std::vector<std::string> argv, std::filesystem::path log_file, const std::vector<std::string>& env = {})
      : argv_(std::move(argv)), log_file_(std::move(log_file)) {
    std::vector<std::string> environment;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry = *e;
      const auto name = entry.substr(0, entry.find('=') + 1);
      bool overridden = false;
      for (const auto& mine : env) overridden = overridden || mine.starts_with(name);
      if (!overridden) environment.push_back(entry);
    }
    environment.insert(environment.end(), env.begin(), env.end());
    std::vector<char*> args;
    for (auto& a : argv_) args.push_back(a.data());
    args.push_back(nullptr);
    std::vector<char*> envp;
    for (auto& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_file_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    // A process group of its own, led by the child: whatever it starts (a launch script's
    // daemons, a browser's renderers) goes with it when the test ends.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    const int rc = posix_spawn(&pid_, args[0], &actions, &attributes, args.data(), envp.data());
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("ChildProcess: cannot start " + argv_[0] + ": error " + std::to_string(rc));
  }
  // Kills (SIGKILL) and reaps it if it still runs, and kills what is left of its process group
  // either way (processes it started that outlived it).
  ~ChildProcess() {
    if (!status_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    ::kill(-pid_, SIGKILL);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const {
    if (!status_) ::kill(pid_, sig);
  }
  // The exit status once it has exited (128 + N when killed by signal N), else nullopt.
  std::optional<int> poll() {
    if (status_) return status_;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return status_;
  }
  // Waits up to `timeout` for it to exit; nullopt when it is still running.
  std::optional<int> waitFor(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!poll() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return status_;
  }
  // What it has written so far.
  std::string output() const {
    std::ifstream in(log_file_);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  const std::string& program() const { return argv_[0]; }

 private:
  std::vector<std::string> argv_;
  std::filesystem::path log_file_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace dodge::testing_support
