// rockcut: state -> FrameData copy. Floats are enough for drawing (a 0.2 m block
// at 1e-7 relative precision is 20 nm) and halve the snapshot's size.
#include "render/snapshot.hpp"

#include <cmath>
#include <stdexcept>

namespace rockcut::render {

FrameData snapshot(const ParticleState& p, const std::vector<CrackEvent>& cracks,
                   const WallSet& walls) {
  FrameData f;
  const size_t n = p.size();
  if (p.y.size() != n || p.r.size() != n)
    throw std::runtime_error("snapshot: ParticleState arrays x, y, r differ in length");
  f.x.assign(p.x.begin(), p.x.end());
  f.y.assign(p.y.begin(), p.y.end());
  f.r.assign(p.r.begin(), p.r.end());
  if (p.x0.size() == n && p.y0.size() == n) {
    f.displacement.resize(n);
    for (size_t i = 0; i < n; ++i)
      f.displacement[i] = float(std::hypot(p.x[i] - p.x0[i], p.y[i] - p.y0[i]));
  }
  if (p.vx.size() == n && p.vy.size() == n) {
    f.speed.resize(n);
    for (size_t i = 0; i < n; ++i) f.speed[i] = float(std::hypot(p.vx[i], p.vy[i]));
  }
  f.cracks.reserve(cracks.size());
  for (const CrackEvent& c : cracks)
    f.cracks.push_back({c.x, c.y, c.angle, c.length, c.type == CrackType::kShear ? 1 : 0});
  f.walls.reserve(walls.walls.size());
  for (const Wall& w : walls.walls) {
    WallOutline o;
    o.is_arc = w.shape == WallShape::kArc;
    o.ax = w.ax, o.ay = w.ay, o.bx = w.bx, o.by = w.by;
    o.cx = w.cx, o.cy = w.cy, o.rho = w.rho, o.a0 = w.a0, o.a1 = w.a1;
    o.group = w.group;
    f.walls.push_back(o);
  }
  f.wall_group_names = walls.group_names;
  return f;
}

FrameData snapshot(const ParticleState& p, const BondState& bonds,
                   const std::vector<CrackEvent>& cracks, const WallSet& walls) {
  FrameData f = snapshot(p, cracks, walls);
  const size_t n = p.size();
  f.broken_bonds.assign(n, 0.f);
  for (size_t b = 0; b < bonds.size(); ++b) {
    if (bonds.intact[b]) continue;
    if (bonds.i[b] >= n || bonds.j[b] >= n)
      throw std::runtime_error("snapshot: bond " + std::to_string(b) + " names disc " +
                               std::to_string(std::max(bonds.i[b], bonds.j[b])) + " of " +
                               std::to_string(n));
    f.broken_bonds[bonds.i[b]] += 1.f;
    f.broken_bonds[bonds.j[b]] += 1.f;
  }
  return f;
}

}  // namespace rockcut::render
