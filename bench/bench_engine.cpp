// rockcut engine benchmark (Box2D-style: a fixed scene, wall-clock per step, CSV).
// A bonded box of ~20,000 discs (radii 0.25-0.375 mm, area fraction 0.85, contact
// bonds at every contact) slowly compressed by its top wall, and the same box
// unbonded. Each (scene, threads) is run `repeats` times from the same initial
// state; the median particle-steps/s and the per-stage seconds are reported.
//
//   bench_engine [--discs N] [--steps S] [--repeats R] [--threads 1,2]
//                [--scenes bonded,unbonded,parallel] [--csv FILE] [--rmin MM] [--rmax MM]
//                [--damping local|viscous|none] [--dt S] [--skin FRACTION of r_max]
//                [--energy on|off]
// "parallel" is the bonded box with parallel bonds (the strengths of the golden
// references' parallel variant); --energy on runs the energy ledger (sim.energy).
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "engine/engine.hpp"

using namespace rockcut;

namespace {

struct Options {
  long discs = 20000, steps = 1000;
  int repeats = 3;
  std::vector<int> threads = {1, 2};
  std::vector<std::string> scenes = {"bonded", "unbonded"};
  std::string csv, damping = "local";
  double rmin = 0.25, rmax = 0.375, dt = 0.0;
  double skin = 0.0;  // sim.skin_fraction for the timed run; 0 keeps the scene's
  bool energy = false;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    if (a + 1 >= argc) throw std::runtime_error("bench_engine: " + k + " needs a value");
    const std::string v = argv[++a];
    if (k == "--discs")
      o.discs = std::stol(v);
    else if (k == "--steps")
      o.steps = std::stol(v);
    else if (k == "--repeats")
      o.repeats = std::stoi(v);
    else if (k == "--csv")
      o.csv = v;
    else if (k == "--rmin")
      o.rmin = std::stod(v);
    else if (k == "--rmax")
      o.rmax = std::stod(v);
    else if (k == "--damping")
      o.damping = v;
    else if (k == "--dt")
      o.dt = std::stod(v);
    else if (k == "--skin")
      o.skin = std::stod(v);
    else if (k == "--energy" && (v == "on" || v == "off"))
      o.energy = v == "on";
    else if (k == "--scenes")
      o.scenes = split(v);
    else if (k == "--threads") {
      o.threads.clear();
      for (auto& t : split(v)) o.threads.push_back(std::stoi(t));
    } else {
      throw std::runtime_error("bench_engine: unknown option " + k);
    }
  }
  if (o.discs < 10 || o.steps < 1 || o.repeats < 1)
    throw std::runtime_error("bench_engine: --discs >= 10, --steps >= 1, --repeats >= 1");
  return o;
}

struct Row {
  std::string scene;
  int threads, repeat;
  size_t discs, contacts, bonds, cracks, bytes;
  double seconds, psps;
  StageTimes st;
};

Row run_once(const Model& start, const std::string& scene, int threads, int rep, long steps,
             double skin, bool energy) {
  omp_set_num_threads(threads);
  Model m = start;
  m.params.sim.energy = energy;
  if (skin > 0) {  // a new skin: the engine derives it from the fraction and rebuilds
    m.params.sim.skin_fraction = skin;
    m.skin = 0;
    m.need_rebuild = true;
  }
  Engine e(m);
  const double t0 = omp_get_wtime();
  e.run(steps);
  const double sec = omp_get_wtime() - t0;
  Row r{scene,
        threads,
        rep,
        m.p.size(),
        m.contacts.size(),
        m.bonds.size(),
        m.cracks.size(),
        e.memory_bytes(),
        sec,
        double(m.p.size()) * double(steps) / sec,
        e.times()};
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void write_row(std::FILE* f, const Row& r, long steps) {
  const StageTimes& s = r.st;
  std::fprintf(
      f, "%s,%zu,%zu,%zu,%d,%d,%ld,%.6f,%.6g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.1f,%zu,%lld,%.6f\n",
      r.scene.c_str(), r.discs, r.contacts, r.bonds, r.threads, r.repeat, steps, r.seconds, r.psps,
      s.neighbour, s.contacts, s.breaks, s.walls, s.integrate, s.guard,
      double(r.bytes) / double(r.discs), r.cracks, (long long)s.rebuilds, s.waits);
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  std::FILE* csv = o.csv.empty() ? stdout : std::fopen(o.csv.c_str(), "w");
  if (!csv) throw std::runtime_error("bench_engine: cannot write " + o.csv);
  std::fprintf(csv,
               "scene,discs,contacts,bonds,threads,repeat,steps,seconds,particle_steps_per_s,"
               "neighbour_s,contacts_bonds_s,bond_breaks_s,walls_s,integrate_s,guard_s,"
               "bytes_per_disc,cracks,rebuilds,thread_waits_s\n");
  std::vector<std::string> summary;
  for (const std::string& scene : o.scenes) {
    if (scene != "bonded" && scene != "unbonded" && scene != "parallel")
      throw std::runtime_error("bench_engine: scene must be bonded, unbonded or parallel, not " +
                               scene);
    bench::SpecimenSpec spec;
    spec.discs = o.discs;
    spec.rmin_mm = o.rmin;
    spec.rmax_mm = o.rmax;
    spec.bond = scene == "bonded" ? "contact" : scene == "parallel" ? "parallel" : "none";
    if (scene == "parallel") spec.tn_N = 2e6, spec.ts_N = 4e6;
    spec.damping = o.damping;
    spec.dt_s = o.dt;
    omp_set_num_threads(o.threads.back());
    const Model start = bench::make_specimen(spec);
    for (int t : o.threads) {
      std::vector<double> rates;
      Row last{};
      for (int rep = 0; rep < o.repeats; ++rep) {
        last = run_once(start, scene, t, rep, o.steps, o.skin, o.energy);
        write_row(csv, last, o.steps);
        std::fflush(csv);
        rates.push_back(last.psps);
      }
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "%-9s %6zu discs %6zu contacts %6zu bonds  %d thread(s): median %.3g "
                    "particle-steps/s (%d runs), %.0f bytes/disc",
                    scene.c_str(), last.discs, last.contacts, last.bonds, t, median(rates),
                    o.repeats, double(last.bytes) / double(last.discs));
      summary.push_back(buf);
    }
  }
  if (csv != stdout) std::fclose(csv);
  for (const auto& s : summary) std::fprintf(stderr, "%s\n", s.c_str());
  return 0;
} catch (const std::exception& ex) {
  std::fprintf(stderr, "%s\n", ex.what());
  return 1;
}
