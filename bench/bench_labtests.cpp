// rockcut: run time of one UCS test, one Brazilian test and one full calibration
// (the shipped defaults: 25 x 50 mm UCS, 40 mm Brazilian, R in [0.4, 0.6] mm).
// Run with OMP_NUM_THREADS=1 on the shared 2-core machine.
#include <benchmark/benchmark.h>

#include "drivers/calibrate.hpp"

using namespace rockcut;

namespace {

// rock5 micro parameters as shipped (materials/rock5.toml, rounded).
Material rock5() {
  Material m;
  m.name = "rock5";
  m.kn = 1.47e11;
  m.ks = m.kn / 1.48;
  m.mu = 0.5;
  m.bond = BondModel::kContact;
  m.tn_mean = 1.36e5, m.tn_std = 3.4e4, m.ts_mean = 2.31e5, m.ts_std = 5.8e4;
  return m;
}

const Specimen& specimen(bool circle) {
  static const CalibrationOptions o = calibration_defaults();
  static const Specimen u = make_specimen(o.ucs_spec, 1);
  static const Specimen b = make_specimen(o.brazilian_spec, 1);
  return circle ? b : u;
}

void BM_Specimen(benchmark::State& st) {
  const CalibrationOptions o = calibration_defaults();
  for (auto _ : st) benchmark::DoNotOptimize(make_specimen(o.ucs_spec, 1).size());
}

void BM_Ucs(benchmark::State& st) {
  const CalibrationOptions o = calibration_defaults();
  double ucs = 0;
  int64_t steps = 0;
  for (auto _ : st) {
    const UcsResult r = run_ucs(specimen(false), rock5(), o.lab, 1);
    ucs = r.ucs;
    steps = r.run.steps;
  }
  st.counters["UCS_MPa"] = ucs * 1e-6;
  st.counters["steps"] = double(steps);
}

void BM_Brazilian(benchmark::State& st) {
  const CalibrationOptions o = calibration_defaults();
  double s = 0;
  for (auto _ : st) s = run_brazilian(specimen(true), rock5(), o.lab, 1).sigma_t;
  st.counters["sigma_t_MPa"] = s * 1e-6;
}

void BM_Calibration(benchmark::State& st) {
  CalibrationOptions o = calibration_defaults();
  o.verbose = false;
  o.name = "rock5";
  const CalibrationTarget t{172.8e6, 26.4e6, 51.7e9, 0.2};
  int runs = 0;
  for (auto _ : st) runs = calibrate(t, o).lab_runs;
  st.counters["lab_runs"] = runs;
}

}  // namespace

BENCHMARK(BM_Specimen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Ucs)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Brazilian)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Calibration)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
