// Golden references of the engine: every kernel variant (unbonded, contact bond,
// parallel bond, viscous, two materials, gravity, free discs, arc walls) on a small
// packing, stepped a fixed number of times. The state hash (discs in id order, so it
// does not depend on the engine's internal order) is pinned in
// tests/data/golden/engine.txt, with a sample of pair forces and disc states by id.
//
// A change that alters the bits fails EngineGolden.*.Hash; the force and state samples
// then say whether only the rounding moved (they agree to a relative 1e-9) or the
// physics did. If bits change on purpose, regenerate with
//   ROCKCUT_GOLDEN_WRITE=1 build/tests/test_golden
// and say why in the commit.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "drivers/cut_scene.hpp"
#include "drivers/scene.hpp"
#include "drivers/scene_box.hpp"
#include "engine/engine.hpp"
#include "engine/order.hpp"
#include "engine/parallel.hpp"

using namespace rockcut;

namespace {

const char* kFile = ROCKCUT_TEST_DATA "/golden/engine.txt";

struct Variant {
  std::string name;
  std::vector<std::string> sets;  // box scene keys
  int steps = 300;
  bool two_materials = false;
  bool cut = false;  // a small pick cut (arc and segment walls, a moving wall group)
};

// Box packings of ~400 discs; a fast top wall and weak bonds so that bonds break.
std::vector<Variant> variants() {
  const std::vector<std::string> box = {"box.width_mm=10",     "box.height_mm=10",
                                        "box.relax_steps=200", "box.top_speed_m_s=2",
                                        "box.tn_N=800",        "box.ts_N=1600"};
  auto with = [&box](std::vector<std::string> more) {
    std::vector<std::string> s = box;
    s.insert(s.end(), more.begin(), more.end());
    return s;
  };
  return {
      {"unbonded", with({"box.bond=none"})},
      {"contact_bond", with({"box.bond=contact"})},
      {"parallel_bond", with({"box.bond=parallel", "box.tn_N=2e6", "box.ts_N=4e6"})},
      {"viscous", with({"box.bond=none", "sim.damping=viscous", "sim.viscous_beta=0.2"})},
      {"undamped_contact_bond", with({"box.bond=contact", "sim.damping=none"})},
      {"two_materials", with({"box.bond=contact"}), 300, true},
      {"gravity", with({"box.bond=none", "box.top_speed_m_s=0", "sim.gravity_m_s2=[0, -1e4]"})},
      // A gas: 0-5 pairs touch at a time; at 350 steps 4 do, so the sample has forces.
      {"free_discs",
       with({"box.bond=none", "box.walls=false", "box.speed_m_s=5", "sim.damping=none"}), 350},
      {"cut",
       {"block.width_mm=20", "block.height_mm=10", "pick.cut_depth_mm=4", "pick.speed_m_s=5",
        "cut.settle_steps=200"},
       3000,
       false,
       true},
  };
}

Model build_cut(const Variant& v) {
  const std::string dir = ::testing::TempDir() + "rockcut_golden_cut_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::vector<std::string> sets = v.sets;
  sets.push_back(std::string("material=") + ROCKCUT_TEST_DATA + "/prov5.toml");
  Config cfg = load_config_text("scene = \"cut\"\n", "golden-cut", sets);
  CutSetup setup = cut_setup(cfg);
  RunOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  return build_cut_model(cfg, setup, opt);
}

Model build(const Variant& v) {
  register_builtin_scenes();
  if (v.cut) return build_cut(v);
  Config cfg = load_config_text("scene = \"box\"\n", "golden-" + v.name, v.sets);
  Model m = build_box_model(cfg);
  if (v.two_materials) {
    // Every third disc of a stiffer, rougher second material.
    Material b = m.params.materials[0];
    b.name = "second";
    b.kn *= 3.0;
    b.ks *= 2.0;
    b.mu = 0.8;
    m.params.materials.push_back(b);
    for (size_t q = 0; q < m.p.size(); ++q)
      if (m.p.id[q] % 3 == 0) m.p.mat[q] = 1;  // by id: the storage order is the engine's
  }
  return m;
}

struct Golden {
  uint64_t hash = 0;
  std::vector<PairForce> pairs;            // a sample
  std::vector<std::vector<double>> discs;  // id, x, y, vx, vy, w of a sample
  size_t cracks = 0;
};

Golden measure(const Variant& v, const simd::KernelSet& kernels = simd::kernels()) {
  Model m = build(v);
  Engine e(m, kernels);
  e.run(v.steps);
  Golden g;
  g.hash = state_hash(m);
  const std::vector<PairForce> all = pair_forces(m);
  for (size_t k = 0; k < all.size(); k += std::max<size_t>(1, all.size() / 12))
    g.pairs.push_back(all[k]);
  std::map<uint32_t, size_t> by_id;
  for (size_t q = 0; q < m.p.size(); ++q) by_id[m.p.id[q]] = q;
  size_t n = 0;
  for (const auto& [id, q] : by_id)
    if (n++ % std::max<size_t>(1, by_id.size() / 8) == 0)
      g.discs.push_back({double(id), m.p.x[q], m.p.y[q], m.p.vx[q], m.p.vy[q], m.p.w[q]});
  g.cracks = m.cracks.size();
  return g;
}

std::string dump(const std::string& name, const Golden& g) {
  std::ostringstream o;
  o.precision(17);
  o << name << " hash " << g.hash << " cracks " << g.cracks << "\n";
  for (const PairForce& f : g.pairs)
    o << name << " pair " << f.lo << " " << f.hi << " " << f.fn << " " << f.fs << " " << f.bonded
      << "\n";
  for (const auto& d : g.discs) {
    o << name << " disc";
    for (double v : d) o << " " << v;
    o << "\n";
  }
  return o.str();
}

std::map<std::string, std::vector<std::string>> read_golden() {
  std::map<std::string, std::vector<std::string>> out;
  std::ifstream in(kFile);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    out[line.substr(0, line.find(' '))].push_back(line);
  }
  return out;
}

bool near(double a, double b) {
  return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b)) + 1e-300;
}

class EngineGolden : public ::testing::TestWithParam<Variant> {};

TEST_P(EngineGolden, HashForcesAndStates) {
  const Variant& v = GetParam();
  omp_set_num_threads(1);
  const Golden g = measure(v);
  if (std::getenv("ROCKCUT_GOLDEN_WRITE")) GTEST_SKIP() << "writing, not checking";
  const auto golden = read_golden();
  ASSERT_TRUE(golden.count(v.name)) << kFile << " has no lines for " << v.name;
  const std::vector<std::string>& want = golden.at(v.name);
  std::istringstream got_lines(dump(v.name, g));
  std::string got;
  size_t k = 0;
  for (; std::getline(got_lines, got); ++k) {
    ASSERT_LT(k, want.size()) << "more sample lines than the golden file";
    std::istringstream a(got), b(want[k]);
    std::string wa, wb;
    a >> wa >> wa;
    b >> wb >> wb;
    ASSERT_EQ(wa, wb) << "line " << k;
    if (wa == "hash") continue;  // compared last, after the samples
    std::vector<double> va, vb;
    double x;
    while (a >> x) va.push_back(x);
    while (b >> x) vb.push_back(x);
    ASSERT_EQ(va.size(), vb.size());
    for (size_t q = 0; q < va.size(); ++q)
      EXPECT_TRUE(near(va[q], vb[q])) << v.name << " " << wa << " line " << k << " value " << q
                                      << ": " << va[q] << " against golden " << vb[q];
  }
  EXPECT_EQ(k, want.size());
  std::istringstream first(want[0]);
  std::string name, word;
  uint64_t hash = 0;
  size_t cracks = 0;
  first >> name >> word >> hash >> word >> cracks;
  EXPECT_EQ(g.cracks, cracks) << v.name;
  EXPECT_EQ(g.hash, hash) << v.name << ": the bits changed (samples above say by how much)";
}

// Every instruction set compiled in, and present on this CPU, gives the default kernels'
// bits on every variant (which the test above holds to the golden file).
TEST(EngineGoldenIsa, EveryCompiledInstructionSetGivesTheSameBits) {
  omp_set_num_threads(1);
  int ran = 0;
  for (const char* isa : {"baseline", "avx2", "avx512"}) {
    const simd::KernelSet* k = simd::kernels_for(isa);
    if (!k || k == &simd::kernels()) continue;
    ++ran;
    for (const Variant& v : variants()) {
      const Golden want = measure(v), got = measure(v, *k);
      EXPECT_EQ(got.hash, want.hash)
          << v.name << " on " << isa << " against " << simd::kernels().isa;
      EXPECT_EQ(got.cracks, want.cracks) << v.name << " on " << isa;
    }
  }
  // The baseline is always compiled; it is the default only on a CPU without AVX2.
  if (ran == 0) GTEST_SKIP() << "only the " << simd::kernels().isa << " kernels on this CPU";
}

// The variants must exercise what they are named for.
TEST(EngineGoldenVariants, BondsBreakAndDiscsMove) {
  omp_set_num_threads(1);
  for (const Variant& v : variants()) {
    const Golden g = measure(v);
    const bool bonded = v.name.find("_bond") != std::string::npos || v.two_materials;
    if (bonded) {
      EXPECT_GT(g.cracks, 0u) << v.name;
    }
    EXPECT_FALSE(g.pairs.empty()) << v.name;
  }
}

// The storage order of the discs changes no bit: half the run, then the discs stored in
// a random order (bonds, pairs and cracks renamed with them), then the rest, gives the
// state of the same run stored in its own order.
TEST(EngineOrder, AnyStorageOrderGivesTheSameBits) {
  omp_set_num_threads(1);
  for (const Variant& v : variants()) {
    uint64_t hash[2];
    for (int shuffled = 0; shuffled < 2; ++shuffled) {
      Model m = build(v);
      {
        Engine e(m);
        e.run(v.steps / 2);
      }
      std::vector<uint32_t> from(m.p.size());
      for (size_t k = 0; k < from.size(); ++k) from[k] = uint32_t(k);
      if (shuffled) std::shuffle(from.begin(), from.end(), std::mt19937(7));
      reorder(m, from);
      Engine e(m);
      e.run(v.steps - v.steps / 2);
      hash[shuffled] = state_hash(m);
    }
    EXPECT_EQ(hash[0], hash[1]) << v.name;
  }
}

// Any split of the pairs and the discs between the threads gives the same bits (so the
// shares may follow the threads' measured speeds, engine/balance.hpp): boxes of ~3,600
// discs, above the size where the stages go parallel, stepped on one thread, on two with
// the shares fixed 1:5 and 5:1, and on two with the balance following the times.
TEST(EngineShares, AnySplitBetweenTheThreadsGivesTheSameBits) {
  for (const std::string bond : {"contact", "parallel", "none"}) {
    const bool pb = bond == "parallel";
    const Variant v{bond,
                    {"box.width_mm=30", "box.height_mm=30", "box.relax_steps=50",
                     "box.top_speed_m_s=2", pb ? "box.tn_N=2e6" : "box.tn_N=800",
                     pb ? "box.ts_N=4e6" : "box.ts_N=1600", "box.bond=" + bond},
                    150};
    auto hash = [&](int threads, const double* weights) {
      omp_set_num_threads(threads);
      Model m = build(v);
      EXPECT_GT(m.p.size(), size_t(kParallelMinDiscs)) << bond;
      Engine e(m);
      if (weights) e.fix_shares(2, weights);
      e.run(v.steps);
      return std::make_pair(state_hash(m), m.cracks.size());
    };
    const double low[2] = {1.0, 5.0}, high[2] = {5.0, 1.0};
    const auto one = hash(1, nullptr);
    EXPECT_EQ(hash(2, low), one) << bond;
    EXPECT_EQ(hash(2, high), one) << bond;
    EXPECT_EQ(hash(2, nullptr), one) << bond;
    if (bond != "none") {
      EXPECT_GT(one.second, 0u) << bond << ": no bond broke";
    }
  }
  omp_set_num_threads(2);
}

TEST(EngineGoldenWrite, WritesTheFileWhenAsked) {
  if (!std::getenv("ROCKCUT_GOLDEN_WRITE"))
    GTEST_SKIP() << "set ROCKCUT_GOLDEN_WRITE=1 to rewrite " << kFile;
  omp_set_num_threads(1);
  std::ofstream out(kFile);
  out << "# Written by ROCKCUT_GOLDEN_WRITE=1 test_golden (tests/engine/test_golden.cpp).\n";
  for (const Variant& v : variants()) out << dump(v.name, measure(v));
  ASSERT_TRUE(out.good());
}

INSTANTIATE_TEST_SUITE_P(Variants, EngineGolden, ::testing::ValuesIn(variants()),
                         [](const ::testing::TestParamInfo<Variant>& i) { return i.param.name; });

}  // namespace
