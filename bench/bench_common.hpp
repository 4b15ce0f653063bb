// rockcut benchmarks: the engine's benchmark specimen (a bonded box, or the same
// box unbonded), shared by bench_engine and the LAMMPS exporter of bench/peers.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/scene.hpp"
#include "drivers/scene_box.hpp"
#include "io/config.hpp"

namespace rockcut::bench {

struct SpecimenSpec {
  long discs = 20000;  // approximate number of discs
  double rmin_mm = 0.25, rmax_mm = 0.375;
  std::string bond = "contact";   // "contact", "parallel" or "none"
  double tn_N = 2e3, ts_N = 4e3;  // bond strengths (box.tn_N, box.ts_N)
  double top_speed = 0.5;         // [m/s] downward, slow against the ~2 km/s wave speed
  std::string damping = "local";
  double dt_s = 0.0;  // 0: automatic
  int relax_steps = 500;
};

// Side of the square box [mm] that holds about spec.discs discs on the box
// scene's lattice (same spacing formula as drivers/scene_box.cpp, area fraction 0.85).
inline double box_side_mm(const SpecimenSpec& s) {
  const double a = s.rmin_mm, b = s.rmax_mm;
  const double er2 = (a * a + a * b + b * b) / 3.0;
  const double sp = 2.0 * std::sqrt(0.9069 * er2 / 0.85);
  return std::sqrt(double(s.discs) * sp * sp * 0.8660254037844386);
}

inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline Model make_specimen(const SpecimenSpec& s) {
  register_builtin_scenes();
  const double side = box_side_mm(s);
  std::vector<std::string> o = {"box.width_mm=" + num(side),
                                "box.height_mm=" + num(side),
                                "box.rmin_mm=" + num(s.rmin_mm),
                                "box.rmax_mm=" + num(s.rmax_mm),
                                "box.bond=" + s.bond,
                                "box.top_speed_m_s=" + num(s.top_speed),
                                "box.relax_steps=" + std::to_string(s.relax_steps),
                                "box.tn_N=" + num(s.tn_N),
                                "box.ts_N=" + num(s.ts_N),
                                "sim.damping=" + s.damping,
                                "sim.dt_s=" + num(s.dt_s)};
  Config cfg = load_config_text("scene = \"box\"\n", "bench-specimen", o);
  return build_box_model(cfg);
}

}  // namespace rockcut::bench
