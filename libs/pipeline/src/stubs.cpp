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
AlignmentResult align_profiles(std::span<const double>, std::span<const double>, double, double, double, double) {
  todo("align_profiles");
}
std::vector<PassSegment> segment_pass(const RoadNetwork&, const Pass&, const PipelineConfig&, std::vector<std::string>*) {
  todo("segment_pass");
}
std::vector<PassSegment> segment_pass(const NetworkProjector&, const Pass&, const PipelineConfig&,
                                      std::vector<std::string>*) {
  todo("segment_pass");
}
CalibrationBook::CalibrationBook(std::size_t n, CalibrationMerge m) : calibrate_sections_(n), merge_(m) {}
void CalibrationBook::add_known(const Vehicle&) { todo("add_known"); }
void CalibrationBook::update(const VehicleCalibration&) { todo("update"); }
void CalibrationBook::set(const VehicleCalibration&) { todo("set"); }
const VehicleCalibration* CalibrationBook::find(std::string_view) const { return nullptr; }
bool CalibrationBook::is_calibrated(std::string_view) const { return false; }
std::vector<VehicleCalibration> CalibrationBook::all() const { return {}; }
SectionResult solve_section(const Section&, std::span<const PassSegment>, CalibrationBook&, const PipelineConfig&) {
  todo("solve_section");
}
std::map<std::string, std::vector<PassSegment>> group_by_section(std::vector<PassSegment>) { todo("group_by_section"); }
std::vector<std::string> calibration_order(const RoadNetwork&, const std::map<std::string, std::vector<PassSegment>>&) {
  todo("calibration_order");
}
SolveReport solve_offline(const RoadNetwork&, const std::vector<Pass>&, const PipelineConfig&, CalibrationBook&,
                          const SolveProgress&) {
  todo("solve_offline");
}
std::string section_file_stem(std::string_view) { todo("section_file_stem"); }
void write_solve_outputs(const std::filesystem::path&, const RoadNetwork&, const SolveReport&, const CalibrationBook&) {
  todo("write_solve_outputs");
}
std::string section_plot_svg(const SectionResult&) { todo("section_plot_svg"); }
std::vector<double> nice_ticks(double, double, int) { todo("nice_ticks"); }
std::string render_svg(const SvgPlot&) { todo("render_svg"); }
SectionEvaluation evaluate_profile(const std::string&, std::span<const double>, std::span<const double>,
                                   const RoadProfile&) {
  todo("evaluate_profile");
}
EvaluationSummary summarise(std::vector<SectionEvaluation>) { todo("summarise"); }
EvaluationSummary evaluate_solve(const std::filesystem::path&, const std::filesystem::path&, bool) {
  todo("evaluate_solve");
}
RoadProfile read_profile_csv(const std::filesystem::path&) { todo("read_profile_csv"); }
void write_evaluation_csv(const std::filesystem::path&, const EvaluationSummary&) { todo("write_evaluation_csv"); }
}  // namespace roadfleet
