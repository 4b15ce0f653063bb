// rockcut peer benchmark: one bonded box specimen, timed in rockcut and written out
// as a LAMMPS data file and input script that model the same discs, bonds and loading.
//
//   peer_bench --discs N --steps S --out DIR [--repeats R] [--threads 1,2] [--kn-over-ks K]
//
// Writes DIR/data.lmp, DIR/in.lmp and DIR/rockcut.txt (one line per thread count:
// "rockcut threads=T discs=N bonds=B steps=S median_psps=X runs=r1,r2,r3 ke_J=K").
// Equal radii (r = 0.3 mm) so that every LAMMPS harmonic bond shares rockcut's rest
// length r0 = 2r; no damping in either code (LAMMPS' granular styles have no local
// damping); one bond strength (no scatter), since fix bond/break takes one length.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/scene.hpp"
#include "drivers/scene_box.hpp"
#include "engine/engine.hpp"
#include "io/config.hpp"

using namespace rockcut;

namespace {

constexpr double kRadius_mm = 0.3;
// Above the hexagonal packing limit 0.9069: the lattice spacing is 0.7% below 2r,
// so every lattice neighbour touches and gets a bond.
constexpr double kAreaFraction = 0.92;
constexpr double kTopSpeed = 0.5;   // [m/s] downward
constexpr double kTensile_N = 2e3;  // bond tensile strength
constexpr double kShear_N = 4e3;    // rockcut only: LAMMPS bonds have no shear strength

struct Options {
  long discs = 5000, steps = 500;
  int repeats = 3;
  std::vector<int> threads = {1, 2};
  std::string out;
  double kn_over_ks = 2.5;  // particle kn/ks; 100 makes rockcut's bond shear negligible
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string k = argv[a];
    if (a + 1 >= argc) throw std::runtime_error("peer_bench: " + k + " needs a value");
    const std::string v = argv[++a];
    if (k == "--discs")
      o.discs = std::stol(v);
    else if (k == "--steps")
      o.steps = std::stol(v);
    else if (k == "--repeats")
      o.repeats = std::stoi(v);
    else if (k == "--out")
      o.out = v;
    else if (k == "--kn-over-ks")
      o.kn_over_ks = std::stod(v);
    else if (k == "--threads") {
      o.threads.clear();
      std::stringstream ss(v);
      std::string t;
      while (std::getline(ss, t, ',')) o.threads.push_back(std::stoi(t));
    } else {
      throw std::runtime_error("peer_bench: unknown option " + k);
    }
  }
  if (o.out.empty()) throw std::runtime_error("peer_bench: --out DIR is required");
  if (o.discs < 10 || o.steps < 1 || o.repeats < 1)
    throw std::runtime_error("peer_bench: --discs >= 10, --steps >= 1, --repeats >= 1");
  return o;
}

// The box scene with equal discs, contact bonds of one strength, no damping.
Model make_model(long discs, double kn_over_ks) {
  register_builtin_scenes();
  const double s = 2.0 * kRadius_mm * std::sqrt(0.9069 / kAreaFraction);
  const double side = std::sqrt(double(discs) * s * s * 0.8660254037844386);
  const std::vector<std::string> o = {"box.width_mm=" + num(side),
                                      "box.height_mm=" + num(side),
                                      "box.rmin_mm=" + num(kRadius_mm),
                                      "box.rmax_mm=" + num(kRadius_mm),
                                      "box.area_fraction=" + num(kAreaFraction),
                                      "box.bond=contact",
                                      "box.top_speed_m_s=" + num(kTopSpeed),
                                      "box.tn_N=" + num(kTensile_N),
                                      "box.ts_N=" + num(kShear_N),
                                      "box.strength_cov=0",
                                      "sim.damping=none",
                                      "box.kn_over_ks=" + num(kn_over_ks)};
  return build_box_model(load_config_text("scene = \"box\"\n", "peer-specimen", o));
}

double translational_ke(const ParticleState& p) {
  double e = 0.0;
  for (size_t i = 0; i < p.size(); ++i) e += 0.5 * p.m[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
  return e;
}

void write_data(const Model& m, const std::string& path, double W, double H) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("peer_bench: cannot write " + path);
  f.precision(17);
  const ParticleState& p = m.p;
  f << "LAMMPS data file: rockcut peer benchmark box\n\n"
    << p.size() << " atoms\n"
    << m.bonds.size() << " bonds\n1 atom types\n1 bond types\n\n"
    << 0.0 << " " << W << " xlo xhi\n"
    << 0.0 << " " << H << " ylo yhi\n"
    << -kRadius_mm * 1e-3 << " " << kRadius_mm * 1e-3 << " zlo zhi\n\n";
  // hybrid sphere bond: id type x y z diameter density molecule. The density is a
  // placeholder: the script sets each mass to rockcut's rho*pi*r^2*t.
  f << "Atoms # hybrid\n\n";
  for (size_t i = 0; i < p.size(); ++i)
    f << i + 1 << " 1 " << p.x[i] << " " << p.y[i] << " 0 " << 2.0 * p.r[i] << " 2700 1\n";
  f << "\nVelocities\n\n";
  for (size_t i = 0; i < p.size(); ++i)
    f << i + 1 << " " << p.vx[i] << " " << p.vy[i] << " 0 0 0 " << p.w[i] << "\n";
  f << "\nBonds\n\n";
  for (size_t b = 0; b < m.bonds.size(); ++b)
    f << b + 1 << " 1 " << m.bonds.i[b] + 1 << " " << m.bonds.j[b] + 1 << "\n";
  if (!f) throw std::runtime_error("peer_bench: write failed: " + path);
}

// Same laws in LAMMPS terms. rockcut's contact stiffness is the particles' in series,
// K = k/2 (equal discs); gran/hooke/history's kn is F/overlap, so kn = K. A harmonic
// bond E = K_b (r - r0)^2 gives F = 2 K_b (r - r0), so K_b = K_n / 2. Bonded pairs are
// excluded from the pair style (special_bonds lj 0), as rockcut's bonded contact is
// the bond alone; fix bond/break then switches the granular contact on.
void write_input(const Model& m, const std::string& path, double W, double H, long steps) {
  const Material& mat = m.params.materials.at(0);
  const Wall& wall = m.walls.walls.at(0);
  const double Kn = 0.5 * mat.kn, Ks = 0.5 * mat.ks, r0 = 2.0 * kRadius_mm * 1e-3;
  const double Kwn = mat.kn * wall.kn / (mat.kn + wall.kn),
               Kws = mat.ks * wall.ks / (mat.ks + wall.ks);
  const double mass = m.p.m.at(0), skin = m.params.sim.skin_fraction * kRadius_mm * 1e-3;
  const std::string wall_law = "hooke/history " + num(Kwn) + " " + num(Kws) + " 0 0 " +
                               num(std::min(mat.mu, wall.mu)) + " 0";
  std::ofstream f(path);
  if (!f) throw std::runtime_error("peer_bench: cannot write " + path);
  f << "# rockcut peer benchmark (written by bench/peers/peer_bench)\n"
    << "units si\ndimension 2\nboundary f f p\natom_style hybrid sphere bond\n"
    << "atom_modify map array\nprocessors * * 1\n"
    // fix bond/break needs the partners' partners as ghosts: two bond lengths.
    << "comm_modify vel yes cutoff " << num(2.0 * r0 + skin) << "\n"
    << "read_data data.lmp\n"
    << "set group all mass " << num(mass) << "\n"
    << "pair_style gran/hooke/history " << num(Kn) << " " << num(Ks) << " 0 0 " << num(mat.mu)
    << " 0\n"
    << "pair_coeff * *\n"
    << "bond_style harmonic\nbond_coeff 1 " << num(0.5 * Kn) << " " << num(r0) << "\n"
    << "special_bonds lj 0 1 1\n"
    << "neighbor " << num(skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
    << "fix brk all bond/break 1 1 " << num(r0 + m.bonds.tn.at(0) / Kn) << "\n"
    << "fix integ all nve/sphere disc\nfix flat all enforce2d\n"
    << "fix wbot all wall/gran " << wall_law << " yplane 0 NULL\n"
    << "fix wside all wall/gran " << wall_law << " xplane 0 " << num(W) << "\n"
    << "variable dy equal " << num(-kTopSpeed) << "*time\n"
    << "region top plane 0 " << num(H) << " 0 0 -1 0 side in move NULL v_dy NULL units box\n"
    << "fix wtop all wall/gran/region " << wall_law << " region top\n"
    << "timestep " << num(m.params.sim.dt_user) << "\n"
    << "thermo_style custom step atoms ke f_brk[2]\nthermo " << steps << "\n"
    << "run " << steps << "\n";
  if (!f) throw std::runtime_error("peer_bench: write failed: " + path);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  Model start = make_model(o.discs, o.kn_over_ks);
  // LAMMPS starts with no shear history: drop the relaxation's shear forces here too.
  std::fill(start.contacts.fs.begin(), start.contacts.fs.end(), 0.0);
  {
    // One fixed step for both codes: rockcut's own estimate (0.8 of critical).
    Model probe = start;
    Engine e(probe);
    start.params.sim.dt_user = probe.dt;
  }
  const Wall& top = start.walls.walls.back();
  const double W = start.walls.walls.at(0).bx, H = top.ay;
  write_data(start, o.out + "/data.lmp", W, H);
  write_input(start, o.out + "/in.lmp", W, H, o.steps);
  std::ofstream txt(o.out + "/rockcut.txt");
  for (int t : o.threads) {
    std::vector<double> rates;
    std::string runs;
    double ke = 0.0;
    size_t cracks = 0;
    for (int rep = 0; rep < o.repeats; ++rep) {
      omp_set_num_threads(t);
      Model m = start;
      Engine e(m);
      const double t0 = omp_get_wtime();
      e.run(o.steps);
      const double sec = omp_get_wtime() - t0;
      rates.push_back(double(m.p.size()) * double(o.steps) / sec);
      runs += (rep ? "," : "") + num(rates.back());
      ke = translational_ke(m.p);
      cracks = m.cracks.size();
    }
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "rockcut threads=%d discs=%zu bonds=%zu steps=%ld dt_s=%.6g median_psps=%.6g "
                  "runs=%s ke_J=%.6g cracks=%zu\n",
                  t, start.p.size(), start.bonds.size(), o.steps, start.params.sim.dt_user,
                  median(rates), runs.c_str(), ke, cracks);
    txt << buf;
    std::fputs(buf, stdout);
  }
  if (!txt) throw std::runtime_error("peer_bench: cannot write " + o.out + "/rockcut.txt");
  return 0;
} catch (const std::exception& ex) {
  std::fprintf(stderr, "%s\n", ex.what());
  return 1;
}
