#include "plc_emulator/runtime/softplc.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "config/loader/register_map.h"

namespace hils::plc {

std::vector<std::string> ProjectSources(const SoftplcConfig& config) {
  namespace fs = std::filesystem;
  std::vector<std::string> out = config.program_files;
  if (!config.project_folder || config.program_files.empty()) return out;
  fs::path dir = fs::path(config.program_files.front()).parent_path();
  if (dir.empty()) dir = ".";
  std::vector<std::string> extra;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".st") continue;
    const bool given = std::any_of(out.begin(), out.end(), [&](const std::string& p) {
      return fs::equivalent(fs::path(p), e.path(), ec);
    });
    if (!given) extra.push_back(e.path().string());
  }
  std::sort(extra.begin(), extra.end());
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

std::vector<std::string> UnboundInputs(StScanProgram& program, const IoPlan& plan) {
  std::vector<std::string> out;
  for (const auto& v : program.instance().Variables()) {
    if (v.section != "VAR_INPUT") continue;
    const bool bound = std::any_of(plan.inputs.begin(), plan.inputs.end(), [&](const IoPoint& p) {
      return p.variable.size() == v.name.size() &&
             std::equal(p.variable.begin(), p.variable.end(), v.name.begin(),
                        [](char a, char b) { return std::tolower(a) == std::tolower(b); });
    });
    if (!bound) out.push_back(v.name);
  }
  return out;
}

Softplc::Softplc(const SoftplcConfig& config, LogFn log) {
  const config::RegisterMap map = config::LoadRegisterMap(config.map_file, {});
  const IoBindingConfig io_cfg = LoadIoBindingsFile(config.io_file);
  const std::string name = !config.program_name.empty() ? config.program_name : io_cfg.program;
  if (name.empty()) {
    throw config::ConfigError(config.io_file + ":1: program: no PROGRAM named (here or --name)");
  }
  program_ = StScanProgram::FromFiles(ProjectSources(config), name);
  IoPlan plan = BuildIoPlan(io_cfg, map.entries, config.map_file, *program_);
  if (config.runtime.lockstep && !plan.step_request) {
    throw config::ConfigError(config.map_file + ":1: lockstep needs an entry bound to signal '" +
                              io_cfg.lockstep_signal + "'");
  }
  for (const std::string& v : UnboundInputs(*program_, plan)) {
    const std::string msg = config.io_file + ": warning: VAR_INPUT '" + v +
                            "' of the program is not bound and keeps its initial value";
    if (log) {
      log(msg);
    } else {
      std::fprintf(stderr, "%s\n", msg.c_str());
    }
  }
  io_ = std::make_unique<ModbusTcpTransport>(config.modbus);
  runtime_ = std::make_unique<ScanRuntime>(*program_, std::move(plan), *io_, config.runtime,
                                           std::move(log));
}

}  // namespace hils::plc
