#include <gtest/gtest.h>

#include <cstdlib>

#include "roadfleet/transport/config.h"

using roadfleet::transport::ConfigError;
using roadfleet::transport::DdsConfig;

namespace {

const std::filesystem::path kDdsDir = std::filesystem::path(ROADFLEET_SOURCE_DIR) / "config" / "dds";

std::string error_of(const std::string& yaml) {
  try {
    DdsConfig::parse(yaml, kDdsDir, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TransportConfig, LoadsRepositoryConfig) {
  const auto cfg = DdsConfig::load(kDdsDir / "dds.yaml");
  EXPECT_EQ(cfg.domain_id, 42);
  EXPECT_EQ(cfg.participant_profile, "rf_participant_udp_loopback");
  EXPECT_TRUE(std::filesystem::is_regular_file(cfg.qos_file));
  EXPECT_EQ(cfg.qos_file.filename(), "qos_profiles.xml");
  EXPECT_EQ(cfg.service_id("fleet_solver", "x"), "fleet-solver-1");
  EXPECT_EQ(cfg.service_id("nope", "fallback"), "fallback");
}

TEST(TransportConfig, ErrorsNameTheField) {
  EXPECT_NE(error_of("dds: {qos_file: qos_profiles.xml}").find("'dds.domain_id': missing"), std::string::npos);
  const auto range = error_of("dds:\n  domain_id: 300\n  qos_file: qos_profiles.xml\n");
  EXPECT_NE(range.find("test.yaml:2: field 'dds.domain_id'"), std::string::npos) << range;
  EXPECT_NE(range.find("0..232"), std::string::npos) << range;
  EXPECT_NE(error_of("dds: {domain_id: abc, qos_file: qos_profiles.xml}").find("'dds.domain_id'"), std::string::npos);
  EXPECT_NE(error_of("dds: {domain_id: 1}").find("'dds.qos_file': missing"), std::string::npos);
  const auto nofile = error_of("dds: {domain_id: 1, qos_file: nowhere.xml}");
  EXPECT_NE(nofile.find("'dds.qos_file': file not found"), std::string::npos) << nofile;
  EXPECT_NE(error_of("dds: {domain_id: 1, qos_file: qos_profiles.xml, participant_profile: ''}")
                .find("'dds.participant_profile'"),
            std::string::npos);
  EXPECT_NE(error_of("dds: {domain_id: 1, qos_file: qos_profiles.xml}\nservices: [a, b]\n").find("'services'"),
            std::string::npos);
  EXPECT_NE(error_of("nodds: 1").find("'dds': missing"), std::string::npos);
  EXPECT_NE(error_of("dds: [1, 2").find("invalid YAML"), std::string::npos);
}

TEST(TransportConfig, EnvironmentOverridesDomain) {
  auto cfg = DdsConfig::parse("dds: {domain_id: 1, qos_file: qos_profiles.xml}", kDdsDir, "t");
  ::setenv("ROADFLEET_DDS_DOMAIN", "17", 1);
  cfg.apply_env_overrides();
  EXPECT_EQ(cfg.domain_id, 17);
  ::setenv("ROADFLEET_DDS_DOMAIN", "999", 1);
  try {
    cfg.apply_env_overrides();
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ROADFLEET_DDS_DOMAIN"), std::string::npos);
  }
  ::unsetenv("ROADFLEET_DDS_DOMAIN");
}

TEST(TransportConfig, SecurityOffByDefaultAndFromYaml) {
  const auto repo = DdsConfig::load(kDdsDir / "dds.yaml");
  EXPECT_FALSE(repo.security.enabled);
  EXPECT_EQ(repo.security.dir, (kDdsDir.parent_path().parent_path() / "var" / "security").lexically_normal());
  const auto cfg = DdsConfig::parse(
      "dds: {domain_id: 1, qos_file: qos_profiles.xml}\nsecurity: {enabled: true, dir: /run/pki}\n", kDdsDir, "t");
  EXPECT_TRUE(cfg.security.enabled);
  EXPECT_EQ(cfg.security.dir, "/run/pki");
  EXPECT_TRUE(cfg.security.role.empty());
  const auto bad = error_of("dds: {domain_id: 1, qos_file: qos_profiles.xml}\nsecurity:\n  enabled: maybe\n");
  EXPECT_NE(bad.find("test.yaml:3: field 'security.enabled': must be true or false"), std::string::npos) << bad;
  EXPECT_NE(error_of("dds: {domain_id: 1, qos_file: qos_profiles.xml}\nsecurity: {enable: true}\n")
                .find("'security.enable': unknown key"),
            std::string::npos);
}

TEST(TransportConfig, SecurityEnvironmentAndRole) {
  auto cfg = DdsConfig::parse("dds: {domain_id: 1, qos_file: qos_profiles.xml}", kDdsDir, "t");
  ::setenv("ROADFLEET_DDS_SECURITY", "1", 1);
  ::setenv("ROADFLEET_DDS_SECURITY_DIR", "/tmp/pki-x", 1);
  ::setenv("ROADFLEET_DDS_SECURITY_ROLE", "fleetctl-admin", 1);
  cfg.apply_env_overrides();
  cfg.security.set_default_role("fleetctl");  // the environment's role wins
  EXPECT_TRUE(cfg.security.enabled);
  EXPECT_EQ(cfg.security.dir, "/tmp/pki-x");
  EXPECT_EQ(cfg.security.role, "fleetctl-admin");
  ::setenv("ROADFLEET_DDS_SECURITY", "perhaps", 1);
  EXPECT_THROW(cfg.apply_env_overrides(), ConfigError);
  ::unsetenv("ROADFLEET_DDS_SECURITY");
  ::unsetenv("ROADFLEET_DDS_SECURITY_DIR");
  ::unsetenv("ROADFLEET_DDS_SECURITY_ROLE");

  roadfleet::transport::DdsSecurity sec;
  sec.enabled = true;
  sec.set_default_role("fleet-solver");
  EXPECT_EQ(sec.role, "fleet-solver");
  try {
    (void)sec.participant_properties();
    ADD_FAILURE() << "no dir: expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'security.dir'"), std::string::npos) << e.what();
  }
  sec.dir = std::filesystem::temp_directory_path() / "rf-no-such-pki";
  try {
    (void)sec.participant_properties();
    ADD_FAILURE() << "missing files: expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("role 'fleet-solver'"), std::string::npos) << m;
    EXPECT_NE(m.find("make_certs.sh"), std::string::npos) << m;
  }
  sec.role = "../etc";
  EXPECT_THROW((void)sec.participant_properties(), ConfigError);
}
