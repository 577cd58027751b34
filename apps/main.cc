// hils: the AHC-HILS command line. See README.md and docs/architecture.md.
#include <cstdio>
#include <exception>

#include "apps/commands.h"
#include "config/loader/config_node.h"

namespace hils::apps {
int& ExitCode() {
  static int code = 0;
  return code;
}
}  // namespace hils::apps

int main(int argc, char** argv) {
  CLI::App app{"AHC-HILS: PLC-in-the-loop test bench for active heave compensation"};
  app.require_subcommand(1);
  hils::apps::AddSimCommand(app);
  hils::apps::AddVesselCommand(app);
  hils::apps::AddGatewayCommand(app);
  hils::apps::AddRegmapCommand(app);
  hils::apps::AddStCommand(app);
  hils::apps::AddSoftplcCommand(app);
  hils::apps::AddRunCommand(app);
  hils::apps::AddReportCommand(app);
  hils::apps::AddScenarioCommand(app);
  hils::apps::AddSweepCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every usage error exits 2, as configuration errors do.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const hils::config::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return hils::apps::ExitCode();
}
