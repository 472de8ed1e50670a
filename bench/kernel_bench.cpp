// Kernel throughput in channel-steps per second (one step of one rollout of one channel):
// roll channel, parabolic disturbance, sgn, q = 2, simpson, h = 1e-4, T = 10 s (issue 2).
//   ./build/bench/dobtc_kernel_bench --benchmark_min_time=0.2
// Compare the rows of one run (the machine is shared): batch/scalar and 2-thread/1-thread.

#include <benchmark/benchmark.h>

#include "dobtc/batch.hpp"
#include "dobtc/rollout.hpp"

namespace {

using namespace dobtc;

LoopSetup RollSetup() {
  LoopSetup s;
  s.model = MakeChannelModel(QuadrotorParameters{}, Channel::kRoll, {4.0, 6.0});
  s.reference = Reference::Step(0.4);
  s.sim.h = 1e-4;
  s.sim.T = 10.0;
  s.sim.quadrature = Quadrature::kSimpson;
  s.sim.switch_function = SwitchFunction::kSgn;
  return s;
}

Gains Table2Parabolic(int i) {
  Gains g;  // Table 2, parabolic, sgn column; slightly different per lane
  g.delta1 = 5.0 + 0.01 * i;
  g.delta2 = 0.1;
  g.K = 25.0;
  g.L = 12.0;
  g.Gamma = {600.0, 20.0, 10.0};
  return g;
}

void BM_ScalarRollout(benchmark::State& state) {
  const LoopSetup setup = RollSetup();
  const Gains g = Table2Parabolic(0);
  const Disturbance d = Disturbance::PaperPreset(Family::kParabolic);
  for (auto _ : state) benchmark::DoNotOptimize(SimulateRollout(setup, g, d));
  state.SetItemsProcessed(state.iterations() * setup.sim.Steps());
}
BENCHMARK(BM_ScalarRollout)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Batch(benchmark::State& state) {
  const int lanes = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const bool scalar = state.range(2) != 0;
  const LoopSetup setup = RollSetup();
  std::vector<Gains> gains;
  for (int i = 0; i < lanes; ++i) gains.push_back(Table2Parabolic(i));
  const std::vector<Disturbance> d{Disturbance::PaperPreset(Family::kParabolic)};
  for (auto _ : state)
    benchmark::DoNotOptimize(SimulateBatch(setup, gains, d, BatchOptions{threads, scalar}));
  state.SetItemsProcessed(state.iterations() * lanes * setup.sim.Steps());
  state.counters["per_core"] = benchmark::Counter(
      static_cast<double>(state.iterations() * lanes * setup.sim.Steps()) / threads,
      benchmark::Counter::kIsRate);
}
// args: lanes, threads, force_scalar
BENCHMARK(BM_Batch)
    ->Args({32, 1, 1})
    ->Args({32, 2, 1})
    ->Args({32, 1, 0})
    ->Args({32, 2, 0})
    ->ArgNames({"lanes", "threads", "scalar"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
