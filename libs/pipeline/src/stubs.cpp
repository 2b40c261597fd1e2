// Temporary: implementations in progress.
#include <stdexcept>

#include "roadfleet/pipeline/alignment.h"
#include "roadfleet/pipeline/evaluation.h"
#include "roadfleet/pipeline/section_solver.h"
#include "roadfleet/pipeline/solve_outputs.h"
#include "roadfleet/pipeline/svg_plot.h"

namespace roadfleet {
namespace {
[[noreturn]] void todo(const char* f) { throw std::logic_error(std::string(f) + ": not implemented yet"); }
}  // namespace
PipelineConfig parse_pipeline_config(const YAML::Node&, const std::string&) { todo("parse_pipeline_config"); }
PipelineConfig load_pipeline_config(const std::filesystem::path&) { todo("load_pipeline_config"); }
double wheelbase_for(const PipelineConfig& c, const std::string& id) {
  auto it = c.wheelbase_m.find(id);
  return it == c.wheelbase_m.end() ? c.default_wheelbase_m : it->second;
}
std::string section_file_stem(std::string_view) { todo("section_file_stem"); }
void write_solve_outputs(const std::filesystem::path&, const RoadNetwork&, const SolveReport&, const CalibrationBook&) {
  todo("write_solve_outputs");
}
std::string section_plot_svg(const SectionResult&) { todo("section_plot_svg"); }
std::vector<double> nice_ticks(double, double, int) { todo("nice_ticks"); }
std::string render_svg(const SvgPlot&) { todo("render_svg"); }
}  // namespace roadfleet
