// rockcut: speed of the run's outputs at a mid-size cutting scene (50k discs, 100k bonds
// and contacts): a checkpoint serialised, saved (serialise, write, fsync, rename) and
// loaded, and one HDF5 results frame appended and flushed. The tests check what these
// write (tests/io/test_checkpoint.cpp, test_h5_results.cpp); this only times it.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/checkpoint.hpp"
#include "io/provenance.hpp"
#include "io/results_h5.hpp"
#include "tests/support/h5_fixture.hpp"

using namespace rockcut;

namespace {

const Model& mid_size_model() {
  static const Model m = fixture::random_model(31, 50000, 100000, 10, 1000);
  return m;
}

std::string scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("rockcut_bench_io_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

const nlohmann::json kDriver = {{"pick_x", 0.0125}};
const std::string kScene = "[rock]\nwidth = 0.2\n";

void BM_CheckpointSerialize(benchmark::State& st) {
  const Model& m = mid_size_model();
  size_t bytes = 0;
  for (auto _ : st) {
    const std::string b = checkpoint_bytes(m, kDriver, kScene);
    bytes = b.size();
    benchmark::DoNotOptimize(b.data());
  }
  st.counters["MB"] = bytes / 1e6;
}

void BM_CheckpointSave(benchmark::State& st) {
  const Model& m = mid_size_model();
  const std::string dir = scratch("save");
  for (auto _ : st) save_checkpoint(dir, m, kDriver, kScene);
  std::filesystem::remove_all(dir);
}

void BM_CheckpointLoad(benchmark::State& st) {
  const std::string dir = scratch("load");
  save_checkpoint(dir, mid_size_model(), kDriver, kScene);
  for (auto _ : st) {
    Model b;
    nlohmann::json drv;
    std::string scene;
    if (!load_checkpoint(dir, b, drv, scene)) st.SkipWithError("checkpoint not loaded");
    benchmark::DoNotOptimize(b.p.x.data());
  }
  std::filesystem::remove_all(dir);
}

void BM_ResultsAppendFrame(benchmark::State& st) {
  Model m = mid_size_model();
  const std::string dir = scratch("h5");
  ResultsWriter w(dir + "/results.h5", provenance(), kScene, 1);
  w.write_static(m);
  const std::vector<int32_t> frag(m.p.size(), 1);
  for (auto _ : st) {
    ++m.step;
    w.append_frame(m, frag);
  }
  w.close();
  std::filesystem::remove_all(dir);
}

}  // namespace

BENCHMARK(BM_CheckpointSerialize)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CheckpointSave)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CheckpointLoad)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ResultsAppendFrame)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
