// rockcut: a results file opens in Python's h5py (the snippet of docs/user/results-format.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "io/provenance.hpp"
#include "io/results_h5.hpp"
#include "tests/support/h5_fixture.hpp"

#ifndef ROCKCUT_SOURCE_DIR
#error "ROCKCUT_SOURCE_DIR is needed to find tests/io/h5_read_test.py"
#endif

using namespace rockcut;

TEST(ResultsH5Python, H5pyReadsTheFile) {
  // Debian's python3 carries h5py; the pyenv python first on PATH may not.
  if (std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 with h5py not available";
  std::string path = ::testing::TempDir() + "rockcut_py_" + std::to_string(getpid()) + ".h5";
  Model m = fixture::random_model(4, 40, 30, 3, 5);
  {
    ResultsWriter w(path, provenance(), "[rock]\nwidth = 1\n", 42);
    w.write_static(m);
    for (int f = 0; f < 4; ++f) {
      m.step = 10 * (f + 1);
      w.append_frame(m, std::vector<int32_t>(m.p.size(), f));
    }
    w.write_history({"penetration", "Fc"}, {{0, 1, 2}, {3, 4, 5}});
    w.close();
  }
  std::string cmd =
      "/usr/bin/python3 " ROCKCUT_SOURCE_DIR "/tests/io/h5_read_test.py '" + path + "' 40 4";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::remove(path.c_str());
  std::remove(xdmf_path_for(path).c_str());
}
