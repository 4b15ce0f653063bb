// rockcut: the verification suite's measurements and their analytical values.
#include "studies/verification_checks.hpp"

#include <algorithm>
#include <cmath>

#include "io/csv_table.hpp"
#include "io/results_h5.hpp"
#include "kernels/contact_laws.hpp"

namespace rockcut {
namespace {

using kernels::series;

// The rows of trajectory.csv of one disc, in step order.
struct Track {
  std::vector<double> t, x, y, vx, vy, w, fx, fy;
};

Track track_of(const CaseRun& run, uint32_t id) {
  const CsvTable csv(run.out + "/trajectory.csv");
  Track tr;
  for (size_t r = 0; r < csv.rows(); ++r) {
    if (csv.id(r, "id") != id) continue;
    tr.t.push_back(csv.number(r, "time_s"));
    tr.x.push_back(csv.number(r, "x_m"));
    tr.y.push_back(csv.number(r, "y_m"));
    tr.vx.push_back(csv.number(r, "vx_m_s"));
    tr.vy.push_back(csv.number(r, "vy_m_s"));
    tr.w.push_back(csv.number(r, "spin_rad_s"));
    tr.fx.push_back(csv.number(r, "fx_N"));
    tr.fy.push_back(csv.number(r, "fy_N"));
  }
  if (tr.t.size() < 3)
    throw std::runtime_error(run.out + "/trajectory.csv: too few rows of " + std::to_string(id));
  return tr;
}

// The last row of walls.csv: force and moment on the named group.
std::vector<double> group_force_at_end(const CaseRun& run, const CaseParams& p) {
  const CsvTable csv(run.out + "/walls.csv");
  if (csv.rows() == 0) p.fail("walls.csv of " + run.out + " has no rows");
  const size_t r = csv.rows() - 1;
  const std::string& g = p.group;
  if (!csv.has(g + "_fx_N")) p.fail("no wall group '" + g + "' in " + run.out + "/walls.csv");
  return {csv.number(r, g + "_fx_N"), csv.number(r, g + "_fy_N"), csv.number(r, g + "_moment_Nm")};
}

double viscous_beta(const Model& m) {
  return m.params.sim.damping == DampingKind::kViscous ? m.params.sim.viscous_beta : 0.0;
}

// Duration (each step's dt while the disc felt a force) and the normal direction.
double contact_time(const Track& tr, double& nx, double& ny) {
  double dur = 0;
  nx = ny = 0;
  for (size_t k = 1; k < tr.t.size(); ++k)
    if (tr.fx[k] != 0.0 || tr.fy[k] != 0.0) {
      dur += tr.t[k] - tr.t[k - 1];
      nx += tr.fx[k];
      ny += tr.fy[k];
    }
  const double n = std::hypot(nx, ny);
  if (n > 0) nx /= n, ny /= n;
  return dur;
}

// Normal collision of two discs (ids a, b) or of a disc and the scene's first wall (id a):
// linear spring with an optional dashpot of beta times critical: t_c = pi / (w0 sqrt(1 -
// beta^2)), w0 = sqrt(k / m*), e = exp(-beta pi / sqrt(1 - beta^2)).
std::vector<VerificationRow> check_collision(const CaseParams& p, const CaseRun& run) {
  const Model& m = *run.start;
  const bool wall = p.ids.size() == 1;
  const std::vector<size_t> d = p.discs(m, wall ? 1 : 2);
  const auto& mt = m.params.materials;
  double k, meff;
  if (wall) {
    if (m.walls.walls.empty()) p.fail("a disc-wall collision needs a wall");
    k = series(mt[m.p.mat[d[0]]].kn, m.walls.walls[0].kn);
    meff = m.p.m[d[0]];
  } else {
    k = series(mt[m.p.mat[d[0]]].kn, mt[m.p.mat[d[1]]].kn);
    meff = m.p.m[d[0]] * m.p.m[d[1]] / (m.p.m[d[0]] + m.p.m[d[1]]);
  }
  const double beta = viscous_beta(m);  // disc-wall contacts carry dashpots too
  const double wd = std::sqrt(k / meff) * std::sqrt(1 - beta * beta);
  const Track a = track_of(run, uint32_t(p.ids[0]));
  double nx, ny;
  const double dur = contact_time(wall ? a : track_of(run, uint32_t(p.ids[1])), nx, ny);
  // Relative velocity along n (from a to b, or from the wall to the disc).
  auto vn = [&](size_t row) {
    if (wall) return a.vx[row] * nx + a.vy[row] * ny;
    const Track b = track_of(run, uint32_t(p.ids[1]));
    return (b.vx[row] - a.vx[row]) * nx + (b.vy[row] - a.vy[row]) * ny;
  };
  const double e = -vn(a.t.size() - 1) / vn(0);
  return {compare(run, p, "duration_s", "pi / (w0 sqrt(1 - beta^2)), w0 = sqrt(k / m*)", M_PI / wd,
                  dur),
          compare(run, p, "restitution", "exp(-beta pi / sqrt(1 - beta^2))",
                  std::exp(-beta * M_PI / std::sqrt(1 - beta * beta)), e)};
}

// A striker (ids[0]) meets two equal discs (ids[1], ids[2]) at once, at phi to each line
// of centres; frictionless and elastic, momentum and energy give the velocities after.
std::vector<VerificationRow> check_oblique(const CaseParams& p, const CaseRun& run) {
  const Model& m = *run.start;
  const std::vector<size_t> d = p.discs(m, 3);
  for (size_t q : d)
    if (std::fabs(m.p.m[q] - m.p.m[d[0]]) > 1e-12 * m.p.m[d[0]])
      p.fail("the oblique check needs three equal discs");
  const double v0 = m.p.vx[d[0]];
  const double s = std::fabs(m.p.y[d[1]] - m.p.y[d[0]]) / (m.p.r[d[0]] + m.p.r[d[1]]);
  const double c2 = 1 - s * s;
  const Track st = track_of(run, uint32_t(p.ids[0]));
  const Track a = track_of(run, uint32_t(p.ids[1])), b = track_of(run, uint32_t(p.ids[2]));
  const size_t e = st.t.size() - 1;
  const double u = 0.5 * (std::hypot(a.vx[e], a.vy[e]) + std::hypot(b.vx[e], b.vy[e]));
  return {compare(run, p, "striker_vx_m_s", "v (1 - 2 cos^2 phi) / (1 + 2 cos^2 phi)",
                  v0 * (1 - 2 * c2) / (1 + 2 * c2), st.vx[e], v0),
          compare(run, p, "struck_speed_m_s", "2 v cos phi / (1 + 2 cos^2 phi)",
                  2 * v0 * std::sqrt(c2) / (1 + 2 * c2), u, v0)};
}

double friction_with_wall(const Model& m, size_t disc) {
  if (m.walls.walls.empty()) return m.params.materials[m.p.mat[disc]].mu;
  return std::min(m.params.materials[m.p.mat[disc]].mu, m.walls.walls[0].mu);
}

// A disc thrown along a floor without spin slides, then rolls: friction mu g decelerates
// it and spins it up until v = w r, at v0 / (1 + m r^2 / I) after v0 / (mu g (1 + m r^2 / I)).
std::vector<VerificationRow> check_sliding(const CaseParams& p, const CaseRun& run) {
  const Model& m = *run.start;
  const size_t q = p.discs(m, 1)[0];
  const double g = std::hypot(m.params.sim.gx, m.params.sim.gy), v0 = m.p.vx[q];
  const double mu = friction_with_wall(m, q),
               f = 1 + m.p.m[q] * m.p.r[q] * m.p.r[q] / m.p.inertia[q];
  const Track tr = track_of(run, uint32_t(p.ids[0]));
  // Slip at the contact point below the disc: vx + w r; the first step it is ~0.
  double t_roll = -1;
  for (size_t k = 1; k < tr.t.size() && t_roll < 0; ++k)
    if (std::fabs(tr.vx[k] + tr.w[k] * m.p.r[q]) < 1e-3 * std::fabs(v0)) t_roll = tr.t[k];
  return {
      compare(run, p, "rolling_speed_m_s", "v0 / (1 + I / m r^2)", v0 * (f - 1) / f, tr.vx.back()),
      compare(run, p, "slip_time_s", "v0 / (mu g (1 + m r^2 / I))", v0 / (mu * g * f), t_roll)};
}

// Least-squares s = c0 + c1 t + c2 t^2 / 2; returns c2.
double quadratic_acceleration(const std::vector<double>& t, const std::vector<double>& s) {
  std::vector<std::array<double, 3>> basis;
  for (double v : t) basis.push_back({1, v, 0.5 * v * v});
  return least_squares3(basis, s)[2];
}

// A disc on the first wall (an incline) under gravity: it rolls if tan theta <= mu (1 +
// m r^2 / I), with a = g sin theta / (1 + I / m r^2), else slides with a = g (sin theta -
// mu cos theta) and spins up at mu g cos theta m r / I.
std::vector<VerificationRow> check_incline(const CaseParams& p, const CaseRun& run) {
  const Model& m = *run.start;
  const size_t q = p.discs(m, 1)[0];
  if (m.walls.walls.empty() || m.walls.walls[0].shape != WallShape::kSegment)
    p.fail("the incline check needs the first wall to be a segment");
  const Wall& wl = m.walls.walls[0];
  const double gx = m.params.sim.gx, gy = m.params.sim.gy, g = std::hypot(gx, gy);
  double dx = wl.bx - wl.ax, dy = wl.by - wl.ay;
  const double len = std::hypot(dx, dy);
  dx /= len, dy /= len;
  if (dx * gx + dy * gy < 0) dx = -dx, dy = -dy;  // down the slope
  const double sin_t = (dx * gx + dy * gy) / g, cos_t = std::sqrt(1 - sin_t * sin_t);
  const double mu = friction_with_wall(m, q), r = m.p.r[q];
  const double mr2_i = m.p.m[q] * r * r / m.p.inertia[q];
  const bool rolls = sin_t <= mu * (1 + mr2_i) * cos_t;
  const double a = rolls ? g * sin_t / (1 + 1 / mr2_i) : g * (sin_t - mu * cos_t);
  const double ratio = rolls ? 1.0 : mu * cos_t * mr2_i / (sin_t - mu * cos_t);
  const Track tr = track_of(run, uint32_t(p.ids[0]));
  std::vector<double> s(tr.t.size());
  for (size_t k = 0; k < s.size(); ++k) s[k] = (tr.x[k] - tr.x[0]) * dx + (tr.y[k] - tr.y[0]) * dy;
  const size_t e = tr.t.size() - 1;
  const double v = tr.vx[e] * dx + tr.vy[e] * dy;
  return {compare(run, p, "acceleration_m_s2",
                  rolls ? "g sin theta / (1 + I / m r^2)" : "g (sin theta - mu cos theta)", a,
                  quadratic_acceleration(tr.t, s)),
          compare(run, p, "spin_over_speed",
                  rolls ? "w r / v = 1 (rolling)" : "mu cos theta (m r^2 / I) / (sin - mu cos)",
                  ratio, std::fabs(tr.w[e]) * r / v)};
}

// Discs at rest on walls under gravity: the named group carries their weight.
std::vector<VerificationRow> check_static(const CaseParams& p, const CaseRun& run) {
  const Model& m = *run.start;
  const double gx = m.params.sim.gx, gy = m.params.sim.gy, g = std::hypot(gx, gy);
  double mass = 0;
  for (double v : m.p.m) mass += v;
  const std::vector<double> f = group_force_at_end(run, p);
  return {compare(run, p, "weight_on_" + p.group + "_N", "sum of m g", mass * g,
                  (f[0] * gx + f[1] * gy) / g)};
}

}  // namespace

std::vector<VerificationRow> check_lattice_elastic(const CaseParams& p, const CaseRun& run);
std::vector<VerificationRow> check_wave_speed(const CaseParams& p, const CaseRun& run);
std::vector<VerificationRow> check_energy_drift(const CaseParams& p, const CaseRun& run);
std::vector<VerificationRow> check_energy_balance(const CaseParams& p, const CaseRun& run);

std::vector<size_t> CaseParams::discs(const Model& m, size_t n, bool at_least) const {
  if (at_least ? ids.size() < n : ids.size() != n)
    fail("the check needs " + std::string(at_least ? "at least " : "") + std::to_string(n) +
         " disc ids");
  std::vector<size_t> out;
  for (double v : ids) {
    const auto it = std::find(m.p.id.begin(), m.p.id.end(), uint32_t(v));
    if (v < 0 || v != std::floor(v) || it == m.p.id.end())
      fail("no disc of id " + std::to_string(v) + " in the scene");
    out.push_back(size_t(it - m.p.id.begin()));
  }
  return out;
}

std::array<double, 3> least_squares3(const std::vector<std::array<double, 3>>& basis,
                                     const std::vector<double>& y) {
  double A[3][4] = {};
  for (size_t k = 0; k < basis.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) A[i][j] += basis[k][i] * basis[k][j];
      A[i][3] += basis[k][i] * y[k];
    }
  for (int c = 0; c < 3; ++c)
    for (int r = c + 1; r < 3; ++r) {
      const double f = A[r][c] / A[c][c];
      for (int j = c; j < 4; ++j) A[r][j] -= f * A[c][j];
    }
  std::array<double, 3> x{};
  for (int r = 2; r >= 0; --r) {
    x[r] = A[r][3];
    for (int j = r + 1; j < 3; ++j) x[r] -= A[r][j] * x[j];
    x[r] /= A[r][r];
  }
  return x;
}

VerificationRow compare(const CaseRun& run, const CaseParams& p, const std::string& quantity,
                        const std::string& formula, double expected, double measured,
                        double scale) {
  VerificationRow r;
  r.name = run.name;
  r.quantity = quantity;
  r.formula = formula;
  r.expected = expected;
  r.measured = measured;
  const double s = scale != 0 ? std::fabs(scale) : std::fabs(expected);
  r.error = s > 0 ? std::fabs(measured - expected) / s : std::fabs(measured - expected);
  if (!std::isfinite(r.error)) r.error = INFINITY;
  auto it = p.tolerance.find(quantity);
  r.tolerance = it == p.tolerance.end() ? 0.0 : it->second;
  r.pass = r.tolerance <= 0 || r.error <= r.tolerance;
  return r;
}

const std::map<std::string, CheckFn>& verification_checks() {
  static const std::map<std::string, CheckFn> checks = {{"collision", check_collision},
                                                        {"oblique", check_oblique},
                                                        {"sliding", check_sliding},
                                                        {"incline", check_incline},
                                                        {"static", check_static},
                                                        {"lattice_elastic", check_lattice_elastic},
                                                        {"wave_speed", check_wave_speed},
                                                        {"energy_drift", check_energy_drift},
                                                        {"energy_balance", check_energy_balance}};
  return checks;
}

}  // namespace rockcut
