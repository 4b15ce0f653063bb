// rockcut tests: files the tests read back, and fresh paths to write them to.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace rockcut::fixture {

// The whole file ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A path in the test's temporary folder, unique to this process, with no file there.
inline std::string fresh_path(const std::string& prefix, const std::string& name) {
  std::string p = ::testing::TempDir() + prefix + std::to_string(getpid()) + "_" + name;
  std::remove(p.c_str());
  return p;
}

}  // namespace rockcut::fixture
