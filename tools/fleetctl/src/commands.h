#pragma once
// Each fleetctl subcommand registers itself on the app and runs through its callback.
#include <CLI/CLI.hpp>

namespace fleetctl {

/// Exit codes of fleetctl (README): 0 done, 1 failed, 2 bad command line, 3 bad input file.
enum ExitCode : int { kOk = 0, kFailed = 1, kUsage = 2, kBadInput = 3 };

/// Thrown by commands for bad input files; main maps it to kBadInput.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void add_invert_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_solve_command(CLI::App& app);
/// status, sections, show, vehicles, export, resolve (DDS; dds_commands.cpp).
void add_dds_commands(CLI::App& app);
void add_evaluate_command(CLI::App& app);

}  // namespace fleetctl
