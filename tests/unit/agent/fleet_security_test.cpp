#include "dodge/agent/fleet_security.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "error_message.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using dodge::agent::checkIdentityFiles;
using dodge::agent::identityFiles;
using dodge::agent::initFleetSecurity;
using dodge::agent::robotIdOfSubject;
using dodge::agent::SecurityError;
using dodge::agent::SecurityInitOptions;
using dodge::testing_support::TempDir;
using Clock = std::chrono::system_clock;

template <typename Call>
std::string securityError(Call&& call) {
  return dodge::testing_support::errorMessage<SecurityError>(std::forward<Call>(call));
}

SecurityInitOptions options(const fs::path& out) {
  SecurityInitOptions o;
  o.robot_ids = {0, 1, 2};
  o.out = out;
  return o;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(FleetSecurity, InitWritesACheckedIdentityPerRobotAndTheMonitorWithPrivateKeysOwnerOnly) {
  TempDir dir;
  const fs::path out = dir.path() / "security";
  initFleetSecurity(options(out));
  for (const std::string identity : {"robot-0", "robot-1", "robot-2", "monitor"}) {
    EXPECT_NO_THROW(checkIdentityFiles(identityFiles(out, identity), identity)) << identity;
    const fs::perms key = fs::status(out / identity / "key.pem").permissions();
    EXPECT_EQ(key & (fs::perms::group_all | fs::perms::others_all), fs::perms::none) << identity;
  }
  EXPECT_EQ(fs::status(out / "ca-key.pem").permissions() & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  // Robot 1 publishes its own route path, not robot 2's; the monitor publishes only coverage.
  const std::string robot1 = read(out / "robot-1" / "permissions.xml");
  EXPECT_NE(robot1.find("<topic>rt/dodge/robot_1/path</topic>"), std::string::npos);
  EXPECT_EQ(robot1.find("robot_2/path"), std::string::npos);
  EXPECT_NE(robot1.find("<subject_name>CN=robot-1</subject_name>"), std::string::npos);
  const std::string monitor = read(out / "monitor" / "permissions.xml");
  EXPECT_NE(monitor.find("<publish><topics><topic>rt/dodge/coverage</topic></topics></publish>"), std::string::npos);
  const std::string governance = read(out / "governance.xml");
  EXPECT_NE(governance.find("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"), std::string::npos);
  EXPECT_NE(governance.find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos);
}

TEST(FleetSecurity, InitNeverOverwritesAFolderWithFiles) {
  TempDir dir;
  const fs::path out = dir.path() / "security";
  initFleetSecurity(options(out));
  const std::string ca = read(out / "ca.pem");
  EXPECT_EQ(securityError([&] { initFleetSecurity(options(out)); }),
            "security: " + out.string() + ": expected a new or empty folder, found one with files (an existing CA is never overwritten)");
  EXPECT_EQ(read(out / "ca.pem"), ca);
}

TEST(FleetSecurity, AMissingFileIsNamed) {
  TempDir dir;
  const fs::path out = dir.path() / "security";
  initFleetSecurity(options(out));
  fs::remove(out / "robot-1" / "key.pem");
  EXPECT_EQ(securityError([&] { checkIdentityFiles(identityFiles(out, "robot-1"), "robot-1"); }),
            "security: " + (out / "robot-1" / "key.pem").string() + ": expected a PEM private key, found no file");
  fs::remove(out / "governance.p7s");
  EXPECT_EQ(securityError([&] { checkIdentityFiles(identityFiles(out, "robot-0"), "robot-0"); }),
            "security: " + (out / "governance.p7s").string() +
                ": expected an S/MIME document signed by the fleet CA, found no file");
}

TEST(FleetSecurity, AnExpiredOrNotYetValidCertificateIsRefusedWithItsDate) {
  TempDir dir;
  SecurityInitOptions old = options(dir.path() / "old");
  old.not_before = Clock::now() - std::chrono::hours(24 * 10);
  old.days = 2;
  initFleetSecurity(old);
  const std::string expired = securityError([&] { checkIdentityFiles(identityFiles(old.out, "robot-0"), "robot-0"); });
  EXPECT_NE(expired.find((old.out / "ca.pem").string() + ": expected a certificate valid now, found one that expired "),
            std::string::npos)
      << expired;
  SecurityInitOptions future = options(dir.path() / "future");
  future.not_before = Clock::now() + std::chrono::hours(24);
  initFleetSecurity(future);
  const std::string early = securityError([&] { checkIdentityFiles(identityFiles(future.out, "robot-0"), "robot-0"); });
  EXPECT_NE(early.find("expected a certificate valid now, found one not valid before "), std::string::npos) << early;
  // The same files, checked at a time inside their validity, pass.
  EXPECT_NO_THROW(checkIdentityFiles(identityFiles(future.out, "robot-0"), "robot-0", Clock::now() + std::chrono::hours(48)));
}

TEST(FleetSecurity, FilesOfAnotherCaAnotherRobotOrATamperedGrantAreRefused) {
  TempDir dir;
  const fs::path fleet = dir.path() / "fleet";
  const fs::path other = dir.path() / "other";
  initFleetSecurity(options(fleet));
  initFleetSecurity(options(other));
  dodge::agent::IdentityFiles foreign = identityFiles(other, "robot-0");
  foreign.ca = fleet / "ca.pem";
  const std::string ca = securityError([&] { checkIdentityFiles(foreign, "robot-0"); });
  EXPECT_NE(ca.find((other / "robot-0" / "cert.pem").string() + ": expected a certificate issued by the CA of " +
                    (fleet / "ca.pem").string()),
            std::string::npos)
      << ca;
  EXPECT_EQ(securityError([&] { checkIdentityFiles(identityFiles(fleet, "robot-1"), "robot-2"); }),
            "security: " + (fleet / "robot-1" / "cert.pem").string() +
                ": expected the certificate of robot-2, found one for 'robot-1'");
  dodge::agent::IdentityFiles wrong_key = identityFiles(fleet, "robot-1");
  wrong_key.private_key = fleet / "robot-2" / "key.pem";
  EXPECT_EQ(securityError([&] { checkIdentityFiles(wrong_key, "robot-1"); }),
            "security: " + wrong_key.private_key.string() + ": expected the private key of " +
                (fleet / "robot-1" / "cert.pem").string() + ", found another key");
  // A grant edited after signing: robot 1 gives itself robot 2's path.
  const fs::path p7s = fleet / "robot-1" / "permissions.p7s";
  std::string signed_text = read(p7s);
  const std::size_t at = signed_text.find("robot_1/path");
  ASSERT_NE(at, std::string::npos);
  signed_text.replace(at, 12, "robot_2/path");
  std::ofstream(p7s, std::ios::trunc) << signed_text;
  const std::string tampered = securityError([&] { checkIdentityFiles(identityFiles(fleet, "robot-1"), "robot-1"); });
  EXPECT_NE(tampered.find(p7s.string() + ": expected a document signed by the CA of "), std::string::npos) << tampered;
}

TEST(FleetSecurity, OnlyARobotCommonNameNamesARobot) {
  EXPECT_EQ(robotIdOfSubject("/CN=robot-3"), 3u);
  EXPECT_EQ(robotIdOfSubject("CN=robot-12"), 12u);
  EXPECT_EQ(robotIdOfSubject("/O=fleet/CN=robot-0"), 0u);
  EXPECT_EQ(robotIdOfSubject("CN=robot-4,O=fleet"), 4u);
  EXPECT_EQ(robotIdOfSubject("/CN=monitor"), std::nullopt);
  EXPECT_EQ(robotIdOfSubject("/CN=robot-3x"), std::nullopt);
  EXPECT_EQ(robotIdOfSubject("/CN=robot-"), std::nullopt);
  EXPECT_EQ(robotIdOfSubject("/CN=xrobot-3"), std::nullopt);
  EXPECT_EQ(robotIdOfSubject("/OU=CN=robot-3"), std::nullopt);
}

}  // namespace
