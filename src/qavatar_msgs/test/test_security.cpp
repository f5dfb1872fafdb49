// DDS-Security: keystores in sros2's layout, sros2 policies, the checks a node makes of its
// enclave before it joins, and secured participants in one process (who hears whom).
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "qavatar_msgs/errors.hpp"
#include "qavatar_msgs/messages.hpp"
#include "qavatar_msgs/node.hpp"
#include "qavatar_msgs/security/enclave.hpp"
#include "qavatar_msgs/security/keystore.hpp"
#include "qavatar_msgs/security/policy.hpp"
#include "qavatar_msgs/testing/child_process.hpp"

namespace fs = std::filesystem;
namespace qm = qavatar_msgs;
namespace qs = qavatar_msgs::security;
using namespace std::chrono_literals;

namespace {

std::string temp_dir(const std::string& name) {
  std::string pattern = (fs::temp_directory_path() / ("qavatar_" + name + "_XXXXXX")).string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& text) {
  fs::remove(path);  // it may be a link into the keystore: replace the link, not its target
  std::ofstream(path) << text;
}

unsigned mode_of(const std::string& path) {
  struct stat st {};
  stat(path.c_str(), &st);
  return st.st_mode & 0777;
}

// The error message of `f`, which must throw a ConfigError.
template <typename F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const qm::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

std::string check(const std::string& keystore, const std::string& enclave, int domain = 0) {
  return config_error([&] {
    qs::check_enclave(qs::EnclaveFiles::in(keystore, enclave), enclave, domain, std::time(nullptr));
  });
}

const char* kPolicy = QAVATAR_SHIPPED_POLICY;

TEST(Keystore, HasSros2sLayoutKeysOnlyTheOwnerCanReadAndItsEnclavesCheck) {
  const std::string ks = temp_dir("keystore") + "/ks";
  qs::create_keystore(ks, 7);
  EXPECT_TRUE(qs::is_keystore(ks));
  qs::create_enclave(ks, "/ur5e/sim", 7);
  qs::create_enclave(ks, "/learner", 7);
  for (const char* f : {"public/ca.cert.pem", "private/ca.key.pem", "enclaves/governance.xml",
                        "enclaves/governance.p7s"})
    EXPECT_TRUE(fs::is_regular_file(ks + "/" + f)) << f;
  EXPECT_EQ(fs::read_symlink(ks + "/public/identity_ca.cert.pem"), "ca.cert.pem");
  EXPECT_EQ(fs::read_symlink(ks + "/private/permissions_ca.key.pem"), "ca.key.pem");
  const std::string e = ks + "/enclaves/ur5e/sim";
  EXPECT_EQ(fs::read_symlink(e + "/identity_ca.cert.pem"), "../../../public/identity_ca.cert.pem");
  EXPECT_EQ(fs::read_symlink(e + "/governance.p7s"), "../../governance.p7s");
  for (const char* f : {"cert.pem", "key.pem", "permissions.xml", "permissions.p7s"})
    EXPECT_TRUE(fs::is_regular_file(e + "/" + f)) << f;
  EXPECT_EQ(mode_of(ks + "/private/ca.key.pem"), 0600u);
  EXPECT_EQ(mode_of(e + "/key.pem"), 0600u);
  EXPECT_EQ(mode_of(ks + "/private"), 0700u);
  EXPECT_EQ(qs::list_enclaves(ks), (std::vector<std::string>{"/learner", "/ur5e/sim"}));
  const std::string governance = read(ks + "/enclaves/governance.xml");
  for (const char* rule :
       {"<id>7</id>", "<allow_unauthenticated_participants>false<",
        "<enable_join_access_control>true<", "<discovery_protection_kind>ENCRYPT<",
        "<liveliness_protection_kind>ENCRYPT<", "<data_protection_kind>ENCRYPT<"})
    EXPECT_NE(governance.find(rule), std::string::npos) << rule;
  const qs::Grant g =
      qs::check_enclave(qs::EnclaveFiles::in(ks, "/ur5e/sim"), "/ur5e/sim", 7, std::time(nullptr));
  EXPECT_EQ(g.subject_name, "CN=/ur5e/sim");
  EXPECT_TRUE(g.allows(7, "rt/ur5e/action", true));  // sros2's default: everything
  EXPECT_NE(check(ks, "/ur5e/sim", 8).find("nothing on domain 8"), std::string::npos);
  EXPECT_NE(config_error([&] { qs::create_keystore(ks, 7); }).find("a keystore is there"),
            std::string::npos);
}

TEST(Keystore, EnclaveNamesAreRos2Namespaces) {
  for (const char* bad : {"", "ur5e", "/ur5e/", "//x", "/1arm", "/ur5e/sim-1"}) {
    EXPECT_FALSE(config_error([&] { qs::check_enclave_name(bad); }).empty()) << bad;
  }
  for (const char* good : {"/", "/ur5e", "/ur5e/sim_1", "/_hidden"})
    EXPECT_NO_THROW(qs::check_enclave_name(good)) << good;
}

TEST(Policy, Ros2NamesBecomeSros2sDdsTopicsAndTheFirstMatchingRuleDecides) {
  const std::string dir = temp_dir("policy");
  write(dir + "/p.xml", R"(<?xml version="1.0"?>
<policy version="0.2.0"><enclaves>
  <enclave path="/arm/a"><profiles>
    <profile ns="/arm" node="a">
      <topics publish="ALLOW" subscribe="ALLOW"><topic>state</topic><topic>/abs</topic><topic>~priv</topic></topics>
      <topics publish="DENY"><topic>/forbidden*</topic></topics>
      <topics publish="ALLOW"><topic>/*</topic></topics>
      <services reply="ALLOW"><service>reset</service></services>
      <actions call="ALLOW"><action>/move</action></actions>
    </profile>
  </profiles></enclave>
  <enclave path="/other"><profiles><profile ns="/" node="o"/></profiles></enclave>
</enclaves></policy>)");
  EXPECT_EQ(qs::policy_enclaves(dir + "/p.xml"), (std::vector<std::string>{"/arm/a", "/other"}));
  const qs::Grant g = qs::grant_from_policy(dir + "/p.xml", "/arm/a", 3);
  ASSERT_EQ(g.rules.size(), 2u);
  EXPECT_FALSE(g.rules[0].allow);  // sros2 writes the deny rule first
  for (const char* t : {"rt/arm/state", "rt/abs", "rt/arm/a/priv", "rr/arm/resetReply",
                        "rq/move/_action/send_goalRequest"})
    EXPECT_TRUE(g.allows(3, t, true)) << t;
  for (const char* t : {"rt/arm/state", "rq/arm/resetRequest", "rt/move/_action/feedback"})
    EXPECT_TRUE(g.allows(3, t, false)) << t;
  EXPECT_FALSE(g.allows(3, "rt/forbidden_topic", true));  // denied before /* allows it
  EXPECT_FALSE(g.allows(3, "rt/unlisted", false));        // default DENY
  EXPECT_FALSE(g.allows(4, "rt/arm/state", true));        // another domain
  // Written as a permissions document and read back, the grant is the same.
  qs::Grant dated = g;
  dated.not_before = 1767225600;  // 2026-01-01
  dated.not_after = 2082758400;   // 2036-01-01
  const std::vector<qs::Grant> back = qs::parse_permissions(qs::permissions_xml({dated}), "x");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].subject_name, "CN=/arm/a");
  EXPECT_EQ(back[0].not_before, dated.not_before);
  EXPECT_EQ(back[0].not_after, dated.not_after);
  EXPECT_EQ(back[0].rules.size(), 2u);
  EXPECT_FALSE(back[0].allows(3, "rt/forbidden_topic", true));
  EXPECT_TRUE(back[0].allows(3, "rt/arm/a/priv", true));
}

TEST(Policy, AMalformedPolicyIsAUsageErrorNamingTheLine) {
  const std::string dir = temp_dir("policy_bad");
  write(dir + "/broken.xml", "<policy>\n<enclaves>\n<enclave path=\"/a\">\n</policy>\n");
  EXPECT_NE(config_error([&] {
              qs::grant_from_policy(dir + "/broken.xml", "/a", 0);
            }).find("broken.xml:"),
            std::string::npos);
  write(dir + "/qualifier.xml",
        "<policy>\n<enclaves>\n<enclave path=\"/a\"><profiles><profile>\n"
        "<topics publish=\"MAYBE\"><topic>x</topic></topics>\n</profile></profiles></enclave>\n"
        "</enclaves></policy>\n");
  const std::string q =
      config_error([&] { qs::grant_from_policy(dir + "/qualifier.xml", "/a", 0); });
  EXPECT_NE(q.find("qualifier.xml:4:"), std::string::npos) << q;
  EXPECT_NE(q.find("MAYBE"), std::string::npos) << q;
  write(dir + "/element.xml",
        "<policy>\n<enclaves>\n<enclave path=\"/a\"><profiles><profile>\n\n"
        "<topicz publish=\"ALLOW\"/>\n</profile></profiles></enclave></enclaves></policy>\n");
  EXPECT_NE(config_error([&] {
              qs::grant_from_policy(dir + "/element.xml", "/a", 0);
            }).find("element.xml:5:"),
            std::string::npos);
  EXPECT_NE(config_error([&] {
              qs::grant_from_policy(dir + "/element.xml", "/b", 0);
            }).find("no <enclave path=\"/b\">"),
            std::string::npos);
}

TEST(Policy, TheShippedPolicyGivesEachNodeExactlyItsTopics) {
  const auto enclaves = qs::policy_enclaves(kPolicy);
  for (const char* e : {"/ur5e/sim", "/ur5e/policy", "/ur5e_eval/sim", "/ur5e_eval/policy",
                        "/learner", "/weights", "/ur5e/driver", "/introspection"})
    EXPECT_NE(std::find(enclaves.begin(), enclaves.end(), e), enclaves.end()) << e;
  const qs::Grant sim = qs::grant_from_policy(kPolicy, "/ur5e/sim", 0);
  EXPECT_TRUE(sim.allows(0, "rt/ur5e/transition", true));
  EXPECT_TRUE(sim.allows(0, "rt/ur5e/action", false));
  EXPECT_FALSE(sim.allows(0, "rt/ur5e/action", true));  // only the policy node commands
  EXPECT_FALSE(sim.allows(0, "rt/qavatar/policy", true));
  const qs::Grant policy = qs::grant_from_policy(kPolicy, "/ur5e/policy", 0);
  EXPECT_TRUE(policy.allows(0, "rt/ur5e/action", true));
  EXPECT_FALSE(policy.allows(0, "rt/qavatar/policy", true));  // it reads weights, never writes
  const qs::Grant learner = qs::grant_from_policy(kPolicy, "/learner", 0);
  EXPECT_TRUE(learner.allows(0, "rt/qavatar/policy", true));
  EXPECT_FALSE(learner.allows(0, "rt/ur5e/action", true));
  // Every enclave a shipped launch file gives a node is in the shipped policy.
  size_t named = 0;
  for (const auto& f : fs::directory_iterator(QAVATAR_SHIPPED_LAUNCH_DIR)) {
    std::istringstream lines(read(f.path().string()));
    for (std::string line; std::getline(lines, line);) {
      const size_t at = line.find("enclave: ");
      if (at == std::string::npos) continue;
      std::string e = line.substr(at + 9);
      e = e.substr(0, e.find_first_of(" #"));
      ++named;
      EXPECT_NE(std::find(enclaves.begin(), enclaves.end(), e), enclaves.end())
          << f.path() << " names enclave " << e << ", which the policy lacks";
    }
  }
  EXPECT_GE(named, 15u);
  const qs::Grant look = qs::grant_from_policy(kPolicy, "/introspection", 0);
  EXPECT_TRUE(look.allows(0, "rt/ur5e/observation", false));
  EXPECT_FALSE(look.allows(0, "rt/ur5e/action", true));  // reads everything, writes nothing
}

// A keystore with enclave /arm, for the refusal tests.
std::string keystore_with_arm(const std::string& name) {
  const std::string ks = temp_dir(name) + "/ks";
  qs::create_keystore(ks, 0);
  qs::create_enclave(ks, "/arm", 0);
  return ks;
}

TEST(EnclaveCheck, PermissionsAlteredAfterSigningAreASignatureMismatch) {
  const std::string ks = keystore_with_arm("altered");
  const std::string p7s = ks + "/enclaves/arm/permissions.p7s";
  std::string text = read(p7s);
  const size_t at = text.find("<default>DENY</default>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 23, "<default>ALLOW</default>");
  write(p7s, text);
  const std::string why = check(ks, "/arm");
  EXPECT_NE(why.find("enclave /arm"), std::string::npos) << why;
  EXPECT_NE(why.find(p7s), std::string::npos) << why;
  EXPECT_NE(why.find("signature mismatch"), std::string::npos) << why;
}

TEST(EnclaveCheck, ExpiredAndNotYetValidCertificatesAreRefusedWithTheirDates) {
  const std::string ks = keystore_with_arm("validity");
  qs::create_enclave(ks, "/old", 0, {qs::parse_iso_utc("2020-01-01T00:00:00", "t"), 1});
  std::string why = check(ks, "/old");
  EXPECT_NE(why.find("cert.pem is refused"), std::string::npos) << why;
  EXPECT_NE(why.find("expired on Jan  2 00:00:00 2020"), std::string::npos) << why;
  qs::create_enclave(ks, "/early", 0, {std::time(nullptr) + 10 * 86400, 30});
  why = check(ks, "/early");
  EXPECT_NE(why.find("is not valid before"), std::string::npos) << why;
}

TEST(EnclaveCheck, ACertificateOrPermissionsOfAnotherCaAreRefused) {
  const std::string ks = keystore_with_arm("ca_a");
  const std::string other = keystore_with_arm("ca_b");
  for (const char* f : {"cert.pem", "key.pem"})
    fs::copy_file(other + "/enclaves/arm/" + f, ks + "/enclaves/arm/" + f,
                  fs::copy_options::overwrite_existing);
  std::string why = check(ks, "/arm");
  EXPECT_NE(why.find("cert.pem is refused: it is not signed by the CA of"), std::string::npos)
      << why;
  qs::create_enclave(ks, "/arm", 0, {}, /*renew=*/true);  // our own identity again
  EXPECT_NO_THROW(
      qs::check_enclave(qs::EnclaveFiles::in(ks, "/arm"), "/arm", 0, std::time(nullptr)));
  fs::copy_file(other + "/enclaves/arm/permissions.p7s", ks + "/enclaves/arm/permissions.p7s",
                fs::copy_options::overwrite_existing);
  why = check(ks, "/arm");
  EXPECT_NE(why.find("permissions.p7s is refused: it is not signed by the permissions CA"),
            std::string::npos)
      << why;
}

TEST(EnclaveCheck, AMissingFileOrAnotherEnclavesKeyIsNamed) {
  const std::string ks = keystore_with_arm("missing");
  qs::create_enclave(ks, "/other", 0);
  fs::copy_file(ks + "/enclaves/other/key.pem", ks + "/enclaves/arm/key.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(check(ks, "/arm").find("key.pem is not the private key of"), std::string::npos);
  fs::remove(ks + "/enclaves/arm/permissions.p7s");
  EXPECT_NE(check(ks, "/arm").find("permissions.p7s is missing"), std::string::npos);
  EXPECT_NE(check(ks, "/nowhere").find("enclave /nowhere"), std::string::npos);
}

TEST(Keystore, ACreatedPermissionSurvivesRenewalAndFollowsTheNewCertificate) {
  const std::string ks = temp_dir("renew") + "/ks";
  qs::create_keystore(ks, 0);
  qs::create_enclave(ks, "/ur5e/sim", 0, {qs::parse_iso_utc("2026-01-01T00:00:00", "t"), 400});
  qs::create_permission(ks, "/ur5e/sim", kPolicy, 0);
  const std::string before = read(ks + "/enclaves/ur5e/sim/cert.pem");
  qs::create_enclave(ks, "/ur5e/sim", 0, {}, /*renew=*/true);
  EXPECT_NE(read(ks + "/enclaves/ur5e/sim/cert.pem"), before);
  const qs::Grant g =
      qs::check_enclave(qs::EnclaveFiles::in(ks, "/ur5e/sim"), "/ur5e/sim", 0, std::time(nullptr));
  EXPECT_FALSE(g.allows(0, "rt/ur5e/action", true)) << "renewal widened the permissions";
  EXPECT_TRUE(g.allows(0, "rt/ur5e/transition", true));
  EXPECT_GT(g.not_after, std::time(nullptr) + 3000L * 86400);  // the new 3650-day validity
}

// --- secured participants -------------------------------------------------------------------

// Sets the ROS_SECURITY_* variables for the scope of a test.
class SecurityEnvironment {
 public:
  SecurityEnvironment(const std::string& keystore, const char* strategy) {
    setenv("ROS_SECURITY_ENABLE", "true", 1);
    setenv("ROS_SECURITY_KEYSTORE", keystore.c_str(), 1);
    setenv("ROS_SECURITY_STRATEGY", strategy, 1);
  }
  ~SecurityEnvironment() {
    for (const char* v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_KEYSTORE", "ROS_SECURITY_STRATEGY",
                          "ROS_SECURITY_ENCLAVE_OVERRIDE"})
      unsetenv(v);
  }
};

qm::msg::Observation observation(uint32_t step) {
  qm::msg::Observation o;
  o.step(step);
  o.values(std::vector<float>(4, 0.25f));
  return o;
}

TEST(SecuredNodes, OnlyParticipantsOfTheKeystoreHearEachOther) {
  const int domain = qm::testing::private_domain();
  const std::string ks = temp_dir("secured") + "/ks";
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  qs::create_keystore(ks, domain);
  for (const char* e : {"/ur5e/sim", "/ur5e/policy"}) {
    qs::create_enclave(ks, e, domain);
    qs::create_permission(ks, e, kPolicy, domain);
  }
  // An outsider first (no security): it must hear nothing of what the secured nodes say.
  qm::Node outsider("outsider", qm::NodeOptions{domain});
  std::atomic<int> outsider_got{0};
  auto spy = outsider.create_subscription<qm::msg::Observation>(
      "/ur5e/observation", qm::Qos::reliable(),
      [&](const qm::msg::Observation&) { ++outsider_got; });
  EXPECT_FALSE(outsider.security().enabled);
  SecurityEnvironment env(ks, "Enforce");
  qm::NodeOptions sim_options{domain};
  sim_options.enclave = "/ur5e/sim";
  qm::NodeOptions policy_options{domain};
  policy_options.enclave = "/ur5e/policy";
  qm::Node sim("sim", sim_options);
  qm::Node policy("policy", policy_options);
  EXPECT_TRUE(sim.security().enabled);
  EXPECT_EQ(sim.security().enclave, "/ur5e/sim");
  std::atomic<int> got{0};
  auto sub = policy.create_subscription<qm::msg::Observation>(
      "/ur5e/observation", qm::Qos::reliable(), [&](const qm::msg::Observation&) { ++got; });
  auto pub = sim.create_publisher<qm::msg::Observation>("/ur5e/observation", qm::Qos::reliable());
  for (int i = 0; i < 200 && got.load() < 20; ++i) {
    pub->publish(observation(static_cast<uint32_t>(i)));
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GE(got.load(), 20) << "the secured nodes did not hear each other";
  EXPECT_EQ(outsider_got.load(), 0) << "a participant without a certificate heard the graph";
  // The outsider tried to join: each secured node counted (and logged) its failed handshake.
  for (int i = 0; i < 100 && sim.security().unauthorized_peers == 0; ++i)
    std::this_thread::sleep_for(50ms);
  EXPECT_GE(sim.security().unauthorized_peers, 1u);
  EXPECT_EQ(outsider.security().unauthorized_peers, 0u);  // unsecured: it authenticates no one
  // The policy enclave may not publish observations: named before Fast DDS refuses it.
  const std::string why = config_error([&] {
    policy.create_publisher<qm::msg::Observation>("/ur5e/observation", qm::Qos::reliable());
  });
  EXPECT_NE(why.find("does not allow publishing /ur5e/observation (rt/ur5e/observation): topic "
                     "not permitted"),
            std::string::npos)
      << why;
  unsetenv("ROS_DOMAIN_ID");
}

TEST(SecuredNodes, EnforceRefusesABadEnclaveAndPermissiveStartsUnsecured) {
  const int domain = qm::testing::private_domain();
  const std::string ks = temp_dir("strategy") + "/ks";
  qs::create_keystore(ks, domain);
  qm::NodeOptions options{domain};
  options.enclave = "/not_there";
  {
    SecurityEnvironment env(ks, "Enforce");
    const std::string why = config_error([&] { qm::Node n("n", options); });
    EXPECT_NE(why.find("enclave /not_there"), std::string::npos) << why;
    EXPECT_NE(why.find("is missing"), std::string::npos) << why;
    setenv("ROS_SECURITY_STRATEGY", "Strict", 1);
    EXPECT_NE(config_error([&] { qm::Node n("n", options); }).find("'Strict'"), std::string::npos);
  }
  {
    SecurityEnvironment env(ks, "Permissive");
    qm::Node n("n", options);
    EXPECT_FALSE(n.security().enabled);
  }
  {
    SecurityEnvironment env(ks, "Enforce");
    qs::create_enclave(ks, "/good", domain);
    setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/good", 1);  // wins over the node's /not_there
    qm::Node n("n", options);
    EXPECT_EQ(n.security().enclave, "/good");
  }
}

}  // namespace
