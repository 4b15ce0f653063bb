// rockcut: bookkeeping methods of the state containers.
#include <algorithm>
#include <cmath>

#include "core/contacts.hpp"
#include "core/state.hpp"
#include "core/walls.hpp"

namespace rockcut {

void ParticleState::resize(size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &w, &theta, &fx, &fy, &t, &r, &inv_m, &inv_i, &m, &inertia,
                  &x0, &y0})
    v->resize(n, 0.0);
  mat.resize(n, 0);
  fix.resize(n, kFree);
  id.resize(n, 0);
}

size_t ParticleState::add(double px, double py, double radius, double density, double thickness,
                          uint16_t material) {
  const size_t k = size();
  resize(k + 1);
  x[k] = x0[k] = px;
  y[k] = y0[k] = py;
  r[k] = radius;
  const double mass = density * M_PI * radius * radius * thickness;
  m[k] = mass;
  inertia[k] = 0.5 * mass * radius * radius;
  inv_m[k] = 1.0 / mass;
  inv_i[k] = 1.0 / inertia[k];
  mat[k] = material;
  id[k] = static_cast<uint32_t>(k);
  return k;
}

void ParticleState::compact(const std::vector<char>& keep) {
  size_t out = 0;
  for (size_t k = 0; k < size(); ++k) {
    if (!keep[k]) continue;
    for (auto* v : {&x, &y, &vx, &vy, &w, &theta, &fx, &fy, &t, &r, &inv_m, &inv_i, &m, &inertia,
                    &x0, &y0})
      (*v)[out] = (*v)[k];
    mat[out] = mat[k];
    fix[out] = fix[k];
    id[out] = id[k];
    ++out;
  }
  resize(out);
}

size_t BondState::intact_count() const {
  return static_cast<size_t>(std::count(intact.begin(), intact.end(), 1));
}

void ContactList::resize(size_t n) {
  i.resize(n);
  j.resize(n);
  for (auto* v : {&fn, &fs, &fx, &fy, &ti, &tj, &kn}) v->resize(n, 0.0);
  bond.resize(n, -1);
}

int WallSet::group(const std::string& name) {
  for (size_t g = 0; g < group_names.size(); ++g)
    if (group_names[g] == name) return static_cast<int>(g);
  group_names.push_back(name);
  for (auto* v : {&group_fx, &group_fy, &group_m, &group_refx, &group_refy}) v->push_back(0.0);
  return static_cast<int>(group_names.size() - 1);
}

void WallSet::advance(double dt) {
  for (Wall& wl : walls) {
    const double dx = wl.vx * dt, dy = wl.vy * dt;
    if (wl.omega != 0.0) {
      // Rigid rotation about the pivot, then translation.
      const double c = std::cos(wl.omega * dt), s = std::sin(wl.omega * dt);
      auto rot = [&](double& px, double& py) {
        const double rx = px - wl.px, ry = py - wl.py;
        px = wl.px + c * rx - s * ry;
        py = wl.py + s * rx + c * ry;
      };
      rot(wl.ax, wl.ay);
      rot(wl.bx, wl.by);
      rot(wl.cx, wl.cy);
      wl.a0 += wl.omega * dt;
      wl.a1 += wl.omega * dt;
    }
    wl.ax += dx; wl.ay += dy;
    wl.bx += dx; wl.by += dy;
    wl.cx += dx; wl.cy += dy;
    wl.px += dx; wl.py += dy;
  }
  for (size_t g = 0; g < group_names.size(); ++g) {
    // The group's reference point follows its first wall's translation.
    for (const Wall& wl : walls)
      if (wl.group == static_cast<int>(g)) {
        group_refx[g] += wl.vx * dt;
        group_refy[g] += wl.vy * dt;
        break;
      }
  }
}

}  // namespace rockcut
