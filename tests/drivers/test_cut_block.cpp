// The cut's block: a block carved out of a larger packing keeps exactly the discs,
// bonds and bond strengths of that packing inside it (the block-size check compares
// boundaries on one realisation of the rock), and a settled block leaves its
// supports holding none of the stress locked in by the generation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "analysis/fragments.hpp"
#include "drivers/cut_scene.hpp"
#include "engine/engine.hpp"

namespace fs = std::filesystem;
using namespace rockcut;

namespace {

Config small_cut(const std::string& extra, int settle_steps = 0) {
  register_builtin_scenes();
  const std::string text = std::string("scene = \"cut\"\nseed = 3\nmaterial = \"") +
                           ROCKCUT_TEST_DATA +
                           "/prov5.toml\"\n[cut]\nsettle_steps = " + std::to_string(settle_steps) +
                           "\n[pick]\ncut_depth_mm = 5\n[block]\n" + extra;
  return load_config_text(text, "carve.toml", {});
}

Model build(const Config& cfg, CutSetup& s) {
  s = cut_setup(cfg);
  const std::string out = fs::temp_directory_path() / "rockcut_carve";
  fs::create_directories(out);
  RunOptions opt;
  opt.out_dir = out;
  opt.quiet = true;
  return build_cut_model(cfg, s, opt);
}

}  // namespace

TEST(Carve, KeepsTheDiscsAndBondStrengthsOfThePacking) {
  CutSetup sf, sc;
  const Model full = build(small_cut("width_mm = 24\nheight_mm = 15\n"), sf);
  const Model cut = build(
      small_cut(
          "width_mm = 16\nheight_mm = 10\ncarve_from_width_mm = 24\ncarve_from_height_mm = 15\n"),
      sc);
  const double W = 16e-3, H = 10e-3;
  ASSERT_GT(cut.p.size(), 50u);
  ASSERT_LT(cut.p.size(), full.p.size());
  // The carved discs are the full block's discs that lie wholly inside the block (found
  // by id: each model stores its discs in its own order).
  size_t inside = 0;
  std::map<uint32_t, size_t> at;
  for (size_t k = 0; k < full.p.size(); ++k) {
    inside += full.p.x[k] + full.p.r[k] <= W && full.p.y[k] - full.p.r[k] >= -H;
    at[full.p.id[k]] = k;
  }
  EXPECT_EQ(cut.p.size(), inside);
  for (size_t k = 0; k < cut.p.size(); ++k) {
    ASSERT_TRUE(at.count(cut.p.id[k]));
    const size_t f = at[cut.p.id[k]];
    EXPECT_EQ(cut.p.x[k], full.p.x[f]);
    EXPECT_EQ(cut.p.y[k], full.p.y[f]);
    EXPECT_EQ(cut.p.r[k], full.p.r[f]);
  }
  // Bonds: same pairs, same strengths, every one of them carried by a contact.
  std::map<std::pair<uint32_t, uint32_t>, std::pair<double, double>> strength;
  size_t full_inside = 0;
  for (size_t b = 0; b < full.bonds.size(); ++b) {
    const uint32_t i = full.bonds.i[b], j = full.bonds.j[b];
    strength[{full.p.id[i], full.p.id[j]}] = {full.bonds.tn[b], full.bonds.ts[b]};
    auto in = [&](uint32_t q) {
      return full.p.x[q] + full.p.r[q] <= W && full.p.y[q] - full.p.r[q] >= -H;
    };
    full_inside += in(i) && in(j);
  }
  EXPECT_EQ(cut.bonds.size(), full_inside);
  for (size_t b = 0; b < cut.bonds.size(); ++b) {
    const auto key = std::make_pair(cut.p.id[cut.bonds.i[b]], cut.p.id[cut.bonds.j[b]]);
    ASSERT_TRUE(strength.count(key));
    EXPECT_EQ(cut.bonds.tn[b], strength[key].first);
    EXPECT_EQ(cut.bonds.ts[b], strength[key].second);
  }
  std::vector<int> carried(cut.bonds.size(), 0);
  for (size_t k = 0; k < cut.contacts.size(); ++k) {
    const int32_t b = cut.contacts.bond[k];
    if (b < 0) {  // a candidate pair of the packing: kept, but with no force history
      EXPECT_EQ(cut.contacts.fn[k], 0.0);
      EXPECT_EQ(cut.contacts.fs[k], 0.0);
      continue;
    }
    EXPECT_EQ(cut.contacts.i[k], cut.bonds.i[b]);
    EXPECT_EQ(cut.contacts.j[k], cut.bonds.j[b]);
    ++carried[b];
  }
  for (int c : carried) EXPECT_EQ(c, 1);
  // The pair list's merge needs each of its two lists in key order.
  for (size_t k = 1; k < cut.contacts.size(); ++k) {
    if (k == cut.contacts.bonded) continue;
    EXPECT_LT(std::make_pair(cut.contacts.i[k - 1], cut.contacts.j[k - 1]),
              std::make_pair(cut.contacts.i[k], cut.contacts.j[k]));
  }
  // The walls stand at the carved block's faces.
  EXPECT_EQ(sc.block_width, W);
  EXPECT_EQ(sc.spec.width, 24e-3);
}

TEST(Carve, RejectsAPackingSmallerThanTheBlock) {
  for (const char* key : {"carve_from_width_mm = 12", "carve_from_height_mm = 8"}) {
    const Config cfg = small_cut(std::string("width_mm = 16\nheight_mm = 10\n") + key + "\n");
    try {
      (void)cut_setup(cfg);
      ADD_FAILURE() << key << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(key).substr(0, 17)), std::string::npos)
          << e.what();
    }
  }
}

// Force on the fixed supports after one step, before the pick arrives [N].
static double support_force(Model& m) {
  Engine e(m);
  e.step();
  const int fixed = m.walls.group("fixed");
  return std::hypot(m.walls.group_fx[fixed], m.walls.group_fy[fixed]);
}

TEST(SettledBlock, SupportsHoldNoLockedInStress) {
  CutSetup s0, s1;
  Model raw = build(small_cut("width_mm = 20\nheight_mm = 12\n", 0), s0);
  Model settled = build(small_cut("width_mm = 20\nheight_mm = 12\n", 1500), s1);
  EXPECT_EQ(settled.p.size(), raw.p.size());
  EXPECT_TRUE(settled.cracks.empty());  // the settling's cracks are counted apart
  // The bonds the settling broke are dropped; every bond left is intact and still
  // carried by the contact of its pair.
  EXPECT_EQ(settled.bonds.size() + size_t(s1.settle_cracks), raw.bonds.size());
  EXPECT_EQ(settled.bonds.intact_count(), settled.bonds.size());
  std::vector<int> carried(settled.bonds.size(), 0);
  for (size_t k = 0; k < settled.contacts.size(); ++k) {
    const int32_t b = settled.contacts.bond[k];
    if (b < 0) continue;
    EXPECT_EQ(settled.contacts.i[k], settled.bonds.i[b]);
    EXPECT_EQ(settled.contacts.j[k], settled.bonds.j[b]);
    ++carried[b];
  }
  for (int c : carried) EXPECT_EQ(c, 1);
  // The supports touch the settled block and the pick starts its gap ahead of it (the
  // extents as built: the step below moves the discs).
  double xmax = -1, ymin = 1, xmin = 1;
  for (size_t k = 0; k < settled.p.size(); ++k) {
    xmax = std::max(xmax, settled.p.x[k] + settled.p.r[k]);
    ymin = std::min(ymin, settled.p.y[k] - settled.p.r[k]);
    xmin = std::min(xmin, settled.p.x[k] - settled.p.r[k]);
  }
  const double f_raw = support_force(raw), f_settled = support_force(settled);
  // The generation walls hold the packing's residual stress (~2 MPa over the faces).
  EXPECT_GT(f_raw, 1e4);
  EXPECT_LT(f_settled, 1e-3 * f_raw) << f_raw;
  EXPECT_NEAR(s1.x_entry, xmin, 1e-15);
  const int fixed = settled.walls.group("fixed");
  bool far = false, bottom = false;
  for (const Wall& w : settled.walls.walls) {
    if (w.group != fixed) continue;
    far = far || (w.ax == xmax && w.bx == xmax);
    bottom = bottom || (w.ay == ymin && w.by == ymin);
  }
  EXPECT_TRUE(far && bottom);
}

// At seed 7 the 60 x 35 mm block's settling frees a disc and throws it off the block (at
// seed 3 before the kick was averaged over a changed step: ~0.6 J, ~1.7 mm off the back
// face); the far support, placed at the extents, stood off the rock by that much and the
// pick pushed the whole block for 1.6 mm with no crack. Thrown discs are
// removed, so every support touches the bonded rock. The rock is the three-seed fit of
// rock 5, pinned in tests/data: the re-fitted one throws no disc at this seed.
TEST(SettledBlock, DiscsThrownOffTheBlockAreRemoved) {
  register_builtin_scenes();
  const std::string data = ROCKCUT_TEST_DATA;
  const std::string scene = data + "/../../scenes/cut.toml";
  CutSetup s;
  Model m = build(load_config(scene, {"seed=7", "block.width_mm=60", "block.height_mm=35",
                                      "material=" + data + "/rock5-fit3.toml"}),
                  s);
  EXPECT_GE(s.settle_thrown, 1);
  EXPECT_GE(s.settle_loose, s.settle_thrown);
  // Extents of the discs that kept a bond, against every disc's and the supports'.
  const std::vector<uint32_t> nb = bonds_per_disc(m.bonds, m.p.size(), true);
  double bx0 = 1, bx1 = -1, by0 = 1, ax0 = 1, ax1 = -1, ay0 = 1, ay1 = -1;
  for (size_t k = 0; k < m.p.size(); ++k) {
    const double x = m.p.x[k], y = m.p.y[k], r = m.p.r[k];
    ax0 = std::min(ax0, x - r);
    ax1 = std::max(ax1, x + r);
    ay0 = std::min(ay0, y - r);
    ay1 = std::max(ay1, y + r);
    if (nb[k] == 0) continue;
    bx0 = std::min(bx0, x - r);
    bx1 = std::max(bx1, x + r);
    by0 = std::min(by0, y - r);
  }
  EXPECT_LT(ax1 - bx1, 1e-9);
  EXPECT_LT(bx0 - ax0, 1e-9);
  EXPECT_LT(by0 - ay0, 1e-9);
  EXPECT_LT(ay1, 0.1e-3);  // nothing lies above the free top surface
  const int fixed = m.walls.group("fixed");
  for (const Wall& w : m.walls.walls) {
    if (w.group != fixed) continue;
    if (w.ax == w.bx) {
      EXPECT_NEAR(w.ax, bx1, 1e-9);
    } else {
      EXPECT_NEAR(w.ay, by0, 1e-9);
    }
  }
  // Every bond and contact still names live discs; bonded contacts carry their bonds.
  for (size_t b = 0; b < m.bonds.size(); ++b)
    ASSERT_LT(std::max(m.bonds.i[b], m.bonds.j[b]), m.p.size());
  for (size_t k = 0; k < m.contacts.size(); ++k) {
    ASSERT_LT(std::max(m.contacts.i[k], m.contacts.j[k]), m.p.size());
    const int32_t b = m.contacts.bond[k];
    if (b < 0) continue;
    EXPECT_EQ(std::make_pair(m.bonds.i[b], m.bonds.j[b]),
              std::make_pair(m.contacts.i[k], m.contacts.j[k]));
  }
}
