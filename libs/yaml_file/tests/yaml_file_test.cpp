#include "roadfleet/yaml_file/yaml_file.h"

#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace roadfleet {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const auto& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlFile, MissingFileSaysCannotBeRead) {
  const auto msg = error_of([] { load_yaml_file("/nonexistent/roadfleet.yaml"); });
  EXPECT_EQ(msg, "/nonexistent/roadfleet.yaml: cannot be read");
}

TEST(YamlFile, SyntaxErrorNamesFileAndLine) {
  const auto path = write_file("bad.yaml", "a: 1\nb: [1, 2\nc: 3\n");
  const auto msg = error_of([&] { load_yaml_file(path); });
  EXPECT_EQ(msg.rfind(path.string() + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find(":3: "), std::string::npos) << msg;  // the unclosed list is noticed on line 3
}

TEST(YamlFile, UnknownKeyNamesLineKeyAndTheKnownOnes) {
  const auto path = write_file("keys.yaml", "road:\n  length_m: 100\n  lenght_m: 200\n");
  const YAML::Node root = load_yaml_file(path);
  EXPECT_NO_THROW(reject_unknown_keys(root, {"road"}, path.string()));
  const auto msg = error_of([&] { reject_unknown_keys(root["road"], {"length_m", "class"}, path.string(), "road"); });
  EXPECT_EQ(msg, path.string() + ":3: road.lenght_m: unknown key (expected length_m, class)");
}

TEST(YamlFile, LocationWithoutMarkIsTheSource) {
  EXPECT_EQ(yaml_location("cfg.yaml", YAML::Node()), "cfg.yaml");
  EXPECT_EQ(yaml_location("cfg.yaml", YAML::Load("a: 1")["a"]), "cfg.yaml:1");
}

}  // namespace
}  // namespace roadfleet
