// rockcut: a checkpoint whose checksum is valid but whose content is not what a run
// writes (crafted, or written by a faulty build) is refused, naming the file, the section
// and the field, before any of it reaches the engine; load_checkpoint then falls back to
// the previous checkpoint. Issue 21, item 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>

#include "engine/engine.hpp"
#include "io/checkpoint.hpp"
#include "tests/support/small_model.hpp"

using namespace rockcut;

namespace {

// The message of the error parse_checkpoint throws for m; fails when none is thrown.
std::string refusal(const Model& m) {
  Model out;
  nlohmann::json d;
  std::string scene;
  try {
    parse_checkpoint(checkpoint_bytes(m, {{"k", 1}}, "scene = \"box\"\n"), "crafted.bin", out, d,
                     scene);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "the crafted checkpoint was accepted";
  return "";
}

void expect_refused(const std::function<void(Model&)>& craft,
                    std::initializer_list<const char*> parts) {
  Model m = test::small_model();
  craft(m);
  const std::string msg = refusal(m);
  EXPECT_NE(msg.find("crafted.bin"), std::string::npos) << msg;
  for (const char* p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

}  // namespace

TEST(CheckpointCheck, TheSmallModelIsAcceptedAndSteps) {
  Model m = test::small_model();
  EXPECT_NO_THROW(check_model(m, "small"));
  Model out;
  nlohmann::json d;
  std::string scene;
  parse_checkpoint(checkpoint_bytes(m, {}, ""), "small.bin", out, d, scene);
  EXPECT_EQ(model_hash(out), model_hash(m));
  Engine e(out);
  e.run(3);  // what the checks let through, the engine can step
  EXPECT_EQ(e.model().step, 5);
}

TEST(CheckpointCheck, IndicesPastTheirArraysAreRefused) {
  expect_refused([](Model& m) { m.contacts.j[1] = 3; },
                 {"section contacts", "field j[1] = 3", "3 discs"});
  expect_refused([](Model& m) { m.contacts.i[0] = 4000000000u; }, {"section contacts", "i[0]"});
  expect_refused([](Model& m) { m.contacts.bond[1] = 5; }, {"section contacts", "bond[1] = 5"});
  expect_refused([](Model& m) { m.bonds.j[0] = 7; }, {"section bonds", "j[0] = 7"});
  expect_refused([](Model& m) { m.p.mat[2] = 1; },
                 {"section particles", "mat[2] = 1", "materials"});
  expect_refused([](Model& m) { m.wall_contacts.w[0] = 1; }, {"section run", "wall_contacts.w[0]"});
  expect_refused([](Model& m) { m.wall_contacts.p[0] = 9; }, {"section run", "wall_contacts.p[0]"});
  expect_refused([](Model& m) { m.walls.walls[0].group = 2; }, {"section walls", "walls[0].group"});
  expect_refused([](Model& m) { m.cracks[0].j = 3; }, {"section run", "cracks[0]"});
  expect_refused([](Model& m) { m.contacts.bonded = 3; },
                 {"section contacts", "bond list of 3 pairs"});
  expect_refused([](Model& m) { m.contacts.state[1] = 7; }, {"section contacts", "state[1] = 7"});
}

TEST(CheckpointCheck, ArraysOfUnequalLengthAreRefused) {
  expect_refused([](Model& m) { m.p.vx.pop_back(); },
                 {"section particles", "field vx", "2 entries for 3 discs"});
  expect_refused([](Model& m) { m.p.id.push_back(9); }, {"section particles", "field id"});
  expect_refused([](Model& m) { m.bonds.tn.clear(); }, {"section bonds", "field tn"});
  expect_refused([](Model& m) { m.contacts.fs.pop_back(); }, {"section contacts"});
  expect_refused([](Model& m) { m.contacts.pb_m.clear(); }, {"section contacts", "field pb_m"});
  expect_refused([](Model& m) { m.walls.group_fx.clear(); }, {"section walls", "group_fx"});
  expect_refused([](Model& m) { m.x_ref.pop_back(); }, {"section run", "x_ref"});
}

TEST(CheckpointCheck, ValuesThatNoRunWritesAreRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_refused([&](Model& m) { m.p.vy[1] = nan; },
                 {"section particles", "vy[1]", "not a finite"});
  expect_refused([](Model& m) { m.p.r[0] = -1e-3; }, {"section particles", "r[0]"});
  expect_refused([](Model& m) { m.p.r[0] = 0; }, {"section particles", "r[0]"});
  expect_refused([](Model& m) { m.p.id[2] = m.p.id[0]; }, {"section particles", "id[2]"});
  expect_refused([](Model& m) { m.p.fix[0] = 9; }, {"section particles", "fix[0] = 9"});
  expect_refused([](Model& m) { m.bonds.intact[0] = 2; }, {"section bonds", "intact[0] = 2"});
  expect_refused([&](Model& m) { m.contacts.fn[0] = HUGE_VAL; },
                 {"section contacts", "fn[0] = inf"});
  expect_refused([](Model& m) { m.params.sim.thickness = 0; }, {"section params", "sim.thickness"});
  expect_refused([](Model& m) { m.params.materials[0].density = -5; },
                 {"section params", "density"});
  expect_refused([](Model& m) { m.walls.walls[0].shape = WallShape(7); },
                 {"section walls", "shape"});
  expect_refused([](Model& m) { m.cracks[0].type = CrackType(4); }, {"section run", "type"});
  expect_refused([&](Model& m) { m.time = nan; }, {"section run", "time"});
  expect_refused([](Model& m) { m.step = -3; }, {"section run", "step"});
}

TEST(CheckpointCheck, PairsOutOfOrderOrInconsistentWithTheirBondsAreRefused) {
  expect_refused([](Model& m) { std::swap(m.contacts.i[0], m.contacts.j[0]); },
                 {"section contacts", "lower id"});
  expect_refused(
      [](Model& m) {
        m.contacts.i = {1, 0};  // one unbonded list, out of order
        m.contacts.j = {2, 1};
        m.contacts.bond = {-1, 0};
        m.contacts.bonded = 0;
      },
      {"section contacts", "not sorted"});
  expect_refused([](Model& m) { m.contacts.bond = {-1, 0}; }, {"section contacts", "other discs"});
  expect_refused([](Model& m) { m.contacts.bond[0] = -1; },
                 {"section contacts", "intact bond 0 has no pair"});
}

// A crafted newest checkpoint is refused and the run falls back to the previous one.
TEST(CheckpointCheck, LoadFallsBackFromACraftedCheckpoint) {
  const std::string dir = ::testing::TempDir() + "rockcut_ckcheck_" + std::to_string(getpid());
  std::system(("rm -rf '" + dir + "'").c_str());
  Model good = test::small_model();
  save_checkpoint(dir, good, {{"k", 1}}, "scene = \"box\"\n");
  Model bad = good;
  bad.contacts.j[1] = 99;
  save_checkpoint(dir, bad, {{"k", 2}}, "scene = \"box\"\n");
  Model m;
  nlohmann::json d;
  std::string scene, note;
  ASSERT_TRUE(load_checkpoint(dir, m, d, scene, &note));
  EXPECT_EQ(d["k"], 1);
  EXPECT_NE(note.find("j[1] = 99"), std::string::npos) << note;
  EXPECT_EQ(model_hash(m), model_hash(good));
  // With no good one left, the error names the field of each file.
  std::remove((dir + "/" + kCheckpointPrev).c_str());
  try {
    load_checkpoint(dir, m, d, scene);
    FAIL() << "a crafted checkpoint was loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("j[1] = 99"), std::string::npos) << e.what();
  }
  std::system(("rm -rf '" + dir + "'").c_str());
}
