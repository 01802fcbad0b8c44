#pragma once
// The fleet's DDS Security material (OMG DDS Security 1.1 builtin plugins, as Fast DDS 2.9
// ships them): one certificate authority that signs every identity certificate and both signed
// XML documents, one identity per robot ("CN=robot-K") and one for the monitor ("CN=monitor").
// initFleetSecurity writes it (`dodge security init`); checkIdentityFiles is what a daemon runs
// before it joins, so that a missing, unreadable, expired or foreign file stops it with a message
// naming the file instead of a participant that silently hears nobody.
//
// The folder, as initFleetSecurity writes it:
//   ca.pem                 the fleet CA's certificate (identity CA and permissions CA)
//   ca-key.pem             the CA's private key (0600): keep it off the robots
//   governance.xml / .p7s  discovery, liveliness and topics protected, payloads encrypted,
//                          unauthenticated participants refused; .p7s is the signed one
//   robot-K/ and monitor/  cert.pem, key.pem (0600), permissions.xml / permissions.p7s
// A robot needs ca.pem, governance.p7s and its own folder; nothing else.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dodge/core/error.hpp"

namespace dodge::agent {

// The security material is missing, unreadable, malformed, expired or not the fleet's.
class SecurityError : public Error {
 public:
  using Error::Error;
};

// "robot-K" and "monitor": the common name in each certificate and the name of its folder.
std::string robotIdentity(std::uint32_t robot_id);
inline constexpr std::string_view kMonitorIdentity = "monitor";

// The robot id an authenticated subject name stands for: "CN=robot-3" in any of OpenSSL's
// spellings ("/CN=robot-3", "CN=robot-3,O=x"); nullopt for the monitor or anything else.
std::optional<std::uint32_t> robotIdOfSubject(std::string_view subject);

// One identity's files inside a security folder.
struct IdentityFiles {
  std::filesystem::path ca;           // identity CA and permissions CA
  std::filesystem::path certificate;  // this identity's certificate
  std::filesystem::path private_key;
  std::filesystem::path governance;   // signed
  std::filesystem::path permissions;  // signed
};

IdentityFiles identityFiles(const std::filesystem::path& dir, std::string_view identity);

// Throws SecurityError naming the first file that is missing, unreadable, not what it should
// be (PEM certificate, PEM private key, S/MIME signed by the CA), not yet valid or expired at
// `now`, not issued by the CA, a key that is not the certificate's, or a certificate of another
// identity than `identity`.
void checkIdentityFiles(const IdentityFiles& files, std::string_view identity,
                        std::chrono::system_clock::time_point now = std::chrono::system_clock::now());

// The topics an identity may publish and subscribe (its permissions document).
struct TopicGrant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};
TopicGrant robotGrant(std::uint32_t robot_id);
TopicGrant monitorGrant();

struct SecurityInitOptions {
  std::vector<std::uint32_t> robot_ids;  // one identity each
  std::filesystem::path out;             // must not exist, or be an empty folder
  // Validity of every certificate and permission grant: [not_before, not_before + days).
  std::chrono::system_clock::time_point not_before = std::chrono::system_clock::now();
  int days = 365;
};

// Writes the folder described above. Refuses (SecurityError) an output folder that holds
// anything, so that an existing CA is never overwritten.
void initFleetSecurity(const SecurityInitOptions& options);

}  // namespace dodge::agent
