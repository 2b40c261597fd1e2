#pragma once
// Loading a YAML file and checking its keys, with errors a user can act on:
// "<file>:<line>: <what was expected>".
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace roadfleet {

/// Parses `path`. Throws std::runtime_error "<path>: cannot be read" when the file cannot
/// be opened and "<path>:<line>: <parser message>" when it is not YAML.
YAML::Node load_yaml_file(const std::filesystem::path& path);

/// "<source>:<line>" of `node` (1-based line), or just `source` when the node has no mark
/// (built in code, or absent).
std::string yaml_location(std::string_view source, const YAML::Node& node);

/// Throws std::runtime_error "<source>:<line>: <where>.<key>: unknown key (expected a, b, ...)"
/// for the first key of the mapping `map` not in `known`; `where` may be empty. A node that
/// is not a map is left to the caller.
void reject_unknown_keys(const YAML::Node& map, std::initializer_list<std::string_view> known, std::string_view source,
                         std::string_view where = {});

}  // namespace roadfleet
