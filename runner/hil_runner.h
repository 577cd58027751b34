// The one HIL runner: what `hils run`, `hils run --all` and the integration tests run.
//
// softplc:   the gateway (lockstep, its own thread, an ephemeral loopback port) and the soft-PLC
//            (the calling thread) over real loopback Modbus/TCP. An operator write of ahc_mode
//            goes in before the first scan, as an HMI would do it.
// s7:        the same, with the soft-PLC running the S7-1500 program (iec_programs/s7/), whose
//            MB_CLIENT jobs do its I/O; the runtime writes step_request after the scan's jobs.
// reference: the offline plant with the native AHC law (sim/offline_run.h), no network.
// none:      the same case uncontrolled, offline: the baseline of every reduction.
//
// Every case returns its summary as the struct summary.json was written from (never read back
// from the file), so a reduction compares two KPIs of the one accumulator (sim/results/kpi.h).
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "plc_emulator/runtime/scan_runtime.h"
#include "sim/results/kpi.h"
#include "sim/scenario.h"

namespace hils::runner {

enum class Controller { kSoftplc, kS7, kReference, kNone };
/// "softplc" | "s7" | "reference" | "none"; nullopt otherwise.
std::optional<Controller> ControllerFromName(const std::string& name);
std::string ControllerName(Controller c);

/// The AHC mode an operator writes to ahc_mode: ahc 0, paper 1, off 2; nullopt otherwise.
std::optional<int> AhcModeValue(const std::string& mode);

struct HilOptions {
  Controller controller = Controller::kSoftplc;
  std::string mode = "ahc";          // ahc | paper | off (soft-PLC only)
  std::optional<double> duration_s;  // plant seconds; default the scenario's
  std::string out_dir;               // results folder; empty = no files
  // Soft-PLC run (defaults: the project's program, binding and map, under HILS_SOURCE_DIR when
  // not found relative to the working directory).
  std::string program, io, map;
  std::vector<std::string> sources;  // s7: SCL sources (default iec_programs/s7)
  double cycle_ms = 10.0;            // PLC cycle = lockstep quantum
  double pace = 0.0;                 // lockstep pacing, x real time; 0 = flat out
  bool fused_lockstep = true;        // one FC23 per cycle (plc::RuntimeOptions::fused_lockstep)
  std::string http;                  // web view HOST:PORT; empty = none
  bool http_control = false;
  std::string web_root;  // built front end; empty = the gateway's default
  // Soft-PLC lines and the gateway's event lines (the events.log text, as `hils gateway` shows
  // them); null = silent.
  std::function<void(const std::string&)> log;
  std::function<void(uint16_t http_port)> on_http;  // told the web view's port once bound
  // Set (Ctrl-C) to end the run early with what ran; the summary's metadata then says
  // "interrupted". Null: the run goes to its duration.
  const std::atomic<bool>* stop = nullptr;
};

struct CaseResult {
  std::string name;  // scenario name, e.g. "case_1-3"
  Controller controller = Controller::kSoftplc;
  std::string mode;  // soft-PLC AHC mode
  std::string out_dir;
  sim::RunSummary summary;  // what summary.json holds
  double wall_s = 0.0;
  std::optional<plc::RuntimeReport> plc;  // soft-PLC runs only (softplc and s7)

  sim::KpiFigures figures() const;  // labelled for a KPI table
  bool plc_stopped() const { return plc && plc->stopped; }
};

/// Runs one case. Throws std::runtime_error (and config/ST errors) when it cannot start.
CaseResult RunCase(const sim::Scenario& scenario, const HilOptions& options);

/// The same case uncontrolled (controller none, offline) over the same duration.
CaseResult RunUncontrolled(const sim::Scenario& scenario, std::optional<double> duration_s,
                           const std::string& out_dir);

/// The path of the AHC law's instance (FB AHC_CONTROL) in the program a soft-PLC run runs:
/// "ctl" in AHC_MAIN (softplc), "\"AHC_Control_DB\"" in the S7 program (s7).
std::string LawInstance(Controller c);

/// The start values a soft-PLC run sets (plc::SoftplcConfig::start_values): the scenario's
/// `controller:` law parameters (sim/control/law_start_values.h) in LawInstance, with the FB's
/// `cycle` (CONT_C CYCLE) = options.cycle_ms, the cycle the PLC runs (the case's cycle_s is
/// the reference controller's).
std::vector<std::string> PlcStartValues(const sim::Scenario& scenario, const HilOptions& options);

/// A project file: `path` when it exists (or is absolute), else the same path under the source
/// tree (HILS_SOURCE_DIR) when that exists, else `path` as given (so an error names it). The
/// one resolver of the `hils` subcommands' default and relative paths.
std::string ProjectPath(const std::string& path);

}  // namespace hils::runner
