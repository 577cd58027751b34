// Cost of the mechanics: one crane/barge DEL step, one rope + manifold + winch plant step, and
// the composed CraneLoadSystem step (DEL every del_step_s / dt plant steps).
#include <benchmark/benchmark.h>

#include "sim/crane/crane_load_system.h"
#include "tests/sim/crane/test_vessel.h"

namespace {

using namespace hils::sim;

struct Rig {
  testing::StandInVessel vessel;
  crane::CraneLoadParams params;
  testing::LinearHydro hydro;
  explicit Rig(double del_step_s) {
    crane::CraneParams cp;
    cp.del_step_s = del_step_s;
    manifold::ManifoldParams mp;
    const crane::BargeParams barge =
        crane::BalancedBarge(cp, vessel.Loading(manifold::SubmergedWeight(mp)));
    params = crane::MakeCraneLoadParams(crane::BuildCrane(cp, barge), rope::RopeParams{}, mp,
                                        winch::WinchParams{}, 1e-3);
    hydro.c = vessel.c_waterplane();
    hydro.damping = vessel.Damping();
    hydro.wave_amplitude << 0, 2e5, 5e6, 4e6, 1e7, 0;
  }
};

void BM_CraneDelStep(benchmark::State& state) {
  const Rig rig(0.005);
  const crane::CraneModel& m = rig.params.crane;
  crane::CraneState s = crane::InitialCraneState(m);
  crane::CraneInputs in;
  in.f_tip_W = Eigen::Vector3d(0, 0, -1.49e6);
  double t = 0.0;
  long iterations = 0, steps = 0;
  for (auto _ : state) {
    in.f_hydro = rig.hydro(crane::Xi(m, s), crane::XiDot(m, s), t);
    s = crane::Step(m, s, in);
    t += m.crane.del_step_s;
    iterations += s.mb.iterations;
    ++steps;
    benchmark::DoNotOptimize(s.mb.q.data());
  }
  state.counters["newton_its_per_step"] = static_cast<double>(iterations) / steps;
  state.counters["refactor_per_1000"] = 1000.0 * s.mb.refactor_count / steps;
  state.counters["residual"] = s.mb.residual;
}
BENCHMARK(BM_CraneDelStep);

void BM_RopeManifoldWinchStep(benchmark::State& state) {
  const Rig rig(0.005);
  const crane::CraneLoadParams& p = rig.params;
  crane::CraneLoadState s = crane::InitialCraneLoadState(p, 197.1);
  double t = 0.0;
  for (auto _ : state) {
    rope::RopeInputs ri;
    ri.p_WT = s.p_WT + Eigen::Vector3d(0, 0, 0.5 * std::sin(0.6 * t));
    ri.p_WM = s.manifold.p_WM;
    ri.v_WM = s.manifold.v_WM;
    ri.length_m = s.winch.payout_m;
    ri.length_rate_mps = winch::RopeSpeed(p.winch, s.winch);
    s.rope = rope::Evaluate(p.rope, ri);
    s.manifold = manifold::Step(p.manifold, s.manifold, {s.rope.f_load_W}, p.dt_s);
    s.winch =
        winch::Step(p.winch, s.winch, {0.1 * std::sin(0.6 * t), s.rope.tension_N, false}, p.dt_s);
    t += p.dt_s;
    benchmark::DoNotOptimize(s.winch.payout_m);
  }
}
BENCHMARK(BM_RopeManifoldWinchStep);

// Whole mechanical plant per 1 ms step (arg = DEL step in ms).
void BM_CraneLoadSystemStep(benchmark::State& state) {
  const Rig rig(state.range(0) * 1e-3);
  crane::CraneLoadState s = crane::InitialCraneLoadState(rig.params, 197.1);
  for (auto _ : state) {
    const double t = crane::Time(rig.params, s);
    const crane::Vector6d f =
        crane::NeedsBargeForce(s) ? rig.hydro(s.xi1, s.xi_dot1, t) : crane::Vector6d::Zero();
    crane::StepInPlace(rig.params, &s, {0.05 * std::sin(0.6 * t), false}, f);
    benchmark::DoNotOptimize(s.p_WT.data());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(1e-3 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CraneLoadSystemStep)->Arg(1)->Arg(5)->Arg(10);

}  // namespace

BENCHMARK_MAIN();
