// The soft-PLC runtime against the real gateway (in-process, ephemeral loopback port) in lockstep,
// with a toy plant whose closed-loop response is known in closed form, so the protocol contract
// (batched reads, FC16 outputs, step_request quantum, sample_id echo) is checked end to end
// independently of the physics. Also: two runs give a byte-identical timeseries.csv.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "gateway/gateway.h"
#include "gateway/register_image.h"
#include "plc_emulator/runtime/fake_program.h"
#include "plc_emulator/runtime/modbus_tcp_transport.h"
#include "plc_emulator/runtime/scan_runtime.h"
#include "sim/plant_interface.h"

namespace hils {
namespace {

using sim::Signal;

// d(depth)/dt = valve_cmd * 1 m/s (valve fraction), explicit Euler at 1 ms.
class ToyPlant : public sim::PlantInterface {
 public:
  double dt_s() const override { return 0.001; }
  void Step(const sim::PlantCommand& cmd) override {
    last_ = cmd;
    depth_ += (cmd.safe_state ? 0.0 : cmd.valve_cmd) * 1.0 * dt_s();
    t_ += dt_s();
    ++n_;
  }
  sim::SignalFrame Sample() const override {
    sim::SignalFrame f{};
    sim::At(f, Signal::kSimTime) = t_;
    sim::At(f, Signal::kManifoldDepth) = depth_;
    sim::At(f, Signal::kTargetDepth) = last_.target_depth_m;
    sim::At(f, Signal::kLoweringSpeed) = last_.lowering_speed_mps;
    sim::At(f, Signal::kValveCmd) = last_.valve_cmd;
    sim::At(f, Signal::kRopePayout) = 100 + depth_;
    sim::At(f, Signal::kSampleId) = static_cast<double>(n_);  // the plant stamps its steps
    if (last_.safe_state) sim::At(f, Signal::kPlantStatus) = sim::kStatusSafeState;
    return f;
  }
  double initial_target_depth_m() const override { return 10.0; }
  double initial_lowering_speed_mps() const override { return 0.0; }
  long warnings() const override { return 0; }

 private:
  double depth_ = 0.0, t_ = 0.0;
  long n_ = 0;
  sim::PlantCommand last_;
};

constexpr double kGainPctPerM = 5.0;

struct LoopResult {
  double depth_m = 0;
  plc::RuntimeReport report;
  gateway::GatewayStats gw;
  double echo = 0;
};

LoopResult RunLoop(int cycles, const std::string& out_dir) {
  gateway::GatewayOptions go;
  go.map = gateway::LoadGatewayMap(HILS_SOURCE_DIR "/config/register_map.yaml");
  go.port = 0;
  go.clock = gateway::ClockMode::kLockstep;
  go.quantum_s = 0.010;
  go.out_dir = out_dir;
  go.heartbeat_timeout_s = 0;
  auto plant = std::make_unique<ToyPlant>();
  gateway::Gateway gw(go, std::move(plant));
  std::thread gt([&] { gw.Run(); });

  plc::testing::FakeProgram prog({{"depth", "REAL"},
                                  {"sp", "REAL"},
                                  {"sid", "UDINT"},
                                  {"valve", "REAL"},
                                  {"hb", "UINT"},
                                  {"echo", "UDINT"}},
                                 [](plc::testing::FakeProgram& p, int64_t) {
                                   p["valve"] = std::clamp(kGainPctPerM * (p["sp"] - p["depth"]),
                                                           -100.0, 100.0);
                                   p["hb"] = std::fmod(p["hb"] + 1, 65536);
                                   p["echo"] = p["sid"];
                                 });
  const auto bindings = plc::LoadIoBindings(config::Node::LoadString(R"(
bindings:
  - {variable: depth, signal: manifold_depth, direction: input}
  - {variable: sid, signal: sample_id, direction: input}
  - {variable: sp, signal: target_depth, direction: input}
  - {variable: valve, signal: valve_cmd, direction: output, safe: 0}
  - {variable: hb, signal: plc_heartbeat, direction: output, safe: hold}
  - {variable: echo, signal: sample_id_echo, direction: output, safe: hold}
)",
                                                                     "io.yaml"));
  plc::ModbusTcpOptions mo;
  mo.port = gw.port();
  plc::ModbusTcpTransport io(mo);
  plc::RuntimeOptions ro;
  ro.lockstep = true;
  ro.max_cycles = cycles;
  plc::ScanRuntime rt(prog, plc::BuildIoPlan(bindings, go.map.entries, "map", prog), io, ro,
                      [](const std::string&) {});
  std::atomic<bool> stop{false};
  LoopResult r;
  r.report = rt.Run(stop);
  r.echo = prog["echo"];
  r.depth_m = prog["depth"];
  gw.Stop();
  gt.join();
  r.gw = gw.stats();
  return r;
}

TEST(GatewayLoop, LockstepQuantumAndClosedForm) {
  const LoopResult r = RunLoop(200, "");
  EXPECT_EQ(r.report.cycles, 200);
  EXPECT_EQ(r.report.modbus_exceptions, 0);
  EXPECT_EQ(r.gw.exceptions, 0);
  EXPECT_EQ(r.gw.steps, 200 * 10);  // one 10 ms quantum of 1 ms steps per step_request
  // Valve held over a quantum: e_{n+1} = e_n (1 - k/100 * 1 m/s * 10 ms); the depth the
  // program read last is e after 199 quanta.
  const double e199 = 10.0 * std::pow(1 - kGainPctPerM / 100 * 0.010, 199);
  EXPECT_NEAR(r.depth_m, 10.0 - e199, 1e-4);
  // The PLC echoed the sample id it read: 199 quanta of 10 steps.
  EXPECT_EQ(r.echo, 1990);
  // Lockstep has no stale cycle: each output is written against the very sample it was computed
  // from, before the plant moves on, so the gateway's loop latency is exactly zero.
  EXPECT_GT(r.gw.loop_latency.samples, 100);
  EXPECT_EQ(r.gw.loop_latency.max_ms, 0.0);
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(GatewayLoop, LockstepTimeseriesIsByteIdentical) {
  const auto base = std::filesystem::temp_directory_path() / "hils_gateway_loop_test";
  std::filesystem::remove_all(base);
  RunLoop(150, (base / "a").string());
  RunLoop(150, (base / "b").string());
  const std::string a = Slurp((base / "a" / "timeseries.csv").string());
  const std::string b = Slurp((base / "b" / "timeseries.csv").string());
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace hils
