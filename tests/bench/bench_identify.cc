// Benchmarks of identification: a 100 000-sample track (100 s at 1000 fps, the paper's beam: 4.315 Hz
// and a second mode at 27.3 Hz, 1/5 of its amplitude, both zeta = 0.002 as in the paper; white noise
// 33 dB below the first mode), plans created outside the timed loop; and the
// plan creation itself, separately.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "flexid/identify/modal_identification.h"
#include "flexid/identify/spectrum.h"

namespace {

using namespace flexid::identify;

Signal track(size_t n, int modes) {
  Signal s;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const double fs = 1000.0, w1 = 2 * M_PI * 4.315, w2 = 2 * M_PI * 27.3;
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    double y = -0.1 + 0.01 * std::exp(-0.002 * w1 * t) * std::cos(w1 * t + 0.3);
    if (modes > 1) y += 0.002 * std::exp(-0.002 * w2 * t) * std::cos(w2 * t + 1.0);  // zeta2 = 0.002 (the paper)
    s.t_s.push_back(t);
    s.frame.push_back(static_cast<long>(i));
    s.value.push_back(y + 2.2e-4 * g(rng));  // ~30 dB below the first mode's mean power
  }
  return s;
}

void BM_Identify100k(benchmark::State& state) {
  const Signal s = track(100000, static_cast<int>(state.range(0)));
  IdentifyOptions o;
  o.fit.blocks_per_period = static_cast<double>(state.range(1));  // 16: the default
  Identifier id(o);
  id.prepare(s.value.size());  // plan creation: not timed (BM_PlanCreation)
  Identification r;
  for (auto _ : state) {
    r = id.identify(s);
    benchmark::DoNotOptimize(r.modes.data());
  }
  state.counters["modes"] = static_cast<double>(r.modes.size());
  state.counters["fit_iterations"] = r.fit.iterations;
  state.counters["block_length"] = r.fit.block_length;
  state.counters["blocks"] = r.fit.blocks;
}
BENCHMARK(BM_Identify100k)->Args({1, 16})->Args({2, 16})->Args({2, 12})->Unit(benchmark::kMillisecond);

void BM_PlanCreation100k(benchmark::State& state) {
  for (auto _ : state) {
    Identifier id;
    id.prepare(100000);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PlanCreation100k)->Unit(benchmark::kMillisecond);

void BM_Spectrum100k(benchmark::State& state) {
  const Signal s = track(100000, 2);
  SpectrumAnalyzer a(s.value.size(), 2);
  for (auto _ : state) {
    auto p = a.peaks(s.value.data(), s.value.size(), 1e-3, SpectrumOptions{});
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_Spectrum100k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
