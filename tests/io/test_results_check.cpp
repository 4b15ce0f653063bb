// rockcut: results.h5 read back by info and render is checked value by value: a file whose
// shapes are right but whose indices or values are not what the writer writes is refused,
// naming the file and the dataset (issue 21, item 2 for results files).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "io/h5file.hpp"
#include "io/provenance.hpp"
#include "io/results_h5.hpp"
#include "tests/support/h5_fixture.hpp"

using namespace rockcut;

namespace {

std::string fresh(const std::string& name) {
  const std::string d = ::testing::TempDir() + "rockcut_rcheck_" + std::to_string(getpid());
  std::system(("mkdir -p '" + d + "'").c_str());
  return d + "/" + name + ".h5";
}

// A valid file of two frames; craft then changes it in place.
std::string crafted(const std::string& name, const std::function<void(h5::File&)>& craft) {
  h5::silence_hdf5_errors();
  const std::string path = fresh(name);
  Model m = fixture::random_model(3, 12, 6, 2, 3);
  {
    ResultsWriter w(path, provenance(), "scene = \"cut\"\n", 1);
    w.write_static(m);
    w.append_frame(m, std::vector<int32_t>(m.p.size(), 1));
    m.step += 10;
    w.append_frame(m, std::vector<int32_t>(m.p.size(), 2));
    w.close();
  }
  h5::File f = h5::File::open_rw(path);
  craft(f);
  f.close();
  return path;
}

// The error of opening the file and reading every frame; fails when there is none.
std::string refusal(const std::string& path) {
  try {
    ResultsReader r(path);
    for (size_t k = 0; k < r.frames(); ++k) (void)r.frame(k);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was accepted";
  return "";
}

void expect_has(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

template <class T>
void set(h5::File& f, const std::string& ds, size_t k, T v) {
  std::vector<T> all = f.read<T>(ds);
  all.at(k) = v;
  f.write(ds, f.shape(ds), all);
}

}  // namespace

TEST(ResultsCheck, AValidFileIsAccepted) {
  const std::string p = crafted("good", [](h5::File&) {});
  ResultsReader r(p);
  EXPECT_EQ(r.frames(), 2u);
  EXPECT_NO_THROW(r.frame(1));
}

TEST(ResultsCheck, IndicesPastTheDiscsAreRefused) {
  expect_has(refusal(crafted("bondj", [](h5::File& f) { set<uint32_t>(f, "/bonds/j", 2, 12); })),
             {"bondj.h5", "/bonds/i, j[2]", "12 discs"});
  expect_has(refusal(crafted("bondself",
                             [](h5::File& f) {
                               set<uint32_t>(f, "/bonds/j", 0, f.read<uint32_t>("/bonds/i")[0]);
                             })),
             {"/bonds/i, j[0]"});
  expect_has(refusal(crafted("crackj", [](h5::File& f) { set<int64_t>(f, "/cracks/j", 1, 4000); })),
             {"crackj.h5", "/cracks/i, j[1]"});
  expect_has(refusal(crafted("wallgroup",
                             [](h5::File& f) {
                               std::vector<double> v = f.read<double>("/walls/value");
                               v[1] = 7;  // frame 0, wall 0, column group
                               f.write("/walls/value", f.shape("/walls/value"), v);
                             })),
             {"wallgroup.h5", "frame 0", "group"});
}

TEST(ResultsCheck, ValuesThatTheWriterNeverWritesAreRefused) {
  expect_has(
      refusal(crafted("radius",
                      [](h5::File& f) { set<double>(f, "/particles/rock/radius", 3, -1e-3); })),
      {"radius.h5", "/particles/rock/radius[3]"});
  expect_has(refusal(crafted("ids",
                             [](h5::File& f) {
                               set<uint32_t>(f, "/particles/rock/id", 4,
                                             f.read<uint32_t>("/particles/rock/id")[0]);
                             })),
             {"/particles/rock/id[4]", "repeated"});
  expect_has(refusal(crafted("type", [](h5::File& f) { set<int64_t>(f, "/cracks/type", 0, 5); })),
             {"/cracks/type[0]"});
  expect_has(refusal(crafted("model", [](h5::File& f) { set<int32_t>(f, "/bonds/model", 0, 9); })),
             {"/bonds/model"});
  expect_has(
      refusal(crafted("intact", [](h5::File& f) { set<uint8_t>(f, "/bonds/intact", 0, 3); })),
      {"/bonds[0]"});
  expect_has(
      refusal(crafted(
          "steps", [](h5::File& f) { set<int64_t>(f, "/particles/rock/position/step", 1, -5); })),
      {"position/step[1]"});
  expect_has(refusal(crafted("nanpos",
                             [](h5::File& f) {
                               set<double>(f, "/particles/rock/position/value", 2 * 12 + 4, NAN);
                             })),
             {"nanpos.h5", "frame 1", "disc slot 2", "not marked removed"});
  expect_has(refusal(crafted(
                 "frag",
                 [](h5::File& f) { set<int32_t>(f, "/particles/rock/fragment_id/value", 5, -9); })),
             {"frame 0", "fragment_id -9"});
  expect_has(refusal(crafted("wallshape",
                             [](h5::File& f) {
                               std::vector<double> v = f.read<double>("/walls/value");
                               v[0] = 4;
                               f.write("/walls/value", f.shape("/walls/value"), v);
                             })),
             {"frame 0", "shape"});
}

// A removed disc is NaN with kFragmentRemoved: that is written, and read.
TEST(ResultsCheck, ARemovedDiscIsNotAnError) {
  const std::string p = crafted("removed", [](h5::File& f) {
    set<double>(f, "/particles/rock/position/value", 2 * 12 + 2, NAN);
    set<int32_t>(f, "/particles/rock/fragment_id/value", 12 + 1, kFragmentRemoved);
  });
  ResultsReader r(p);
  EXPECT_TRUE(std::isnan(r.frame(1).x[1]));
}
