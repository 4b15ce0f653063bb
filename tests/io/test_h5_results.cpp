// rockcut: results file round trip, validation of damaged and foreign files, XDMF sidecar.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "io/h5file.hpp"
#include "io/provenance.hpp"
#include "io/results_h5.hpp"
#include "tests/support/files.hpp"
#include "tests/support/h5_fixture.hpp"

using namespace rockcut;

namespace {

std::string temp_dir() {
  // One fresh folder per test, so that a file left by another test cannot mask a bug.
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string d =
      ::testing::TempDir() + "rockcut_h5_" + std::to_string(getpid()) + "_" + info->name();
  std::string cmd = "rm -rf '" + d + "' && mkdir -p '" + d + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  return d;
}

bool file_exists(const std::string& p) { return std::ifstream(p).good(); }

using rockcut::fixture::slurp;

const char* kScene = "name = \"unit\"\n[rock]\nwidth = 0.1\n[pick]\nspeed = 1.0\n";

// Writes three frames of a model that moves and breaks bonds between frames.
std::vector<Model> write_run(const std::string& path, int frames = 3) {
  Model m = fixture::random_model(5);
  std::vector<Model> snaps;
  ResultsWriter w(path, provenance(), kScene, 987654321987654321ull);
  w.write_static(m);
  for (int f = 0; f < frames; ++f) {
    m.step = 100 * f;
    m.time = 1e-6 * f;
    for (auto& x : m.p.x) x += 1e-4;
    for (auto& wall : m.walls.walls) wall.ay -= 1e-3;
    m.bonds.break_step[1] = f == 2 ? 150 : -1;
    m.bonds.intact[1] = f == 2 ? 0 : 1;
    std::vector<int32_t> frag(m.p.size());
    for (size_t k = 0; k < frag.size(); ++k) frag[k] = static_cast<int32_t>((k + f) % 4);
    std::vector<CrackEvent> all = m.cracks;
    m.cracks.resize(std::min<size_t>(all.size(), 2 * f + 1));
    w.append_frame(m, frag);
    m.cracks = all;
    snaps.push_back(m);
  }
  w.write_cracks(m.cracks);
  w.write_history({"penetration", "Fc"}, {{0.0, 1e-3, 2e-3}, {0.0, 10.0, 25.5}});
  EXPECT_FALSE(file_exists(path)) << "the results must appear only at close";
  w.close();
  return snaps;
}

}  // namespace

TEST(ResultsH5, RoundTripEveryTable) {
  std::string path = temp_dir() + "/results.h5";
  std::vector<Model> snaps = write_run(path);
  ASSERT_TRUE(file_exists(path));
  ASSERT_FALSE(file_exists(path + ".partial"));
  ResultsReader r(path);
  ASSERT_EQ(r.frames(), 3u);
  ASSERT_EQ(r.discs(), snaps[0].p.size());
  EXPECT_EQ(r.seed(), 987654321987654321ull);
  EXPECT_EQ(r.scene_toml(), kScene);
  EXPECT_EQ(r.creator_attr("name"), "rockcut");
  EXPECT_EQ(r.wall_group_names(), snaps[0].walls.group_names);
  for (size_t k = 0; k < 3; ++k) {
    ResultsFrame f = r.frame(k);
    const Model& m = snaps[k];
    EXPECT_EQ(f.step, m.step);
    EXPECT_EQ(f.time, m.time);
    EXPECT_EQ(f.x, m.p.x);
    EXPECT_EQ(f.y, m.p.y);
    EXPECT_EQ(f.vx, m.p.vx);
    EXPECT_EQ(f.vy, m.p.vy);
    EXPECT_EQ(f.w, m.p.w);
    EXPECT_EQ(f.r, m.p.r);
    EXPECT_EQ(f.id, m.p.id);
    EXPECT_EQ(f.fragment_id[3], static_cast<int32_t>((3 + k) % 4));
    ASSERT_EQ(f.walls.size(), m.walls.walls.size());
    for (size_t q = 0; q < f.walls.size(); ++q) {
      EXPECT_EQ(f.walls[q].shape, m.walls.walls[q].shape);
      EXPECT_EQ(f.walls[q].ay, m.walls.walls[q].ay);
      EXPECT_EQ(f.walls[q].a1, m.walls.walls[q].a1);
      EXPECT_EQ(f.walls[q].group, m.walls.walls[q].group);
    }
    for (const auto& c : f.cracks) EXPECT_LE(c.step, f.step);
    // Bond 1 broke at step 150: intact at frames 0 (step 0) and 1 (step 100), broken at 2.
    EXPECT_EQ(f.bond_intact[1], k < 2 ? 1 : 0);
  }
  BondState b = r.bonds();
  const BondState& mb = snaps.back().bonds;
  EXPECT_EQ(b.i, mb.i);
  EXPECT_EQ(b.j, mb.j);
  EXPECT_EQ(b.tn, mb.tn);
  EXPECT_EQ(b.ts, mb.ts);
  EXPECT_EQ(b.intact, mb.intact);
  EXPECT_EQ(b.break_step, mb.break_step);
  EXPECT_EQ(b.model, mb.model);
  std::vector<CrackEvent> c = r.cracks();
  ASSERT_EQ(c.size(), snaps.back().cracks.size());
  for (size_t k = 0; k < c.size(); ++k) {
    const CrackEvent& e = snaps.back().cracks[k];
    EXPECT_EQ(c[k].step, e.step);
    EXPECT_EQ(c[k].x, e.x);
    EXPECT_EQ(c[k].angle, e.angle);
    EXPECT_EQ(c[k].type, e.type);
    EXPECT_EQ(c[k].j, e.j);
    EXPECT_EQ(c[k].energy, e.energy);
    EXPECT_EQ(c[k].penetration, e.penetration);
  }
  EXPECT_EQ(r.history_names(), (std::vector<std::string>{"Fc", "penetration"}));
  EXPECT_EQ(r.history("Fc"), (std::vector<double>{0.0, 10.0, 25.5}));
}

TEST(ResultsH5, TempFileIsValidAfterEachAppend) {
  std::string path = temp_dir() + "/live.h5";
  Model m = fixture::random_model(9, 20, 10, 2, 3);
  ResultsWriter w(path, provenance(), kScene, 1);
  w.write_static(m);
  std::string tmp = path + ".partial";
  for (int f = 0; f < 3; ++f) {
    m.step = f;
    w.append_frame(m, {});
    ResultsReader r(tmp);  // readable while the writer still holds it open
    EXPECT_EQ(r.frames(), static_cast<size_t>(f + 1));
    EXPECT_EQ(r.frame(f).fragment_id[0], kFragmentUnknown);
  }
}

// A run that fails (a full disk on its checkpoint) keeps its results.h5.partial, as a killed
// run does, so that --resume keeps the frames before the checkpoint; the final name never
// appears.
TEST(ResultsH5, WriterDestroyedWithoutCloseKeepsThePartialForResume) {
  std::string path = temp_dir() + "/abandoned.h5";
  Model m = fixture::random_model(2, 5, 2, 1, 1);
  {
    ResultsWriter w(path, provenance(), kScene, 1);
    w.write_static(m);
    w.append_frame(m, {});
  }
  EXPECT_FALSE(file_exists(path));
  ASSERT_TRUE(file_exists(path + ".partial"));
  EXPECT_EQ(ResultsReader(path + ".partial").frames(), 1u);
}

TEST(ResultsH5, RemovedDiscsKeepTheirSlot) {
  std::string path = temp_dir() + "/removed.h5";
  Model m = fixture::random_model(3, 10, 4, 1, 1);
  ResultsWriter w(path, provenance(), kScene, 1);
  w.write_static(m);
  std::vector<char> keep(10, 1);
  keep[4] = 0;
  m.p.compact(keep);
  w.append_frame(m, std::vector<int32_t>(m.p.size(), 7));
  w.close();
  ResultsFrame f = ResultsReader(path).frame(0);
  EXPECT_TRUE(std::isnan(f.x[4]));
  EXPECT_EQ(f.fragment_id[4], kFragmentRemoved);
  EXPECT_EQ(f.fragment_id[5], 7);
  EXPECT_EQ(f.x[5], m.p.x[4]);
}

TEST(ResultsH5, TruncatedFileIsRejected) {
  std::string dir = temp_dir();
  write_run(dir + "/full.h5");
  std::string bytes = slurp(dir + "/full.h5");
  std::ofstream(dir + "/half.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    ResultsReader r(dir + "/half.h5");
    FAIL() << "a truncated file was accepted";
  } catch (const std::runtime_error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("half.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  }
}

TEST(ResultsH5, ForeignFilesAreRejected) {
  std::string dir = temp_dir();
  {
    h5::File f = h5::File::create(dir + "/foreign.h5");
    f.write<double>("/data/values", {3}, {1, 2, 3});
  }
  EXPECT_THROW(
      {
        try {
          ResultsReader r(dir + "/foreign.h5");
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("not an H5MD file written by rockcut"),
                    std::string::npos);
          throw;
        }
      },
      std::runtime_error);
  {
    h5::File f = h5::File::create(dir + "/other_h5md.h5");
    f.ensure_group("/h5md/creator");
    f.set_attr("/h5md/creator", "name", std::string("halmd"));
  }
  try {
    ResultsReader r(dir + "/other_h5md.h5");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'halmd'"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/text.h5") << "hello, I am not HDF5\n";
  try {
    ResultsReader r(dir + "/text.h5");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ResultsReader(dir + "/missing.h5"), std::runtime_error);
}

TEST(ResultsH5, XdmfNamesDatasetsThatExist) {
  std::string dir = temp_dir();
  write_run(dir + "/results.h5");
  std::string x = slurp(dir + "/results.xdmf");
  ASSERT_FALSE(x.empty());
  EXPECT_NE(x.find("GeometryType=\"XY\""), std::string::npos);
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\""), std::string::npos);
  std::regex ref("results\\.h5:(/[A-Za-z0-9_/]+)");
  std::set<std::string> paths;
  for (auto it = std::sregex_iterator(x.begin(), x.end(), ref); it != std::sregex_iterator(); ++it)
    paths.insert((*it)[1]);
  ASSERT_GE(paths.size(), 4u);
  h5::File f = h5::File::open_read(dir + "/results.h5");
  for (const auto& p : paths) EXPECT_TRUE(f.is_dataset(p)) << p;
  // One grid per frame, with its time.
  size_t grids = 0;
  for (size_t at = x.find("<Time Value="); at != std::string::npos;
       at = x.find("<Time Value=", at + 1))
    ++grids;
  EXPECT_EQ(grids, 3u);
  // Each XML element that opens also closes (a tiny well-formedness check).
  auto count = [&](const std::string& s) {
    size_t n = 0;
    for (size_t at = x.find(s); at != std::string::npos; at = x.find(s, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<DataItem"), count("</DataItem>"));
  EXPECT_EQ(count("<Grid"), count("</Grid>"));
  EXPECT_EQ(count("<Attribute "), count("</Attribute>"));
}

TEST(ResultsH5, DescribeSummarisesTheFile) {
  std::string path = temp_dir() + "/desc.h5";
  write_run(path);
  std::string d = describe(path);
  EXPECT_NE(d.find("discs    50"), std::string::npos) << d;
  EXPECT_NE(d.find("frames   3 (steps 0 .. 200"), std::string::npos) << d;
  EXPECT_NE(d.find("bonds    80"), std::string::npos) << d;
  EXPECT_NE(d.find("cracks   7 (4 tensile, 3 shear)"), std::string::npos) << d;
  EXPECT_NE(d.find("history  3 rows: Fc penetration"), std::string::npos) << d;
  EXPECT_NE(d.find("name \"unit\""), std::string::npos) << d;
}

TEST(ResultsH5, TenMidSizeFramesAppend) {
  // 10 frames of 50k discs, each flushed; its speed is bench/bench_io's.
  std::string path = temp_dir() + "/mid.h5";
  Model m = fixture::random_model(8, 50000, 100000, 10, 10);
  ResultsWriter w(path, provenance(), kScene, 1);
  w.write_static(m);
  std::vector<int32_t> frag(m.p.size(), 1);
  for (int f = 0; f < 10; ++f) {
    m.step = f;
    m.p.x[49999] = f;
    w.append_frame(m, frag);
  }
  w.close();
  const ResultsReader r(path);
  ASSERT_EQ(r.frames(), 10u);
  const ResultsFrame last = r.frame(9);
  ASSERT_EQ(last.x.size(), 50000u);
  EXPECT_EQ(last.x[49999], 9.0);
  EXPECT_EQ(last.x[0], m.p.x[0]);
}

// results.xdmf draws the cracks and walls too: per frame, the cracks logged by then as line
// cells (their two ends, R_A + R_B apart along the crack angle, with their type), and the
// walls as line cells at that frame's positions.
TEST(ResultsH5, XdmfHasCrackAndWallLineCells) {
  std::string path = temp_dir() + "/results.h5";
  const std::vector<Model> snaps = write_run(path);
  const Model& m = snaps.back();
  h5::File f = h5::File::open_read(path);
  const std::vector<double> nodes = f.read<double>("/lines/cracks/nodes");
  const std::vector<int64_t> conn = f.read<int64_t>("/lines/cracks/connectivity");
  ASSERT_EQ(nodes.size(), 4 * m.cracks.size());
  ASSERT_EQ(conn.size(), 2 * m.cracks.size());
  for (size_t k = 0; k < m.cracks.size(); ++k) {
    const CrackEvent& c = m.cracks[k];
    EXPECT_EQ(conn[2 * k], int64_t(2 * k));
    EXPECT_EQ(conn[2 * k + 1], int64_t(2 * k + 1));
    const double ax = nodes[4 * k], ay = nodes[4 * k + 1], bx = nodes[4 * k + 2],
                 by = nodes[4 * k + 3];
    EXPECT_NEAR(std::hypot(bx - ax, by - ay), std::fabs(c.length), 1e-12);
    EXPECT_NEAR(0.5 * (ax + bx), c.x, 1e-12);
    EXPECT_NEAR(0.5 * (ay + by), c.y, 1e-12);
    // Along the crack angle (either way round: the fixture's lengths may be negative).
    EXPECT_NEAR((bx - ax) * std::sin(c.angle) - (by - ay) * std::cos(c.angle), 0.0, 1e-12);
  }
  // One outline row per frame, walls moved with the frame.
  const h5::Dims outline = f.shape("/lines/walls/nodes");
  ASSERT_EQ(outline.at(0), 3u);
  const std::vector<double> last = f.read_frame<double>("/lines/walls/nodes", 2);
  EXPECT_DOUBLE_EQ(last[1], m.walls.walls[0].ay);
  const std::string x = slurp(xdmf_path_for(path));
  // Frame k (step 100 k) holds the cracks logged by then: those of step <= 100 k.
  for (int k = 0; k < 3; ++k) {
    const std::string frame = "<Grid Name=\"frame" + std::to_string(k) + "\"";
    const size_t at = x.find(frame), next = x.find("<Grid Name=\"frame", at + 1);
    ASSERT_NE(at, std::string::npos);
    const std::string body =
        x.substr(at, next == std::string::npos ? std::string::npos : next - at);
    size_t logged = 0;
    for (const CrackEvent& c : m.cracks) logged += c.step <= 100 * k;
    const std::string cells = "NumberOfElements=\"" + std::to_string(logged) + "\"";
    EXPECT_NE(body.find("<Grid Name=\"cracks\""), std::string::npos) << k;
    EXPECT_NE(body.find(cells), std::string::npos) << k << " " << cells;
    EXPECT_NE(body.find("crack_type"), std::string::npos);
    EXPECT_NE(body.find("<Grid Name=\"walls\""), std::string::npos);
    EXPECT_NE(body.find("/lines/walls/nodes"), std::string::npos);
  }
}
