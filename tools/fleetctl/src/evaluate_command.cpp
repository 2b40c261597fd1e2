// fleetctl evaluate: accuracy of a solve against a simulated truth (docs/accuracy.md).
#include <cstdio>

#include "commands.h"
#include "roadfleet/pipeline/evaluation.h"

namespace fleetctl {
namespace {

struct EvaluateArgs {
  std::string solve, truth, out;
};

void run_evaluate(const EvaluateArgs& a) {
  using namespace roadfleet;
  EvaluationSummary s;
  try {
    s = evaluate_solve(a.solve, a.truth);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  // Chainage error: the shift of the truth that best matches the estimate (its datum
  // error, from GPS), and the band correlation at that shift. IRI-filtered: the
  // AASHTO R 56 cross-correlation (>= 0.90 "accurate") at its best offset.
  std::printf("%-16s %-22s %9s %9s %9s %9s %8s %9s %9s %8s %8s\n", "section", "status", "band err", "band corr",
              "IRI est", "IRI true", "IRI err", "chain err", "corr@err", "IRI-f rho", "offset");
  for (const auto& e : s.sections)
    std::printf("%-16s %-22s %9.3f %9.3f %9.3f %9.3f %7.1f%% %+8.2fm %9.3f %9.3f %+7.2fm\n", e.section_id.c_str(),
                e.status.c_str(), e.band_error, e.band_correlation, e.iri_estimate_m_per_km, e.iri_true_m_per_km,
                100 * e.iri_error, e.chainage_offset_m, e.shifted_band_correlation, e.iri_filtered_correlation,
                e.iri_filtered_offset_m);
  std::printf("median: band err %.3f, band corr %.3f, IRI err %.1f %%, IRI-filtered rho %.3f\n", s.median_band_error,
              s.median_band_correlation, 100 * s.median_iri_error, s.median_iri_filtered_correlation);
  std::printf("worst:  band err %.3f, band corr %.3f, IRI err %.1f %%, IRI-filtered rho %.3f, chainage err %.2f m"
              " (band corr %.3f there)  (%zu section(s) without profile)\n",
              s.worst_band_error, s.worst_band_correlation, 100 * s.worst_iri_error, s.worst_iri_filtered_correlation,
              s.worst_chainage_offset_m, s.worst_shifted_band_correlation, s.sections_without_profile);
  if (!a.out.empty()) write_evaluation_csv(a.out, s);
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto a = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Compare a solve with the truth of a simulated campaign");
  cmd->add_option("--solve", a->solve, "output directory of fleetctl solve")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--truth", a->truth, "truth directory of fleetctl simulate (DIR/truth)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", a->out, "write the per-section table as CSV");
  cmd->callback([a] { run_evaluate(*a); });
}

}  // namespace fleetctl
