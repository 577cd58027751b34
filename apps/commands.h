// Subcommands of the `hils` executable. Each lives in its own cmd_*.cc and registers itself
// on the root app; the callback it sets returns the process exit code through ExitCode().
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace hils::apps {

void AddSimCommand(CLI::App& app);       // cmd_sim.cc      (issue 2)
void AddVesselCommand(CLI::App& app);    // cmd_vessel.cc   (issue 2)
void AddGatewayCommand(CLI::App& app);   // cmd_gateway.cc  (issue 3)
void AddRegmapCommand(CLI::App& app);    // cmd_regmap.cc   (issue 3)
void AddStCommand(CLI::App& app);        // cmd_st.cc       (issue 4)
void AddSoftplcCommand(CLI::App& app);   // cmd_softplc.cc  (issue 4)
void AddRunCommand(CLI::App& app);       // cmd_run.cc      (issue 4)
void AddReportCommand(CLI::App& app);    // cmd_report.cc   (issue 5)
void AddScenarioCommand(CLI::App& app);  // cmd_scenario.cc (issue 12)
void AddSweepCommand(CLI::App& app);     // cmd_sweep.cc    (issue 15)

/// The built web front end: the build's web/ output (HILS_WEB_ROOT), else build/web in the tree.
std::string DefaultWebRoot();

/// Exit code a subcommand's callback leaves for main() to return.
int& ExitCode();

}  // namespace hils::apps
