#include "dodge/agent/fleet_security.hpp"

#include <sys/stat.h>

#include <array>
#include <charconv>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <system_error>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <dodge/msg/topics.hpp>

namespace dodge::agent {

namespace fs = std::filesystem;
using Clock = std::chrono::system_clock;

namespace {

// --- OpenSSL handles -------------------------------------------------------------------------

// Frees an OpenSSL object with its own free function.
template <auto free_fn>
struct Freer {
  template <typename T>
  void operator()(T* p) const { free_fn(p); }
};
using Bio = std::unique_ptr<BIO, Freer<BIO_free_all>>;
using Cert = std::unique_ptr<X509, Freer<X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Freer<EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Freer<X509_STORE_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Freer<PKCS7_free>>;
using Extension = std::unique_ptr<X509_EXTENSION, Freer<X509_EXTENSION_free>>;

// What a memory BIO holds.
std::string contents(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// OpenSSL's own reason for the last failure, for the end of a message ("" when none).
std::string opensslReason() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return {};
  std::array<char, 256> text{};
  ERR_error_string_n(code, text.data(), text.size());
  return std::string(" (OpenSSL: ") + text.data() + ")";
}

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw SecurityError("security: " + file.string() + ": " + what);
}

// The file's bytes; fails naming it when it is missing or cannot be read.
std::string readFile(const fs::path& file, std::string_view expected) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "expected " + std::string(expected) + ", found no file");
  if (!fs::is_regular_file(file, ec)) fail(file, "expected " + std::string(expected) + ", found something that is not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in.is_open()) fail(file, "expected " + std::string(expected) + ", found a file that cannot be opened (permissions?)");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) fail(file, "expected " + std::string(expected) + ", found a file that cannot be read");
  return bytes.str();
}

Bio memoryOf(const std::string& bytes) { return Bio(BIO_new_mem_buf(bytes.data(), static_cast<int>(bytes.size()))); }

Cert readCertificate(const fs::path& file) {
  const std::string bytes = readFile(file, "a PEM certificate");
  Bio bio = memoryOf(bytes);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) fail(file, "expected a PEM certificate, found none" + opensslReason());
  return cert;
}

Key readPrivateKey(const fs::path& file) {
  const std::string bytes = readFile(file, "a PEM private key");
  Bio bio = memoryOf(bytes);
  // An empty passphrase callback: an encrypted key fails here instead of prompting on a robot.
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, [](char*, int, int, void*) { return 0; }, nullptr));
  if (!key) fail(file, "expected an unencrypted PEM private key, found none" + opensslReason());
  return key;
}

std::string utcText(const ASN1_TIME* time) {
  Bio bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), time);
  return contents(bio.get());
}

// Fails unless `cert` is valid at `now`.
void checkValidity(const fs::path& file, X509* cert, Clock::time_point now) {
  const std::time_t t = Clock::to_time_t(now);
  if (X509_cmp_time(X509_get0_notBefore(cert), const_cast<std::time_t*>(&t)) > 0) {
    fail(file, "expected a certificate valid now, found one not valid before " + utcText(X509_get0_notBefore(cert)));
  }
  if (X509_cmp_time(X509_get0_notAfter(cert), const_cast<std::time_t*>(&t)) < 0) {
    fail(file, "expected a certificate valid now, found one that expired " + utcText(X509_get0_notAfter(cert)) +
                   "\nhint: make new files with `dodge security init`");
  }
}

std::string commonName(X509* cert) {
  std::array<char, 256> text{};
  const int n = X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, text.data(), text.size());
  return n < 0 ? std::string() : std::string(text.data(), static_cast<std::size_t>(n));
}

Store storeOf(X509* ca) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

// Verifies `file` (S/MIME, signed by the CA) and returns the XML it carries.
std::string verifySigned(const fs::path& file, X509* ca, const fs::path& ca_file, Clock::time_point now) {
  const std::string bytes = readFile(file, "an S/MIME document signed by the fleet CA");
  Bio in = memoryOf(bytes);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail(file, "expected an S/MIME signed document, found none" + opensslReason());
  Store store = storeOf(ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), Clock::to_time_t(now));
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(file, "expected a document signed by the CA of " + ca_file.string() + ", found another signature" + opensslReason());
  }
  return contents(out.get());
}

// --- writing ---------------------------------------------------------------------------------

Key newKey() {
  Key key(EVP_EC_gen("P-256"));
  if (!key) throw SecurityError("security: cannot make an EC P-256 key" + opensslReason());
  return key;
}

void addExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  Extension ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
  if (!ext || X509_add_ext(cert, ext.get(), -1) != 1) {
    throw SecurityError(std::string("security: cannot add the extension ") + value + opensslReason());
  }
}

// A certificate for `cn`, signed by `issuer_key` (self-signed when issuer is null).
Cert newCertificate(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, long serial,
                    Clock::time_point not_before, int days) {
  Cert cert(X509_new());
  X509_set_version(cert.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(cert.get()), serial);
  const std::time_t start = Clock::to_time_t(not_before);
  ASN1_TIME_set(X509_getm_notBefore(cert.get()), start);
  ASN1_TIME_adj(X509_getm_notAfter(cert.get()), start, days, 0);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name);
  X509_set_pubkey(cert.get(), key);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  if (issuer == nullptr) {
    addExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature too: the CA signs the governance and permissions documents (S/MIME).
    addExtension(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    addExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    addExtension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  addExtension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(cert.get(), issuer_key, EVP_sha256()) == 0) {
    throw SecurityError("security: cannot sign the certificate of " + cn + opensslReason());
  }
  return cert;
}

std::string pemOf(X509* cert) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(bio.get(), cert);
  return contents(bio.get());
}

std::string pemOf(EVP_PKEY* key) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return contents(bio.get());
}

// `xml` signed by the CA as `openssl smime -sign -text` writes it (detached, clear text).
std::string signedOf(const std::string& xml, X509* ca, EVP_PKEY* ca_key) {
  Bio in = memoryOf(xml);
  constexpr int kFlags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), kFlags));
  if (!p7) throw SecurityError("security: cannot sign a document with the CA" + opensslReason());
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), kFlags) != 1) {
    throw SecurityError("security: cannot write a signed document" + opensslReason());
  }
  return contents(out.get());
}

// Writes `bytes` to `file`, readable by its owner only when `secret`.
void writeFile(const fs::path& file, const std::string& bytes, bool secret) {
  // The mode is set before anything is written, so that a key is never readable by others.
  std::ofstream(file, std::ios::binary).close();
  fs::permissions(file, secret ? fs::perms::owner_read | fs::perms::owner_write
                               : fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << bytes;
  out.close();
  if (!out) throw SecurityError("security: " + file.string() + ": cannot be written");
}

// XML dateTime (UTC) of a time point, as the permissions' validity needs.
std::string xmlTime(Clock::time_point t) {
  const std::time_t tt = Clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&tt, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%S", &utc);
  return text.data();
}

// Every domain a mission may use (DdsNode accepts 0..232).
constexpr const char* kDomains = "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

std::string governanceXml() {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- dodge fleet governance, written by `dodge security init`: only participants authenticated by the\n"
    << "     fleet CA join; discovery, liveliness, RTPS messages and every topic's data are encrypted. -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\""
    << " xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << "      " << kDomains << "\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

std::string permissionsXml(const std::string& identity, const TopicGrant& grant, Clock::time_point not_before, int days) {
  const auto topics = [](const std::vector<std::string>& names) {
    std::string out = "<topics>";
    for (const std::string& n : names) out += "<topic>" + n + "</topic>";
    return out + "</topics>";
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- What " << identity << " may publish and subscribe, written by `dodge security init`. -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\""
    << " xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << identity << "\">\n"
    << "      <subject_name>CN=" << identity << "</subject_name>\n"
    << "      <validity><not_before>" << xmlTime(not_before) << "</not_before><not_after>"
    << xmlTime(not_before + std::chrono::hours(24) * days) << "</not_after></validity>\n"
    << "      <allow_rule>\n"
    << "        " << kDomains << "\n"
    << "        <publish>" << topics(grant.publish) << "</publish>\n"
    << "        <subscribe>" << topics(grant.subscribe) << "</subscribe>\n"
    << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

}  // namespace

std::string robotIdentity(std::uint32_t robot_id) { return "robot-" + std::to_string(robot_id); }

std::optional<std::uint32_t> robotIdOfSubject(std::string_view subject) {
  constexpr std::string_view kPrefix = "CN=robot-";
  const std::size_t at = subject.find(kPrefix);
  if (at == std::string_view::npos || (at > 0 && subject[at - 1] != '/' && subject[at - 1] != ',' && subject[at - 1] != ' ')) {
    return std::nullopt;
  }
  const std::string_view rest = subject.substr(at + kPrefix.size());
  std::uint32_t id = 0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), id);
  if (ec != std::errc() || end == rest.data()) return std::nullopt;
  // The name must end with the number: "CN=robot-3x" is not robot 3.
  if (end != rest.data() + rest.size() && *end != '/' && *end != ',') return std::nullopt;
  return id;
}

IdentityFiles identityFiles(const fs::path& dir, std::string_view identity) {
  const fs::path own = dir / std::string(identity);
  return {dir / "ca.pem", own / "cert.pem", own / "key.pem", dir / "governance.p7s", own / "permissions.p7s"};
}

void checkIdentityFiles(const IdentityFiles& files, std::string_view identity, Clock::time_point now) {
  ERR_clear_error();
  const Cert ca = readCertificate(files.ca);
  checkValidity(files.ca, ca.get(), now);
  const Cert cert = readCertificate(files.certificate);
  checkValidity(files.certificate, cert.get(), now);
  if (commonName(cert.get()) != identity) {
    fail(files.certificate, "expected the certificate of " + std::string(identity) + ", found one for '" + commonName(cert.get()) + "'");
  }
  {
    Store store = storeOf(ca.get());
    std::unique_ptr<X509_STORE_CTX, Freer<X509_STORE_CTX_free>> ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    X509_VERIFY_PARAM_set_time(X509_STORE_CTX_get0_param(ctx.get()), Clock::to_time_t(now));
    if (X509_verify_cert(ctx.get()) != 1) {
      fail(files.certificate, std::string("expected a certificate issued by the CA of ") + files.ca.string() + ", found: " +
                                  X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
    }
  }
  const Key key = readPrivateKey(files.private_key);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    fail(files.private_key, "expected the private key of " + files.certificate.string() + ", found another key");
  }
  verifySigned(files.governance, ca.get(), files.ca, now);
  const std::string permissions = verifySigned(files.permissions, ca.get(), files.ca, now);
  if (permissions.find("<subject_name>CN=" + std::string(identity) + "</subject_name>") == std::string::npos) {
    fail(files.permissions, "expected the permissions of CN=" + std::string(identity) + ", found a grant for another subject");
  }
}

TopicGrant robotGrant(std::uint32_t robot_id) {
  const std::vector<std::string> fleet{msg::kHeartbeatsTopic.name, msg::kChoicesTopic.name,     msg::kDigestsTopic.name,
                                       msg::kPlansTopic.name,      msg::kProgressTopic.name,    msg::kReplanAcksTopic.name,
                                       msg::kReplanCommitsTopic.name};
  TopicGrant grant{fleet, fleet};
  // Its own route path only: robot 3 may not publish robot 4's path.
  grant.publish.push_back(msg::routePathTopic(robot_id));
  return grant;
}

TopicGrant monitorGrant() {
  return {{msg::kCoverageTopic.name},
          {msg::kHeartbeatsTopic.name, msg::kDigestsTopic.name, msg::kPlansTopic.name, msg::kProgressTopic.name,
           msg::kReplanCommitsTopic.name, msg::kCoverageTopic.name}};
}

void initFleetSecurity(const SecurityInitOptions& options) {
  std::error_code ec;
  if (fs::exists(options.out, ec) && !(fs::is_directory(options.out, ec) && fs::is_empty(options.out, ec))) {
    throw SecurityError("security: " + options.out.string() +
                        ": expected a new or empty folder, found one with files (an existing CA is never overwritten)");
  }
  if (options.days < 1) throw SecurityError("security: days: expected 1 or more, found " + std::to_string(options.days));
  fs::create_directories(options.out);
  ERR_clear_error();
  const Key ca_key = newKey();
  const Cert ca = newCertificate("dodge fleet CA", ca_key.get(), nullptr, ca_key.get(), 1, options.not_before, options.days);
  writeFile(options.out / "ca.pem", pemOf(ca.get()), false);
  writeFile(options.out / "ca-key.pem", pemOf(ca_key.get()), true);
  const std::string governance = governanceXml();
  writeFile(options.out / "governance.xml", governance, false);
  writeFile(options.out / "governance.p7s", signedOf(governance, ca.get(), ca_key.get()), false);

  long serial = 2;
  const auto identity = [&](const std::string& name, const TopicGrant& grant) {
    const fs::path dir = options.out / name;
    fs::create_directories(dir);
    const Key key = newKey();
    const Cert cert = newCertificate(name, key.get(), ca.get(), ca_key.get(), serial++, options.not_before, options.days);
    writeFile(dir / "cert.pem", pemOf(cert.get()), false);
    writeFile(dir / "key.pem", pemOf(key.get()), true);
    const std::string permissions = permissionsXml(name, grant, options.not_before, options.days);
    writeFile(dir / "permissions.xml", permissions, false);
    writeFile(dir / "permissions.p7s", signedOf(permissions, ca.get(), ca_key.get()), false);
  };
  for (const std::uint32_t id : options.robot_ids) identity(robotIdentity(id), robotGrant(id));
  identity(std::string(kMonitorIdentity), monitorGrant());
}

}  // namespace dodge::agent
