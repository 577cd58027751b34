// Scripted faults as a Modbus client sees them (docs/faults.md): an in-process lockstep gateway,
// a libmodbus client, and for the sensor and actuator kinds the real plant (calm sea). Each test
// also checks the fault's `fault` event in events.log; one checks the timeseries `fault` column
// and the first reaction in summary.json.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/plant.h"
#include "sim/results/recorder.h"
#include "sim/scenario.h"
#include "tests/gateway/gateway_test_util.h"

namespace hils::gateway::testing {
namespace {

using ::testing::HasSubstr;
using SteadyClock = std::chrono::steady_clock;

constexpr int kManifoldDepthReg = 2, kPlantStatusReg = 28, kValveAppliedReg = 30;
constexpr int kValveCmdReg = 10, kStepReg = 15;

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::filesystem::path Dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("hils_fault_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

sim::Fault MakeFault(sim::FaultKind kind, double at_s, double duration_s, double value = 0.0) {
  sim::Fault f;
  f.kind = kind;
  f.at_s = at_s;
  f.duration_s = duration_s;
  f.value = value;
  return f;
}

double ElapsedS(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

// A gateway run of a few lockstep quanta; Stop()ped and joined by the destructor, so the
// events log and summary.json are complete after it.
struct FaultGateway {
  FaultGateway(std::vector<sim::Fault> faults, const std::filesystem::path& dir,
               std::unique_ptr<sim::PlantInterface> plant = nullptr) {
    GatewayOptions o = TestOptions(ClockMode::kLockstep);
    o.out_dir = dir.string();
    o.faults = std::move(faults);
    o.record_every_s = 0.01;
    if (!plant) plant = std::make_unique<FakePlant>(0.001);
    gw = std::make_unique<Gateway>(std::move(o), std::move(plant));
    thread = std::thread([this] { gw->Run(); });
  }
  ~FaultGateway() { Stop(); }
  void Stop() {
    if (!thread.joinable()) return;
    gw->Stop();
    thread.join();
  }
  std::unique_ptr<Gateway> gw;
  std::thread thread;
};

bool Step(Client& c) { return modbus_write_register(c.ctx(), kStepReg, 1) == 1; }

float ReadReal(Client& c, int input_reg) {
  uint16_t r[2] = {0, 0};
  if (modbus_read_input_registers(c.ctx(), input_reg, 2, r) != 2) return -12345.f;
  return RealAbcd(r);
}

TEST(FaultTest, LinkDelayAddsItsTimeToEveryReplyButTheStepRequest) {
  const auto dir = Dir("delay");
  {
    FaultGateway g({MakeFault(sim::FaultKind::kLinkDelay, 0.0, 0.05, 150.0)}, dir);
    Client c(g.gw->port());
    ASSERT_TRUE(c.connected());
    auto t0 = SteadyClock::now();
    ASSERT_TRUE(Step(c));  // t = 0.01: the fault is on; the step itself is exempt
    EXPECT_LT(ElapsedS(t0), 0.1);
    t0 = SteadyClock::now();
    EXPECT_NEAR(ReadReal(c, 0), 0.01f, 1e-6);  // the reply comes, 150 ms late
    EXPECT_GE(ElapsedS(t0), 0.149);
    for (int q = 0; q < 5; ++q) ASSERT_TRUE(Step(c));  // t = 0.06: over
    t0 = SteadyClock::now();
    EXPECT_NEAR(ReadReal(c, 0), 0.06f, 1e-6);
    EXPECT_LT(ElapsedS(t0), 0.1);
  }
  const std::string ev = Slurp(dir / "events.log");
  EXPECT_THAT(ev, HasSubstr("t=0.001 fault: start: link_delay 150 ms at 0 s for 0.05 s"));
  EXPECT_THAT(ev, HasSubstr("t=0.050 fault: end: link_delay 150 ms"));
}

TEST(FaultTest, LinkSilenceReadsRequestsAndNeverAnswersThemButTheStepRequest) {
  const auto dir = Dir("silence");
  {
    FaultGateway g({MakeFault(sim::FaultKind::kLinkSilence, 0.02, 0.03)}, dir);
    Client c(g.gw->port());
    ASSERT_TRUE(c.connected());
    modbus_set_response_timeout(c.ctx(), 0, 300000);
    for (int q = 0; q < 2; ++q) ASSERT_TRUE(Step(c));  // t = 0.02: silent
    uint16_t r[2];
    const auto t0 = SteadyClock::now();
    EXPECT_EQ(modbus_read_input_registers(c.ctx(), 0, 2, r), -1);
    EXPECT_EQ(errno, ETIMEDOUT);
    EXPECT_GE(ElapsedS(t0), 0.29);
    for (int q = 0; q < 3; ++q) ASSERT_TRUE(Step(c)) << q;  // exempt: t = 0.05, over
    EXPECT_NEAR(ReadReal(c, 0), 0.05f, 1e-6);               // the same connection is answered again
    g.Stop();
    EXPECT_EQ(g.gw->summary().extra.at("link_replies_silenced"), 1.0);
  }
  const std::string ev = Slurp(dir / "events.log");
  EXPECT_THAT(ev, HasSubstr("fault: start: link_silence at 0.02 s for 0.03 s"));
  EXPECT_THAT(ev, HasSubstr("fault: end: link_silence"));
}

TEST(FaultTest, LinkCloseClosesTheConnectionsTheyReconnectAndTheFastTripIsTheReaction) {
  const auto dir = Dir("close");
  sim::RunSummary summary;
  {
    FaultGateway g({MakeFault(sim::FaultKind::kLinkClose, 0.03, 0.0)}, dir);
    Client plc(g.gw->port());
    ASSERT_TRUE(plc.connected());
    uint16_t v[2];
    PutRealAbcd(20.0f, v);  // valve_cmd 20 %: this client is the valve writer
    ASSERT_EQ(modbus_write_registers(plc.ctx(), kValveCmdReg, 2, v), 2);
    for (int q = 0; q < 3; ++q) ASSERT_TRUE(Step(plc));  // t = 0.03: closed after this reply
    modbus_set_response_timeout(plc.ctx(), 0, 500000);
    uint16_t r[2];
    EXPECT_EQ(modbus_read_input_registers(plc.ctx(), 0, 2, r), -1);  // the gateway closed it
    Client again(g.gw->port());                                      // may reconnect at once
    ASSERT_TRUE(again.connected());
    uint16_t status = 0;
    ASSERT_EQ(modbus_read_input_registers(again.ctx(), kPlantStatusReg, 1, &status), 1);
    ASSERT_TRUE(Step(again));
    ASSERT_EQ(modbus_read_input_registers(again.ctx(), kPlantStatusReg, 1, &status), 1);
    EXPECT_TRUE(status & sim::kStatusSafeState);  // fast trip: the valve writer was closed
    g.Stop();
    summary = g.gw->summary();
  }
  ASSERT_EQ(summary.faults.size(), 1u);
  EXPECT_EQ(summary.faults[0].reaction, "safe state");
  EXPECT_NEAR(summary.faults[0].reaction_t_s, 0.03, 1e-9);
  const std::string ev = Slurp(dir / "events.log");
  EXPECT_THAT(ev, HasSubstr("t=0.030 fault: start: link_close at 0.03 s: closing 1 Modbus"));
  EXPECT_THAT(ev, HasSubstr(": fault link_close"));
  EXPECT_THAT(ev, HasSubstr("fault: reaction to link_close at 0.03 s: safe state at t=0.030 s"));
  const std::string js = Slurp(dir / "summary.json");
  EXPECT_THAT(js, HasSubstr("\"kind\": \"link_close\""));
  EXPECT_THAT(js, HasSubstr("\"reaction\": \"safe state\", \"reaction_t_s\": 0.03"));
}

// The real plant of the calm case: sensor and actuator faults through the register image.
std::unique_ptr<sim::PlantInterface> CalmPlant(std::vector<sim::Fault> faults) {
  sim::Scenario sc = sim::LoadScenario(SourcePath("config/scenarios/calm.yaml"));
  sc.faults = std::move(faults);
  return sim::MakePlant(sc);
}

sim::Fault SensorFault(sim::FaultKind kind, double at_s, double duration_s, double value = 0.0) {
  sim::Fault f = MakeFault(kind, at_s, duration_s, value);
  f.signal = sim::Signal::kManifoldDepth;
  return f;
}

TEST(FaultTest, SensorFaultsActOnTheRegistersAndTheTimeseriesKeepsTheTruth) {
  const auto dir = Dir("sensor");
  const std::vector<sim::Fault> faults = {
      SensorFault(sim::FaultKind::kSensorBias, 0.02, 0.02, 10.0),   // 0.02..0.04
      SensorFault(sim::FaultKind::kSensorDropout, 0.05, 0.02),      // 0.05..0.07
      SensorFault(sim::FaultKind::kSensorFreeze, 0.08, 0.05),       // 0.08..0.13
      SensorFault(sim::FaultKind::kSensorSpike, 0.14, 0.0, -50.0),  // one step
      SensorFault(sim::FaultKind::kSensorNoise, 0.15, 0.02, 0.5)};  // 0.15..0.17
  std::vector<float> depth;
  {
    FaultGateway g(faults, dir, CalmPlant(faults));
    Client c(g.gw->port());
    ASSERT_TRUE(c.connected());
    uint16_t v[2];
    PutRealAbcd(50.0f, v);  // pay out: the true depth moves
    ASSERT_EQ(modbus_write_registers(c.ctx(), kValveCmdReg, 2, v), 2);
    depth.push_back(ReadReal(c, kManifoldDepthReg));
    for (int q = 1; q <= 18; ++q) {
      ASSERT_TRUE(Step(c));
      depth.push_back(ReadReal(c, kManifoldDepthReg));  // depth[q]: t = q * 10 ms
    }
  }
  const auto ts = sim::ReadTimeseriesCsv((dir / "timeseries.csv").string());
  const int col = ts.Column("manifold_depth_m"), fcol = ts.Column("fault");
  ASSERT_GE(col, 0);
  ASSERT_GE(fcol, 0);
  ASSERT_GE(ts.rows.size(), 18u);
  const auto truth = [&](int q) { return ts.rows[q - 1][col]; };  // row q-1: t = q * 10 ms
  EXPECT_NEAR(depth[1], truth(1), 1e-4);
  EXPECT_NEAR(depth[2], truth(2) + 10.0, 1e-4);  // bias
  EXPECT_NEAR(depth[3], truth(3) + 10.0, 1e-4);
  EXPECT_NEAR(depth[4], truth(4), 1e-4);
  EXPECT_TRUE(std::isnan(depth[5]));  // dropout
  EXPECT_TRUE(std::isnan(depth[6]));
  EXPECT_NEAR(depth[7], truth(7), 1e-4);
  for (int q = 8; q <= 12; ++q) EXPECT_EQ(depth[q], depth[8]) << q;  // freeze
  EXPECT_GT(std::abs(truth(12) - truth(8)), 1e-4);                   // while the truth moved
  EXPECT_NEAR(depth[13], truth(13), 1e-4);
  EXPECT_NEAR(depth[14], truth(14) - 50.0, 1e-4);    // spike: this one step only
  EXPECT_GT(std::abs(depth[15] - truth(15)), 1e-3);  // noise (0.5 m std)
  EXPECT_NEAR(depth[18], truth(18), 1e-4);
  // The fault column: bit i = faults[i].
  EXPECT_EQ(ts.rows[0][fcol], 0);
  EXPECT_EQ(ts.rows[1][fcol], 1);   // t = 0.02
  EXPECT_EQ(ts.rows[4][fcol], 2);   // t = 0.05
  EXPECT_EQ(ts.rows[7][fcol], 4);   // t = 0.08
  EXPECT_EQ(ts.rows[13][fcol], 8);  // t = 0.14
  EXPECT_EQ(ts.rows[14][fcol], 16);
  const std::string ev = Slurp(dir / "events.log");
  for (const char* k :
       {"sensor_bias", "sensor_dropout", "sensor_freeze", "sensor_spike", "sensor_noise"}) {
    EXPECT_THAT(ev, HasSubstr(std::string("fault: start: ") + k + " manifold_depth")) << k;
  }
}

TEST(FaultTest, ValveStuckIsWhatThePlantAppliesWhateverThePlcWrites) {
  const auto dir = Dir("valve");
  const std::vector<sim::Fault> faults = {MakeFault(sim::FaultKind::kValveStuck, 0.02, 0.0, 35.0)};
  {
    FaultGateway g(faults, dir, CalmPlant(faults));
    Client c(g.gw->port());
    ASSERT_TRUE(c.connected());
    uint16_t v[2];
    PutRealAbcd(-10.0f, v);
    ASSERT_EQ(modbus_write_registers(c.ctx(), kValveCmdReg, 2, v), 2);
    ASSERT_TRUE(Step(c));
    EXPECT_NEAR(ReadReal(c, kValveAppliedReg), -10.0f, 1e-4);
    ASSERT_TRUE(Step(c));  // t = 0.02: stuck
    EXPECT_NEAR(ReadReal(c, kValveAppliedReg), 35.0f, 1e-4);
    PutRealAbcd(0.0f, v);  // the PLC closes the valve: the plant does not follow
    ASSERT_EQ(modbus_write_registers(c.ctx(), kValveCmdReg, 2, v), 2);
    ASSERT_TRUE(Step(c));
    EXPECT_NEAR(ReadReal(c, kValveAppliedReg), 35.0f, 1e-4);
    g.Stop();
    ASSERT_EQ(g.gw->summary().faults.size(), 1u);
    EXPECT_EQ(g.gw->summary().faults[0].reaction, "valve_cmd 0");  // the PLC's write, seen
    EXPECT_NEAR(g.gw->summary().faults[0].reaction_t_s, 0.02, 1e-9);
  }
  EXPECT_THAT(Slurp(dir / "events.log"), HasSubstr("fault: start: valve_stuck at 35 % at 0.02 s"));
}

TEST(FaultTest, BrakeFailTheDrumTurnsInSafeState) {
  const auto dir = Dir("brake");
  const std::vector<sim::Fault> faults = {MakeFault(sim::FaultKind::kBrakeFail, 0.0, 0.0)};
  for (const bool failed : {false, true}) {
    FaultGateway g(failed ? faults : std::vector<sim::Fault>{}, dir,
                   CalmPlant(failed ? faults : std::vector<sim::Fault>{}));
    float payout0 = 0, payout1 = 0;
    {
      Client writer(g.gw->port());
      uint16_t v[2];
      PutRealAbcd(30.0f, v);
      ASSERT_EQ(modbus_write_registers(writer.ctx(), kValveCmdReg, 2, v), 2);
      ASSERT_TRUE(Step(writer));
    }  // the valve writer leaves: fast trip to the safe state (valve 0, brake)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    Client c(g.gw->port());
    uint16_t status = 0;
    ASSERT_TRUE(Step(c));
    ASSERT_EQ(modbus_read_input_registers(c.ctx(), kPlantStatusReg, 1, &status), 1);
    ASSERT_TRUE(status & sim::kStatusSafeState);
    payout0 = ReadReal(c, 16);  // rope_payout
    for (int q = 0; q < 100; ++q) ASSERT_TRUE(Step(c));
    payout1 = ReadReal(c, 16);
    if (failed) {
      EXPECT_NE(payout1, payout0) << "the brake does not hold";
    } else {
      EXPECT_EQ(payout1, payout0) << "the brake holds the drum";
    }
    g.Stop();
    if (failed) {
      EXPECT_THAT(Slurp(dir / "events.log"), HasSubstr("fault: start: brake_fail at 0 s"));
    }
  }
}

}  // namespace
}  // namespace hils::gateway::testing
