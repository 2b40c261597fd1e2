#include "roadfleet/pipeline/section_result.h"

#include <array>
#include <utility>

namespace roadfleet {
namespace {

constexpr std::array<std::pair<SectionStatus, const char*>, 6> kStatusNames{{
    {SectionStatus::solved, "solved"},
    {SectionStatus::fast_path, "calibrated_fast_path"},
    {SectionStatus::insufficient_vehicles, "insufficient_vehicles"},
    {SectionStatus::inconsistent_passes, "inconsistent_passes"},
    {SectionStatus::no_data, "no_data"},
    {SectionStatus::error, "error"},
}};

}  // namespace

const char* to_string(SectionStatus status) {
  for (const auto& [s, name] : kStatusNames)
    if (s == status) return name;
  return "error";
}

std::optional<SectionStatus> parse_section_status(std::string_view text) {
  for (const auto& [s, name] : kStatusNames)
    if (text == name) return s;
  return std::nullopt;
}

}  // namespace roadfleet
