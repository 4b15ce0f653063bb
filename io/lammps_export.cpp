// rockcut: a model's initial state for LAMMPS.
#include "io/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "kernels/contact_laws.hpp"

namespace rockcut {
namespace {

using kernels::series;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

[[noreturn]] void refuse(const std::string& why) {
  throw std::runtime_error("LAMMPS export: " + why);
}

// The contact law every pair shares (gran/hooke/history has one set of coefficients).
struct Law {
  double kn = 0, ks = 0, mu = 0;  // particle values
  double gamma_n = 0, gamma_t = 0;
};

Law shared_law(const Model& m) {
  std::vector<char> used(m.params.materials.size(), 0);
  for (uint16_t k : m.p.mat) used.at(k) = 1;
  Law law;
  bool first = true;
  for (size_t k = 0; k < used.size(); ++k) {
    if (!used[k]) continue;
    const Material& mt = m.params.materials[k];
    if (first) law = {mt.kn, mt.ks, mt.mu};
    if (mt.kn != law.kn || mt.ks != law.ks || mt.mu != law.mu)
      refuse("materials '" + m.params.materials[0].name + "' and '" + mt.name +
             "' differ in kn, ks or friction; pair gran/hooke/history has one contact law");
    first = false;
  }
  const SimParams& sp = m.params.sim;
  if (sp.damping == DampingKind::kLocal && sp.local_damping > 0)
    refuse(
        "PFC's local damping has no LAMMPS counterpart: set sim.damping = \"none\" (or "
        "\"viscous\" with equal discs)");
  if (sp.damping == DampingKind::kViscous && sp.viscous_beta > 0) {
    // rockcut: 2 beta sqrt(m* k) v; LAMMPS: m* gamma v, one gamma for every pair.
    const double mass = m.p.m[0];
    for (double v : m.p.m)
      if (std::fabs(v - mass) > 1e-12 * mass)
        refuse(
            "viscous damping needs equal disc masses (LAMMPS takes one gamma_n per pair "
            "style, rockcut scales its dashpot with each pair's reduced mass)");
    const double meff = 0.5 * mass;
    law.gamma_n = 2 * sp.viscous_beta * std::sqrt(series(law.kn, law.kn) / meff);
    law.gamma_t = 2 * sp.viscous_beta * std::sqrt(series(law.ks, law.ks) / meff);
  }
  return law;
}

// Extent of the discs and walls, widened so that LAMMPS' fixed boundaries lose no atom.
void domain(const Model& m, double lo[2], double hi[2]) {
  lo[0] = lo[1] = 1e300;
  hi[0] = hi[1] = -1e300;
  auto take = [&](double x, double y, double r) {
    lo[0] = std::min(lo[0], x - r), hi[0] = std::max(hi[0], x + r);
    lo[1] = std::min(lo[1], y - r), hi[1] = std::max(hi[1], y + r);
  };
  double rmax = 0;
  for (size_t k = 0; k < m.p.size(); ++k) take(m.p.x[k], m.p.y[k], m.p.r[k]);
  for (double r : m.p.r) rmax = std::max(rmax, r);
  for (const Wall& w : m.walls.walls) take(w.ax, w.ay, 0), take(w.bx, w.by, 0);
  for (int d = 0; d < 2; ++d) {
    const double pad = 0.1 * (hi[d] - lo[d]) + 4 * rmax;
    lo[d] -= pad;
    hi[d] += pad;
  }
}

// Per disc, its bonded cluster (connected by bonds) from 1: the molecule id of LAMMPS.
std::vector<int> bonded_clusters(const Model& m) {
  std::vector<int> parent(m.p.size());
  for (size_t k = 0; k < parent.size(); ++k) parent[k] = int(k);
  auto root = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (size_t b = 0; b < m.bonds.size(); ++b)
    parent[root(int(m.bonds.i[b]))] = root(int(m.bonds.j[b]));
  std::map<int, int> id;
  std::vector<int> out(m.p.size());
  for (size_t k = 0; k < out.size(); ++k)
    out[k] = id.emplace(root(int(k)), int(id.size()) + 1).first->second;
  return out;
}

std::string data_file(const Model& m, bool bonded, const std::map<double, int>& bond_types) {
  std::ostringstream f;
  f.precision(17);
  const ParticleState& p = m.p;
  double lo[2], hi[2];
  domain(m, lo, hi);
  double rmax = 0;
  for (double r : p.r) rmax = std::max(rmax, r);
  f << "LAMMPS data file: written by rockcut export-lammps (atom ids are rockcut ids + 1)\n\n"
    << p.size() << " atoms\n"
    << m.params.materials.size() << " atom types\n";
  if (bonded) f << m.bonds.size() << " bonds\n" << bond_types.size() << " bond types\n";
  f << "\n"
    << lo[0] << " " << hi[0] << " xlo xhi\n"
    << lo[1] << " " << hi[1] << " ylo yhi\n"
    << -rmax << " " << rmax << " zlo zhi\n\n";
  // LAMMPS' sphere style makes each mass 4/3 pi r^3 density, in 2d too: the density is
  // chosen so that the mass is rockcut's rho pi r^2 t.
  f << (bonded ? "Atoms # hybrid\n\n" : "Atoms # sphere\n\n");
  const std::vector<int> molecule = bonded ? bonded_clusters(m) : std::vector<int>();
  for (size_t i = 0; i < p.size(); ++i) {
    const double rho = p.m[i] / (4.0 / 3.0 * M_PI * p.r[i] * p.r[i] * p.r[i]);
    if (bonded)
      f << p.id[i] + 1 << " " << p.mat[i] + 1 << " " << p.x[i] << " " << p.y[i] << " 0 "
        << 2 * p.r[i] << " " << rho << " " << molecule[i] << "\n";
    else
      f << p.id[i] + 1 << " " << p.mat[i] + 1 << " " << 2 * p.r[i] << " " << rho << " " << p.x[i]
        << " " << p.y[i] << " 0\n";
  }
  f << "\nVelocities\n\n";
  for (size_t i = 0; i < p.size(); ++i)
    f << p.id[i] + 1 << " " << p.vx[i] << " " << p.vy[i] << " 0 0 0 " << p.w[i] << "\n";
  if (bonded) {
    f << "\nBonds\n\n";
    for (size_t b = 0; b < m.bonds.size(); ++b) {
      const uint32_t i = m.bonds.i[b], j = m.bonds.j[b];
      f << b + 1 << " " << bond_types.at(p.r[i] + p.r[j]) << " " << p.id[i] + 1 << " "
        << p.id[j] + 1 << "\n";
    }
  }
  return f.str();
}

// One fix wall/gran/region per wall: an axis-aligned segment as a plane facing the discs,
// moving with the wall.
std::string wall_fixes(const Model& m, const Law& law) {
  std::ostringstream f;
  for (size_t k = 0; k < m.walls.walls.size(); ++k) {
    const Wall& w = m.walls.walls[k];
    const std::string name =
        "wall " + std::to_string(k + 1) + " (group '" + m.walls.group_names[w.group] + "')";
    if (w.shape != WallShape::kSegment) refuse(name + " is an arc; only segments are exported");
    if (w.omega != 0) refuse(name + " spins; only translating walls are exported");
    if (w.ax != w.bx && w.ay != w.by) refuse(name + " is not along x or y");
    int nx = w.ax == w.bx ? 1 : 0, ny = 1 - nx;
    double side = 0;  // which side the discs are on
    for (size_t i = 0; i < m.p.size(); ++i) side += (m.p.x[i] - w.ax) * nx + (m.p.y[i] - w.ay) * ny;
    if (side < 0) nx = -nx, ny = -ny;
    const double kn = series(law.kn, w.kn), ks = series(law.ks, w.ks), mu = std::min(law.mu, w.mu);
    const std::string id = std::to_string(k + 1);
    f << "variable wx" << id << " equal " << num(w.vx) << "*time\n"
      << "variable wy" << id << " equal " << num(w.vy) << "*time\n"
      << "region r" << id << " plane " << num(w.ax) << " " << num(w.ay) << " 0 " << nx << " " << ny
      << " 0 side in move v_wx" << id << " v_wy" << id << " NULL units box\n"
      << "fix w" << id << " all wall/gran/region hooke/history " << num(kn) << " " << num(ks)
      << " 0 0 " << num(mu) << " 0 region r" << id << "\n";
  }
  return f.str();
}

}  // namespace

LammpsExport lammps_export(const Model& m, const LammpsExportOptions& o) {
  if (m.p.size() == 0) refuse("the model has no discs");
  if (!(o.dt > 0)) refuse("the timestep must be > 0");
  for (size_t i = 0; i < m.p.size(); ++i)
    if (m.p.fix[i] != kFree)
      refuse("disc " + std::to_string(m.p.id[i]) + " is fixed (" + std::to_string(m.p.fix[i]) +
             "); only free discs are exported");
  const Law law = shared_law(m);
  LammpsExport out;
  out.bonded = m.bonds.size() > 0;
  if (out.bonded && m.bonds.model != BondModel::kContact)
    refuse(
        "parallel bonds have no counterpart in Debian's LAMMPS; only contact bonds are "
        "exported, as harmonic bonds");
  std::map<double, int> bond_types;  // rest length r_i + r_j -> type
  for (size_t b = 0; b < m.bonds.size(); ++b)
    bond_types.emplace(m.p.r[m.bonds.i[b]] + m.p.r[m.bonds.j[b]], 0);
  int t = 0;
  for (auto& [r0, type] : bond_types) type = ++t;
  out.data = data_file(m, out.bonded, bond_types);
  const double Kn = series(law.kn, law.kn), Ks = series(law.ks, law.ks);
  double rmax = 0;
  for (double r : m.p.r) rmax = std::max(rmax, r);
  std::ostringstream f;
  f << "# written by rockcut export-lammps: the same discs, contacts and walls\n"
    << "units si\ndimension 2\nboundary f f p\n"
    << "atom_style " << (out.bonded ? "hybrid sphere bond" : "sphere") << "\n"
    << "atom_modify map array\nprocessors * * 1\n"
    << "comm_modify vel yes cutoff " << num(4 * rmax + m.skin) << "\n"
    << "read_data " << o.data_name << "\n"
    << "pair_style gran/hooke/history " << num(Kn) << " " << num(Ks) << " " << num(law.gamma_n)
    << " " << num(law.gamma_t) << " " << num(law.mu) << " " << (law.gamma_t > 0 ? 1 : 0) << "\n"
    << "pair_coeff * *\n";
  if (out.bonded) {
    // A harmonic bond E = K (r - r0)^2 pulls with 2 K (r - r0): K = Kn / 2, r0 = r_i + r_j.
    f << "bond_style harmonic\n";
    for (const auto& [r0, type] : bond_types)
      f << "bond_coeff " << type << " " << num(0.5 * Kn) << " " << num(r0) << "\n";
    // Debian's LAMMPS 20220106 applies the granular pair style to bonded pairs despite
    // special_bonds lj 0 (a compressed bonded pair felt twice rockcut's force, measured):
    // pairs inside one bonded cluster are excluded from it instead.
    f << "special_bonds lj 0 1 1\nneigh_modify exclude molecule/intra all\n";
  }
  f << "neighbor " << num(m.skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
    << "fix integ all nve/sphere disc\nfix flat all enforce2d\n"
    << wall_fixes(m, law);
  const double g = std::hypot(m.params.sim.gx, m.params.sim.gy);
  if (g > 0)
    f << "fix grav all gravity " << num(g) << " vector " << num(m.params.sim.gx / g) << " "
      << num(m.params.sim.gy / g) << " 0\n";
  // Kinetic energies at the whole step (LAMMPS' velocities) and, for rockcut's
  // histories, at the half step after it: v + F dt / 2m, w + T dt / 2I (I = m r^2 / 2).
  f << "compute ket all ke\n"
    << "compute disc all property/atom radius omegaz tqz\n"
    << "variable erot_atom atom 0.25*mass*c_disc[1]^2*c_disc[2]^2\n"
    << "compute erot all reduce sum v_erot_atom\n"
    << "variable hvx atom vx+0.5*dt*fx/mass\n"
    << "variable hvy atom vy+0.5*dt*fy/mass\n"
    << "variable hw atom c_disc[2]+dt*c_disc[3]/(mass*c_disc[1]^2)\n"
    << "variable keh_atom atom 0.5*mass*(v_hvx^2+v_hvy^2)\n"
    << "variable erh_atom atom 0.25*mass*c_disc[1]^2*v_hw^2\n"
    << "compute keh all reduce sum v_keh_atom\n"
    << "compute erh all reduce sum v_erh_atom\n"
    << "timestep " << num(o.dt) << "\n"
    << "thermo_style custom step time c_ket c_erot c_keh c_erh\n"
    << "thermo_modify norm no format float %.15g\n"
    << "thermo " << o.thermo_every << "\n"
    << "run " << o.steps << "\n";
  out.input = f.str();
  out.notes = {
      "integration: LAMMPS velocity Verlet (fix nve/sphere disc) reports velocities at whole "
      "steps, rockcut's centred differences at half steps; positions agree for a fixed step",
      "tangential contact: both accumulate an elastic shear displacement capped by Coulomb "
      "friction; LAMMPS takes the relative velocity and the torque at the full radii, rockcut "
      "at the contact point (r - overlap / 2), a difference of the order of overlap / r",
      "walls: LAMMPS planes are infinite, rockcut segments end; a disc beyond a segment's end "
      "differs",
      "rotational energy c_erot is computed with the disc inertia m r^2 / 2, as rockcut's",
      "kinetic energies: c_ket, c_erot at LAMMPS' whole steps; c_keh, c_erh at the half step "
      "after (v + F dt / 2m), which is what rockcut's history row of the next step holds"};
  if (out.bonded)
    out.notes.push_back(
        "bonds: a harmonic bond is a central spring (K = Kn / 2, r0 = r_i + r_j), without "
        "rockcut's contact-bond shear spring and without breakage; the granular pair style "
        "leaves out every pair inside one bonded cluster (a LAMMPS molecule), so two discs "
        "of a cluster that are not bonded do not touch in LAMMPS; valid while no bond breaks "
        "and no new contact forms");
  if (law.gamma_n > 0)
    out.notes.push_back("damping: gamma_n = 2 beta sqrt(Kn / m*) with m* = m / 2 (equal discs)");
  return out;
}

LammpsThermo read_lammps_thermo(const std::string& log_path) {
  std::ifstream in(log_path);
  if (!in) throw std::runtime_error(log_path + ": cannot open the LAMMPS log");
  LammpsThermo t;
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.find("Step") != std::string::npos && line.find("c_ket") != std::string::npos) {
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.rfind("Loop time", 0) == 0) break;
    std::istringstream ls(line);
    double s, tm, ke, er, keh, erh;
    if (ls >> s >> tm >> ke >> er >> keh >> erh) {
      t.step.push_back(s);
      t.time.push_back(tm);
      t.ke.push_back(ke);
      t.erot.push_back(er);
      t.ke_half.push_back(keh);
      t.erot_half.push_back(erh);
    }
  }
  if (t.step.empty())
    throw std::runtime_error(log_path + ": no thermo rows (step time c_ket c_erot c_keh c_erh)");
  return t;
}

}  // namespace rockcut
