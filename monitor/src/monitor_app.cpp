#include "dodge/monitor/monitor_app.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <variant>

#include "dodge/agent/dds_node.hpp"
#include "dodge/agent/timed_log.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/core/args.hpp"
#include "dodge/core/error.hpp"
#include "dodge/monitor/fleet_view.hpp"
#include "dodge/monitor/http_view.hpp"
#include "dodge/monitor/live_state.hpp"
#include "dodge/monitor/report.hpp"
#include "dodge/monitor/verdict.hpp"
#include "dodge/monitor/terminal_view.hpp"

namespace dodge::monitor {

const char* const kMonitorUsage =
    "usage: dodge-monitor --mission FILE [--domain D] [--out DIR] [--timeout S] [--view MODE]\n"
    "                     [--dds-profile FILE] [--http [ADDR:]PORT]\n"
    "\n"
    "Watches the fleet of a mission over DDS: who is alive, what each robot planned, how far it\n"
    "has driven, coverage, overlap, ratio and whether the robots' replicas agree. Publishes\n"
    "rt/dodge/coverage and, when the mission ends, writes DIR/report.json and DIR/report.svg.\n"
    "\n"
    "options:\n"
    "  --mission FILE      the fleet's mission file\n"
    "  --domain D          DDS domain id, 0..232 (default 0)\n"
    "  --out DIR           where the report goes (default out)\n"
    "  --timeout S         give up after S seconds (default 600)\n"
    "  --view MODE         tty (full-screen view), plain (a status line a second), none, or auto\n"
    "                      (tty when standard output is a terminal, else plain; the default)\n"
    "  --dds-profile FILE  Fast DDS XML profile (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else\n"
    "                      the loopback-only configs/dds/loopback.xml)\n"
    "  --http [ADDR:]PORT  also serve a live view to browsers at http://ADDR:PORT/ (ADDR\n"
    "                      127.0.0.1 when left out; read-only; the page fetches nothing else)\n"
    "  --help              this text\n"
    "\n"
    "exit status: 0 every free mini-cell covered and every robot finished; 1 timeout, or the\n"
    "fleet fell silent first; 2 bad command line; 128+N stopped by signal N.\n";

std::optional<MonitorOptions> parseMonitorArgs(const std::vector<std::string>& argv) {
  const Args args("dodge-monitor", argv, {"--mission", "--domain", "--out", "--timeout", "--view", "--dds-profile", "--http"},
                  {"--help"});
  if (args.has("--help")) return std::nullopt;
  MonitorOptions o;
  const auto mission = args.value("--mission");
  if (!mission) throw UsageError("dodge-monitor: --mission: expected a mission file, found nothing\nhint: dodge-monitor --help");
  o.mission = *mission;
  o.domain = static_cast<int>(args.integer("--domain", 0, 232, 0));
  o.out_dir = args.valueOr("--out", "out");
  o.timeout_s = static_cast<int>(args.integer("--timeout", 1, 86400, 600));
  if (const auto p = args.value("--dds-profile")) o.dds_profile = *p;
  if (const auto h = args.value("--http")) {
    parseHttpAddress(*h);  // refused here, before any DDS, when malformed
    o.http = *h;
  }
  const std::string view = args.valueOr("--view", "auto");
  if (view == "auto") o.view = ViewMode::automatic;
  else if (view == "tty") o.view = ViewMode::tty;
  else if (view == "plain") o.view = ViewMode::plain;
  else if (view == "none") o.view = ViewMode::none;
  else throw UsageError("dodge-monitor: --view: expected tty, plain, none or auto, found '" + view + "'");
  return o;
}

namespace {

TerminalStyle terminalStyle() {
  TerminalStyle style;
  winsize size{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) {
    style.columns = size.ws_col;
    style.rows = size.ws_row;
  }
  return style;
}

// Every robot was heard and all of them have been silent (or left) for the dead-peer timeout,
// and nothing arrived for a heartbeat period: a robot's last progress and its leaving beat come
// on different topics, so the beat can be taken in first.
bool fleetGone(const FleetView& view, Clock::time_point now, std::chrono::milliseconds quiet) {
  for (const RobotView& r : view.robots()) {
    if (!r.heard) return false;
    if (!r.dead && view.alive(r, now) && r.state != agent::heartbeat_state::kLeaving) return false;
  }
  return !view.lastAccepted() || now - *view.lastAccepted() >= quiet;
}

// Hands each received message to the view's handler of its type (the monitor reads no choices
// and no acks).
void feed(FleetView& view, const std::vector<agent::Message>& inbox, Clock::time_point now) {
  for (const agent::Message& m : inbox) {
    std::visit(
        [&](const auto& message) {
          using M = std::decay_t<decltype(message)>;
          if constexpr (std::is_same_v<M, agent::Heartbeat>) view.onHeartbeat(message, now);
          else if constexpr (std::is_same_v<M, agent::Plan>) view.onPlan(message, now);
          else if constexpr (std::is_same_v<M, agent::Progress>) view.onProgress(message, now);
          else if constexpr (std::is_same_v<M, agent::ReplanCommit>) view.onCommit(message, now);
        },
        m);
  }
}

// What happened to each robot since the last look that is worth a log line: heard, planned,
// finished its route (each logged when it becomes true).
class RobotEvents {
 public:
  explicit RobotEvents(std::size_t robots) : heard_(robots, false), planned_(robots, false), finished_(robots, false) {}

  void log(const FleetView& view, agent::TimedLog& log) {
    for (std::size_t k = 0; k < view.robots().size(); ++k) {
      const RobotView& r = view.robots()[k];
      const std::string who = "monitor: robot " + std::to_string(r.id);
      if (r.heard && !heard_[k]) log.line(who + " heard");
      if (r.has_plan && !planned_[k]) {
        log.line(who + " planned " + std::to_string(r.plan.subarea_cells.size()) + " cells, route of " +
                 std::to_string(r.plan.route.size()) + " mini-cells");
      }
      const bool done = r.has_plan && r.covered == r.plan.route.size();
      if (done && !finished_[k]) log.line(who + " finished its route");
      heard_[k] = r.heard;
      planned_[k] = r.has_plan;
      finished_[k] = done;
    }
  }

 private:
  std::vector<bool> heard_, planned_, finished_;
};

// How the fleet is shown while the monitor runs, and when each output is next due.
class Display {
 public:
  Display(ViewMode mode, std::ostream& screen)
      : tty_(mode == ViewMode::tty || (mode == ViewMode::automatic && isatty(STDOUT_FILENO))),
        plain_(mode == ViewMode::plain || (mode == ViewMode::automatic && !tty_)),
        screen_(&screen) {}

  // The full-screen frame every 200 ms, the status line every second, as the mode asks.
  void show(const FleetView& view, Clock::time_point now) {
    if (tty_ && now >= next_frame_) {
      *screen_ << renderFrame(view, now, terminalStyle()) << std::flush;
      next_frame_ = now + std::chrono::milliseconds(200);
    }
    if (plain_ && now >= next_status_) {
      *screen_ << statusLine(view, now) << "\n" << std::flush;
      next_status_ = now + std::chrono::seconds(1);
    }
  }
  // The last frame, so that the screen ends on the final state.
  void last(const FleetView& view, Clock::time_point now) {
    if (tty_) *screen_ << renderFrame(view, now, terminalStyle()) << std::flush;
  }

 private:
  bool tty_;
  bool plain_;
  std::ostream* screen_;
  Clock::time_point next_frame_{};
  Clock::time_point next_status_{};
};

struct Ending {
  int code;
  std::string why;
};

// Whether the mission is over at `now`, and how: complete, past the deadline, or the fleet gone.
std::optional<Ending> missionEnd(const FleetView& view, Clock::time_point now, Clock::time_point deadline,
                                 int timeout_s, std::chrono::milliseconds quiet) {
  if (view.complete() && view.allFinished()) return Ending{exit_status::kOk, "mission complete"};
  if (now >= deadline) return Ending{exit_status::kFailed, "timeout after " + std::to_string(timeout_s) + " s (--timeout)"};
  if (fleetGone(view, now, quiet)) return Ending{exit_status::kFailed, "every robot has left or fallen silent"};
  return std::nullopt;
}

}  // namespace

int runMonitor(const MonitorOptions& options, const std::atomic<int>& stop_signal, std::ostream& screen,
               std::ostream& out) {
  agent::TimedLog log(out);
  const config::Mission mission = config::loadMission(options.mission);
  const std::uint64_t hash = config::missionHash(mission);
  const auto profile = agent::selectDdsProfile(options.dds_profile, agent::defaultLoopbackProfile());
  agent::DdsNode node(options.domain, "dodge-monitor", agent::DdsRole::monitor, profile,
                      agent::ddsSecurity(mission.security_dir, std::string(agent::kMonitorIdentity)));
  node.setLogSink([&](std::string_view line) { log.line("monitor: " + std::string(line)); });
  FleetView view(mission, hash);
  view.setLogSink([&](std::string_view line) { log.line(line); });
  Display display(options.view, screen);
  {
    std::ostringstream hello;
    hello << "monitor: mission " << mission.source << " (hash " << std::hex << hash << std::dec << "), "
          << mission.robots.size() << " robots; domain " << options.domain << ", " << node.transportSummary();
    log.line(hello.str());
  }

  std::unique_ptr<HttpView> http;
  if (options.http) {
    const HttpAddress address = parseHttpAddress(*options.http);
    http = std::make_unique<HttpView>(address);
    log.line("monitor: live view at http://" + address.host + ":" + std::to_string(http->port()) + "/" +
             (address.host.starts_with("127.") || address.host == "localhost" ? "" : " (not loopback: anyone who can reach this address sees it)"));
  }
  // The browser view gets a new state at most every 100 ms, and each second when nothing changed.
  Clock::time_point last_http{};
  std::optional<Clock::time_point> http_seen;
  const auto pushHttp = [&](Clock::time_point now, bool force) {
    if (!http) return;
    const auto seen = view.lastAccepted();
    if (!force && now < last_http + std::chrono::milliseconds(100)) return;
    if (!force && seen == http_seen && now < last_http + std::chrono::seconds(1)) return;
    http->update(liveState(view, now).dump());
    http_seen = seen;
    last_http = now;
  };

  const auto deadline = Clock::now() + std::chrono::seconds(options.timeout_s);
  Clock::time_point next_publish{};
  RobotEvents events(mission.robots.size());
  std::vector<agent::Message> inbox;
  const auto noteSecurity = [&] {
    if (!mission.security_dir) return;
    const agent::SecurityRefusals r = node.securityRefusals();
    view.setSecurity({true, r.participants, r.messages, r.messages_by_topic});
  };
  const auto finish = [&](const Ending& end, Clock::time_point now) {
    noteSecurity();
    node.publish(view.coverageState(now));
    display.last(view, now);
    writeReport(view, now, options.out_dir);
    if (http) {
      pushHttp(now, true);
      // Open pages take the final state before the server goes.
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    log.line("monitor: " + end.why + "; " + statusLine(view, now));
    log.line("monitor: verdict: " + verdictLine(verdictOf(view)));
    if (mission.security_dir) {
      log.line("monitor: security refused " + std::to_string(view.security().refused_participants) +
               " participants (authentication failed) and " + view.security().refused_messages_by_topic +
               " messages that spoke for another robot");
    }
    log.line("monitor: report written to " + (options.out_dir / "report.json").string() + " and report.svg");
    return end.code;
  };
  while (true) {
    inbox.clear();
    node.wait(inbox, std::chrono::milliseconds(20));
    const auto now = Clock::now();
    feed(view, inbox, now);
    events.log(view, log);
    if (const int sig = stop_signal.load(); sig != 0) return finish({128 + sig, "stopped by signal " + std::to_string(sig)}, now);
    if (now >= next_publish) {
      node.publish(view.coverageState(now));
      next_publish = now + std::chrono::milliseconds(500);
    }
    display.show(view, now);
    pushHttp(now, false);
    if (const auto end = missionEnd(view, now, deadline, options.timeout_s,
                                    std::chrono::milliseconds(mission.timing.heartbeat_period_ms))) {
      return finish(*end, now);
    }
  }
}

}  // namespace dodge::monitor
