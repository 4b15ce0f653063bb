// rockcut tests: the main of every test program. Each test process gets a folder of its
// own for the files it writes (TEST_TMPDIR for ::testing::TempDir(), TMPDIR for
// std::filesystem::temp_directory_path() and the rockcut processes a test starts), and the
// folder is removed when every test passed: repeated runs used to leave thousands of
// files in /tmp. A failing run keeps its files and says where, to look at them.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const char* base = std::getenv("TMPDIR");
  std::string dir = std::string(base && *base ? base : "/tmp") + "/rockcut-test-XXXXXX";
  if (!mkdtemp(dir.data())) {
    std::fprintf(stderr, "test main: cannot make a folder %s: %s\n", dir.c_str(),
                 std::strerror(errno));
    return 2;
  }
  setenv("TEST_TMPDIR", (dir + "/").c_str(), 1);
  setenv("TMPDIR", dir.c_str(), 1);
  const int rc = RUN_ALL_TESTS();
  const bool keep = rc != 0 || std::getenv("ROCKCUT_KEEP_TEST_FILES");
  if (keep) {
    std::fprintf(stderr, "test main: the test files are kept in %s\n", dir.c_str());
  } else {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  return rc;
}
