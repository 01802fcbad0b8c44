// dodge security: the fleet's DDS Security material (agent/security/fleet_security.hpp).
#include <ostream>

#include "commands.hpp"
#include "dodge/agent/fleet_security.hpp"
#include "dodge/config/mission.hpp"
#include "dodge/core/args.hpp"
#include "dodge/core/error.hpp"

namespace dodge::cli::detail {
namespace {

constexpr const char* kSecurityHelp =
    "usage: dodge security init (--robots N | --mission FILE) --out DIR [--days D]\n"
    "       dodge security check --dir DIR --identity NAME\n"
    "\n"
    "init writes a fleet CA, one identity (certificate and private key) per robot with CN=robot-K,\n"
    "one for the monitor (CN=monitor), the signed governance (only participants of this CA join;\n"
    "discovery, liveliness and every topic encrypted) and each identity's signed permissions (a\n"
    "robot publishes the fleet's topics and its own route path; the monitor reads the fleet's\n"
    "topics and publishes coverage). Private keys are written 0600. DIR must be new or empty.\n"
    "A mission's `security: {dir: DIR}` turns DDS Security on for every daemon of it. Copy to each\n"
    "robot ca.pem, governance.p7s and its own robot-K/ folder; keep ca-key.pem off the robots.\n"
    "\n"
    "check verifies one identity's files as a daemon does before it joins (present, readable,\n"
    "valid now, issued and signed by the folder's CA, the key the certificate's).\n"
    "\n"
    "options:\n"
    "  --robots N        identities for robots 0..N-1 (1..1000)\n"
    "  --mission FILE    identities for the robots of this mission\n"
    "  --out DIR         where init writes\n"
    "  --days D          validity of every certificate and grant, from now (default 365)\n"
    "  --dir DIR         the folder init wrote (check)\n"
    "  --identity NAME   robot-K or monitor (check)\n"
    "  --help            this text\n";

}  // namespace

int securityCommand(const std::vector<std::string>& argv, std::ostream& out, std::ostream& /*err*/) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
    out << kSecurityHelp;
    return 0;
  }
  const std::string& action = argv[0];
  const std::vector<std::string> rest(argv.begin() + 1, argv.end());
  if (action == "init") {
    const Args args("dodge security init", rest, {"--robots", "--mission", "--out", "--days"}, {"--help"});
    if (args.has("--help")) {
      out << kSecurityHelp;
      return 0;
    }
    const auto dir = args.value("--out");
    if (!dir) throw UsageError("dodge security init: --out DIR is required");
    agent::SecurityInitOptions options;
    options.out = *dir;
    options.days = static_cast<int>(args.integer("--days", 1, 36500, 365));
    if (args.value("--robots").has_value() == args.value("--mission").has_value()) {
      throw UsageError("dodge security init: expected one of --robots N, --mission FILE, found " +
                       std::string(args.value("--robots") ? "both" : "neither"));
    }
    if (const auto mission_file = args.value("--mission")) {
      for (const auto& robot : config::loadMission(*mission_file).robots) options.robot_ids.push_back(static_cast<std::uint32_t>(robot.id));
    } else {
      const auto n = args.integer("--robots", 1, 1000, 1);
      for (long long id = 0; id < n; ++id) options.robot_ids.push_back(static_cast<std::uint32_t>(id));
    }
    agent::initFleetSecurity(options);
    out << "wrote " << *dir << ": fleet CA, " << options.robot_ids.size() << " robot identities and the monitor's, valid "
        << options.days << " days\n"
        << "turn it on with `security: {dir: " << *dir << "}` in the mission (relative to the mission's folder)\n";
    return 0;
  }
  if (action == "check") {
    const Args args("dodge security check", rest, {"--dir", "--identity"}, {"--help"});
    const auto dir = args.value("--dir");
    const auto identity = args.value("--identity");
    if (!dir || !identity) throw UsageError("dodge security check: --dir DIR and --identity NAME are required");
    agent::checkIdentityFiles(agent::identityFiles(*dir, *identity), *identity);
    out << *identity << ": the files in " << *dir << " are valid\n";
    return 0;
  }
  throw UsageError("dodge security: expected init or check, found '" + action + "'");
}

}  // namespace dodge::cli::detail
