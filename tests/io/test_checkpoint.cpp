// rockcut: checkpoints restore every field bit for bit; damaged files are refused; fallback works.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/fields.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "tests/support/files.hpp"
#include "tests/support/h5_fixture.hpp"

using namespace rockcut;

namespace {

std::string fresh_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string d =
      ::testing::TempDir() + "rockcut_ckpt_" + std::to_string(getpid()) + "_" + info->name();
  std::string cmd = "rm -rf '" + d + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  return d;
}

using rockcut::fixture::slurp;

void spit(const std::string& p, const std::string& b) { std::ofstream(p, std::ios::binary) << b; }

// Field by field, written independently of the serializer so that a field it forgets fails here.
void expect_equal(const Model& a, const Model& b) {
  const SimParams &s = a.params.sim, &t = b.params.sim;
  EXPECT_EQ(s.thickness, t.thickness);
  EXPECT_EQ(s.damping, t.damping);
  EXPECT_EQ(s.local_damping, t.local_damping);
  EXPECT_EQ(s.viscous_beta, t.viscous_beta);
  EXPECT_EQ(s.gx, t.gx);
  EXPECT_EQ(s.gy, t.gy);
  EXPECT_EQ(s.dt_safety, t.dt_safety);
  EXPECT_EQ(s.dt_user, t.dt_user);
  EXPECT_EQ(s.dt_every, t.dt_every);
  EXPECT_EQ(s.skin_fraction, t.skin_fraction);
  EXPECT_EQ(s.guard_every, t.guard_every);
  EXPECT_EQ(s.guard_overlap, t.guard_overlap);
  EXPECT_EQ(s.threads, t.threads);
  EXPECT_EQ(s.energy, t.energy);
  ASSERT_EQ(a.params.materials.size(), b.params.materials.size());
  for (size_t k = 0; k < a.params.materials.size(); ++k) {
    const Material &m = a.params.materials[k], &n = b.params.materials[k];
    EXPECT_EQ(m.name, n.name);
    EXPECT_EQ(m.density, n.density);
    EXPECT_EQ(m.kn, n.kn);
    EXPECT_EQ(m.ks, n.ks);
    EXPECT_EQ(m.mu, n.mu);
    EXPECT_EQ(m.bond, n.bond);
    EXPECT_EQ(m.tn_mean, n.tn_mean);
    EXPECT_EQ(m.tn_std, n.tn_std);
    EXPECT_EQ(m.ts_mean, n.ts_mean);
    EXPECT_EQ(m.ts_std, n.ts_std);
    EXPECT_EQ(m.pb_lambda, n.pb_lambda);
    EXPECT_EQ(m.pb_kn, n.pb_kn);
    EXPECT_EQ(m.pb_ks, n.pb_ks);
    EXPECT_EQ(m.pb_tn_mean, n.pb_tn_mean);
    EXPECT_EQ(m.pb_tn_std, n.pb_tn_std);
    EXPECT_EQ(m.pb_ts_mean, n.pb_ts_mean);
    EXPECT_EQ(m.pb_ts_std, n.pb_ts_std);
  }
  // The containers, array by array (their field lists), bit for bit.
  EXPECT_EQ(fields::first_difference(a.p, b.p), "");
  EXPECT_EQ(fields::first_difference(a.bonds, b.bonds), "");
  EXPECT_EQ(a.bonds.model, b.bonds.model);
  EXPECT_EQ(fields::first_difference(a.contacts, b.contacts), "");
  EXPECT_EQ(a.contacts.bonded, b.contacts.bonded);
  EXPECT_EQ(fields::first_difference(a.wall_contacts, b.wall_contacts), "");
  ASSERT_EQ(a.walls.walls.size(), b.walls.walls.size());
  for (size_t k = 0; k < a.walls.walls.size(); ++k) {
    const Wall &w = a.walls.walls[k], &v = b.walls.walls[k];
    EXPECT_EQ(w.shape, v.shape);
    EXPECT_EQ(w.ax, v.ax);
    EXPECT_EQ(w.ay, v.ay);
    EXPECT_EQ(w.bx, v.bx);
    EXPECT_EQ(w.by, v.by);
    EXPECT_EQ(w.cx, v.cx);
    EXPECT_EQ(w.cy, v.cy);
    EXPECT_EQ(w.rho, v.rho);
    EXPECT_EQ(w.a0, v.a0);
    EXPECT_EQ(w.a1, v.a1);
    EXPECT_EQ(w.vx, v.vx);
    EXPECT_EQ(w.vy, v.vy);
    EXPECT_EQ(w.omega, v.omega);
    EXPECT_EQ(w.px, v.px);
    EXPECT_EQ(w.py, v.py);
    EXPECT_EQ(w.kn, v.kn);
    EXPECT_EQ(w.ks, v.ks);
    EXPECT_EQ(w.mu, v.mu);
    EXPECT_EQ(w.group, v.group);
  }
  EXPECT_EQ(a.walls.group_names, b.walls.group_names);
  EXPECT_EQ(a.walls.group_fx, b.walls.group_fx);
  EXPECT_EQ(a.walls.group_fy, b.walls.group_fy);
  EXPECT_EQ(a.walls.group_m, b.walls.group_m);
  EXPECT_EQ(a.walls.group_refx, b.walls.group_refx);
  EXPECT_EQ(a.walls.group_refy, b.walls.group_refy);
  ASSERT_EQ(a.cracks.size(), b.cracks.size());
  for (size_t k = 0; k < a.cracks.size(); ++k)
    EXPECT_EQ(std::memcmp(&a.cracks[k].step, &b.cracks[k].step, 48), 0) << "crack " << k;
  for (size_t k = 0; k < a.cracks.size(); ++k) {
    EXPECT_EQ(a.cracks[k].type, b.cracks[k].type);
    EXPECT_EQ(a.cracks[k].i, b.cracks[k].i);
    EXPECT_EQ(a.cracks[k].j, b.cracks[k].j);
    EXPECT_EQ(a.cracks[k].energy, b.cracks[k].energy);
    EXPECT_EQ(a.cracks[k].penetration, b.cracks[k].penetration);
  }
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.dt_critical, b.dt_critical);
  EXPECT_EQ(a.x_ref, b.x_ref);
  EXPECT_EQ(a.y_ref, b.y_ref);
  EXPECT_EQ(a.wall_travel, b.wall_travel);
  EXPECT_EQ(a.skin, b.skin);
  EXPECT_EQ(a.need_rebuild, b.need_rebuild);
  EXPECT_EQ(std::memcmp(&a.energy, &b.energy, sizeof a.energy), 0);
  EXPECT_TRUE(a.rng == b.rng);
}

const nlohmann::json kDriver = {{"pick_x", 0.0125}, {"rows", {{1.0, 2.0}, {3.0, 4.5}}}};
const std::string kScene = "[rock]\nwidth = 0.2\n";

}  // namespace

TEST(Checkpoint, SaveLoadRestoresEveryField) {
  std::string dir = fresh_dir();
  Model a = fixture::random_model(11);
  save_checkpoint(dir, a, kDriver, kScene);
  Model b;
  nlohmann::json drv;
  std::string scene;
  ASSERT_TRUE(load_checkpoint(dir, b, drv, scene));
  expect_equal(a, b);
  EXPECT_EQ(drv, kDriver);
  EXPECT_EQ(scene, kScene);
  EXPECT_EQ(model_hash(a), model_hash(b));
  // The generator continues with the same numbers.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(a.rng(), b.rng());
  // And the hash sees a one-ulp change anywhere.
  b.p.vy[7] = std::nextafter(b.p.vy[7], 1.0);
  EXPECT_NE(model_hash(a), model_hash(b));
}

// The energy switch and ledger are bookkeeping: the hash leaves them out (a run with
// output.energy has the hash of the same run without), the checkpoint keeps them.
TEST(Checkpoint, HashLeavesOutTheEnergyBookkeeping) {
  std::string dir = fresh_dir();
  Model a = fixture::random_model(12);
  a.params.sim.energy = false;
  a.energy = EnergyLedger{};
  const uint64_t plain = model_hash(a);
  a.params.sim.energy = true;
  a.energy.boundary_work = 3.5;
  a.energy.bond_break = 0.25;
  EXPECT_EQ(model_hash(a), plain);
  save_checkpoint(dir, a, kDriver, kScene);
  Model b;
  nlohmann::json drv;
  std::string scene;
  ASSERT_TRUE(load_checkpoint(dir, b, drv, scene));
  EXPECT_TRUE(b.params.sim.energy);
  EXPECT_EQ(b.energy.boundary_work, 3.5);
  EXPECT_EQ(b.energy.bond_break, 0.25);
  // Anything else still moves it.
  a.energy = EnergyLedger{};
  a.params.sim.dt_safety = std::nextafter(a.params.sim.dt_safety, 1.0);
  EXPECT_NE(model_hash(a), plain);
}

TEST(Checkpoint, EmptyModelRoundTrips) {
  std::string dir = fresh_dir();
  Model a, b;
  save_checkpoint(dir, a, nlohmann::json::object(), "");
  nlohmann::json drv;
  std::string scene = "x";
  ASSERT_TRUE(load_checkpoint(dir, b, drv, scene));
  expect_equal(a, b);
  EXPECT_EQ(scene, "");
}

TEST(Checkpoint, MissingFolderMeansNoCheckpoint) {
  Model m;
  nlohmann::json drv;
  std::string scene;
  EXPECT_FALSE(load_checkpoint(fresh_dir(), m, drv, scene));
}

TEST(Checkpoint, TruncatedAndBitFlippedFilesAreRejected) {
  Model a = fixture::random_model(12, 30, 20, 2, 4);
  std::string bytes = checkpoint_bytes(a, kDriver, kScene);
  Model b;
  nlohmann::json drv;
  std::string scene;
  for (size_t cut :
       {size_t{0}, size_t{5}, size_t{20}, bytes.size() / 3, bytes.size() / 2, bytes.size() - 1}) {
    try {
      parse_checkpoint(bytes.substr(0, cut), "cut", b, drv, scene);
      FAIL() << "accepted a file cut at " << cut;
    } catch (const std::runtime_error& e) {
      std::string msg = e.what();
      EXPECT_NE(msg.find("checkpoint 'cut'"), std::string::npos) << msg;
      EXPECT_TRUE(msg.find("truncated") != std::string::npos ||
                  msg.find("checksum") != std::string::npos)
          << msg;
    }
  }
  // A flip of any single bit, sampled over the whole file, is caught.
  int caught = 0, tried = 0;
  for (size_t pos = 0; pos < bytes.size(); pos += 37) {
    std::string bad = bytes;
    bad[pos] = static_cast<char>(bad[pos] ^ (1 << (pos % 8)));
    ++tried;
    try {
      parse_checkpoint(bad, "flip", b, drv, scene);
    } catch (const std::runtime_error&) {
      ++caught;
    }
  }
  EXPECT_EQ(caught, tried);
  // The model was not touched by the failed loads.
  expect_equal(b, Model{});
}

// Offset of the last byte of section `tag`'s body, found by walking the section headers
// (magic, version and byte order, then a tag, a size and a body each).
size_t section_end(const std::string& b, uint32_t tag) {
  size_t at = 16;
  for (uint32_t t = 0;; ++t) {
    uint64_t size = 0;
    std::memcpy(&size, b.data() + at + 4, 8);
    at += 12 + size;
    if (t == tag) return at - 1;
  }
}

// A flag byte other than 0 or 1, under a valid checksum (as a crafted file has it), is
// refused by name; read as a bool it was undefined behaviour (found by the fuzzer).
TEST(Checkpoint, FlagBytesOtherThanZeroOrOneAreRefused) {
  Model a = fixture::random_model(12, 30, 20, 2, 4);
  std::string bytes = checkpoint_bytes(a, kDriver, kScene);
  // need_rebuild is the run section's last field before the energy ledger.
  const size_t at = section_end(bytes, 5) - sizeof(a.energy);
  ASSERT_EQ(bytes[at], char(a.need_rebuild ? 1 : 0));
  for (char v : {char(2), char(96), char(-1)}) {
    std::string bad = bytes;
    bad[at] = v;
    const uint64_t sum = checksum64(bad.data(), bad.size() - 8);
    std::memcpy(&bad[bad.size() - 8], &sum, 8);
    Model b;
    nlohmann::json drv;
    std::string scene;
    try {
      parse_checkpoint(bad, "flag", b, drv, scene);
      FAIL() << "accepted a flag byte " << int(v);
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("not 0 or 1 (section run)"), std::string::npos) << msg;
    }
  }
}

TEST(Checkpoint, FallsBackToThePreviousFile) {
  std::string dir = fresh_dir();
  Model first = fixture::random_model(21, 10, 5, 1, 2), second = first;
  second.step += 1000;
  save_checkpoint(dir, first, {{"n", 1}}, kScene);
  save_checkpoint(dir, second, {{"n", 2}}, kScene);
  std::string cur = dir + "/checkpoint.bin";
  ASSERT_TRUE(std::ifstream(dir + "/checkpoint.prev.bin").good());
  ASSERT_FALSE(std::ifstream(dir + "/checkpoint.bin.tmp").good());
  // .prev holds the first save, apart from the second (a hard link at the time of the save,
  // then the second took checkpoint.bin's name): damaging one leaves the other.
  struct stat sc {
  }, sp{};
  ASSERT_EQ(stat(cur.c_str(), &sc), 0);
  ASSERT_EQ(stat((dir + "/checkpoint.prev.bin").c_str(), &sp), 0);
  EXPECT_NE(sc.st_ino, sp.st_ino);
  Model m;
  nlohmann::json drv;
  std::string scene, note;
  ASSERT_TRUE(load_checkpoint(dir, m, drv, scene, &note));
  EXPECT_EQ(m.step, second.step);
  EXPECT_TRUE(note.empty());
  // Damage the newest: the previous one is used, and the note says why.
  std::string b = slurp(cur);
  spit(cur, b.substr(0, b.size() / 2));
  ASSERT_TRUE(load_checkpoint(dir, m, drv, scene, &note));
  EXPECT_EQ(m.step, first.step);
  EXPECT_EQ(drv["n"], 1);
  EXPECT_NE(note.find("previous checkpoint"), std::string::npos) << note;
  EXPECT_NE(note.find("checksum"), std::string::npos) << note;
  // Only .prev (and a temp) left, as a kill between two renames left it before saves kept
  // .prev as a hard link: still loads.
  std::remove(cur.c_str());
  spit(dir + "/checkpoint.bin.tmp", "partial");
  ASSERT_TRUE(load_checkpoint(dir, m, drv, scene, &note));
  EXPECT_EQ(m.step, first.step);
  // Both damaged: a clear error naming both.
  spit(cur, "garbage that is long enough to have a header....");
  spit(dir + "/checkpoint.prev.bin", "");
  try {
    load_checkpoint(dir, m, drv, scene);
    FAIL();
  } catch (const std::runtime_error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("checkpoint.bin'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("checkpoint.prev.bin'"), std::string::npos) << msg;
  }
}

// A full disk on a save: the error names checkpoint.bin, both checkpoints stay as they
// were, and no temp is left.
TEST(Checkpoint, FailedSaveKeepsTheLastCheckpoint) {
  std::string dir = fresh_dir();
  Model first = fixture::random_model(22, 10, 5, 1, 2), second = first;
  second.step += 1000;
  save_checkpoint(dir, first, {{"n", 1}}, kScene);
  setenv("ROCKCUT_FAIL_WRITE", "checkpoint.bin", 1);  // the next write of that name
  try {
    save_checkpoint(dir, second, {{"n", 2}}, kScene);
    ADD_FAILURE() << "the save passed";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/checkpoint.bin'"), std::string::npos) << e.what();
  }
  unsetenv("ROCKCUT_FAIL_WRITE");
  Model m;
  nlohmann::json drv;
  std::string scene;
  ASSERT_TRUE(load_checkpoint(dir, m, drv, scene));
  EXPECT_EQ(m.step, first.step);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Checkpoint, MidSizeModelRoundTrips) {
  // 50k discs, 100k bonds and contacts (a mid-size cutting scene); its speed is
  // bench/bench_io's.
  std::string dir = fresh_dir();
  Model a = fixture::random_model(31, 50000, 100000, 10, 1000);
  save_checkpoint(dir, a, kDriver, kScene);
  Model b;
  nlohmann::json drv;
  std::string scene;
  ASSERT_TRUE(load_checkpoint(dir, b, drv, scene));
  EXPECT_EQ(slurp(dir + "/checkpoint.bin"), checkpoint_bytes(a, kDriver, kScene));
  EXPECT_EQ(model_hash(a), model_hash(b));
  EXPECT_EQ(b.p.size(), 50000u);
  EXPECT_EQ(b.bonds.size(), 100000u);
}
