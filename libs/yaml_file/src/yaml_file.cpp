#include "roadfleet/yaml_file/yaml_file.h"

#include <algorithm>
#include <stdexcept>

namespace roadfleet {

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path.string() + ": cannot be read");
  } catch (const YAML::Exception& e) {
    // yaml-cpp's what() repeats the mark as "yaml-cpp: error at line L, column C"; the
    // message alone with our own "file:line" reads like a compiler error.
    throw std::runtime_error(path.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

std::string yaml_location(std::string_view source, const YAML::Node& node) {
  std::string out(source);
  if (node.IsDefined() && node.Mark().line >= 0) out += ":" + std::to_string(node.Mark().line + 1);
  return out;
}

void reject_unknown_keys(const YAML::Node& map, std::initializer_list<std::string_view> known, std::string_view source,
                         std::string_view where) {
  if (!map.IsMap()) return;
  for (const auto& kv : map) {
    const auto key = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string expected;
    for (const auto k : known) expected += (expected.empty() ? "" : ", ") + std::string(k);
    throw std::runtime_error(yaml_location(source, kv.first) + ": " + (where.empty() ? "" : std::string(where) + ".") +
                             key + ": unknown key (expected " + expected + ")");
  }
}

}  // namespace roadfleet
