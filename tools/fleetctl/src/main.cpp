// fleetctl: roadfleet's admin CLI. Thin: parses the command line and calls libraries.
#include <spdlog/spdlog.h>

#include <iostream>

#include "commands.h"
#include "roadfleet/passfile/pass_csv.h"

int main(int argc, char** argv) {
  CLI::App app{"fleetctl - roadfleet operators' CLI (drive-by road profiles, Keenahan et al. 2019)"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
  fleetctl::add_invert_command(app);
  fleetctl::add_simulate_command(app);
  fleetctl::add_solve_command(app);
#ifdef FLEETCTL_HAS_DDS_COMMANDS  // ROADFLEET_BUILD_DDS
  fleetctl::add_dds_commands(app);
#endif
  fleetctl::add_evaluate_command(app);
  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return fleetctl::kUsage;
  } catch (const fleetctl::InputError& e) {
    std::cerr << "fleetctl: " << e.what() << "\n";
    return fleetctl::kBadInput;
  } catch (const roadfleet::PassFormatError& e) {
    std::cerr << "fleetctl: " << e.what() << "\n";
    return fleetctl::kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "fleetctl: " << e.what() << "\n";
    return fleetctl::kFailed;
  }
  return fleetctl::kOk;
}
