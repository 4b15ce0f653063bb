// rockcut: a results file continued after --resume keeps the frames before the checkpoint.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "io/provenance.hpp"
#include "io/results_h5.hpp"
#include "tests/support/h5_fixture.hpp"

using namespace rockcut;

namespace {

const char* kScene = "name = \"resume\"\n";

std::string fresh_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string d =
      ::testing::TempDir() + "rockcut_resume_" + std::to_string(getpid()) + "_" + info->name();
  EXPECT_EQ(std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str()), 0);
  return d;
}

bool exists(const std::string& p) { return std::ifstream(p).good(); }

// Model at step s: discs moved by s, cracks of the log up to step s.
Model at_step(const Model& base, int64_t s) {
  Model m = base;
  m.step = s;
  m.time = 1e-6 * double(s);
  for (auto& x : m.p.x) x += 1e-6 * double(s);
  m.cracks.clear();
  for (const CrackEvent& c : base.cracks)
    if (c.step <= s) m.cracks.push_back(c);
  return m;
}

Model base_model() {
  Model m = fixture::random_model(11, 30, 20, 2, 7);  // cracks at steps 0, 100, ..., 600
  return m;
}

// Writes frames at the given steps, like a run, then closes or (kill) exits at once.
void write_frames(const std::string& path, const std::vector<int64_t>& steps, bool kill) {
  const Model base = base_model();
  if (kill) {
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      auto* w = new ResultsWriter(path, provenance(), kScene, 5);
      w->write_static(at_step(base, 0));
      for (int64_t s : steps) w->append_frame(at_step(base, s), {});
      _exit(0);  // no destructor, no close: the temp stays, as after SIGKILL
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    return;
  }
  ResultsWriter w(path, provenance(), kScene, 5);
  w.write_static(at_step(base, 0));
  for (int64_t s : steps) w.append_frame(at_step(base, s), {});
  w.write_history({"a", "b"}, {{1, 2}, {3, 4}});
  w.close();
}

void continue_and_check(const std::string& path, int64_t ck_step, size_t kept) {
  const Model base = base_model();
  std::string note;
  auto w = ResultsWriter::resume(path, provenance(), kScene, 5, at_step(base, ck_step), &note);
  EXPECT_EQ(note, "");
  EXPECT_EQ(w->frames(), int64_t(kept));
  for (int64_t s : {400, 500, 600}) w->append_frame(at_step(base, s), {});
  w->write_history({"b", "a"}, {{3, 4, 5}, {1, 2, 6}});
  w->close();
  EXPECT_FALSE(exists(path + ".partial"));
  const ResultsReader r(path);
  std::vector<int64_t> want{0, 100, 200, 300};
  want.resize(kept);
  want.insert(want.end(), {400, 500, 600});
  ASSERT_EQ(r.steps(), want);
  // Every frame holds its own step's positions, before and after the resume.
  for (size_t k = 0; k < r.frames(); ++k)
    EXPECT_DOUBLE_EQ(r.frame(k).x[0], at_step(base, r.steps()[k]).p.x[0]) << "frame " << k;
  // The crack log is whole, with no duplicates from the killed run.
  ASSERT_EQ(r.cracks().size(), base.cracks.size());
  for (size_t k = 0; k < base.cracks.size(); ++k)
    EXPECT_EQ(r.cracks()[k].step, base.cracks[k].step);
  EXPECT_EQ(r.history("a"), (std::vector<double>{1, 2, 6}));
}

}  // namespace

TEST(ResultsResume, KilledRunKeepsFramesUpToTheCheckpoint) {
  const std::string path = fresh_dir() + "/results.h5";
  // The killed run got to step 300; its checkpoint is at step 250.
  write_frames(path, {0, 100, 200, 300}, true);
  ASSERT_TRUE(exists(path + ".partial"));
  ASSERT_FALSE(exists(path));
  continue_and_check(path, 250, 3);
}

TEST(ResultsResume, StoppedRunsClosedFileIsContinued) {
  const std::string path = fresh_dir() + "/results.h5";
  // A run stopped by SIGTERM at step 300 closed its file and checkpointed at step 300.
  write_frames(path, {0, 100, 200, 300}, false);
  ASSERT_TRUE(exists(path));
  continue_and_check(path, 300, 4);
}

TEST(ResultsResume, WithoutAFileStartsAnewAndSaysSo) {
  const std::string path = fresh_dir() + "/results.h5";
  std::string note;
  auto w = ResultsWriter::resume(path, provenance(), kScene, 5, at_step(base_model(), 300), &note);
  EXPECT_NE(note.find("started anew"), std::string::npos) << note;
  w->append_frame(at_step(base_model(), 400), {});
  w->close();
  EXPECT_EQ(ResultsReader(path).frames(), 1u);
}

TEST(ResultsResume, AnotherSceneIsNotContinued) {
  const std::string path = fresh_dir() + "/results.h5";
  write_frames(path, {0, 100}, true);
  std::string note;
  auto w = ResultsWriter::resume(path, provenance(), "name = \"other\"\n", 5,
                                 at_step(base_model(), 100), &note);
  EXPECT_NE(note.find("another scene"), std::string::npos) << note;
  EXPECT_EQ(w->frames(), 0);
}

TEST(ResultsResume, DamagedPartialIsReplaced) {
  const std::string path = fresh_dir() + "/results.h5";
  std::ofstream(path + ".partial") << "not an HDF5 file";
  std::string note;
  auto w = ResultsWriter::resume(path, provenance(), kScene, 5, at_step(base_model(), 100), &note);
  EXPECT_NE(note.find(path + ".partial"), std::string::npos) << note;
  w->close();
  EXPECT_EQ(ResultsReader(path).frames(), 0u);
}
