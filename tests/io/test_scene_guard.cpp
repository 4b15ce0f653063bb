// rockcut: the scene guard follows TOML 1.0 (issue 21, item 6): it accepts a UTF-8 BOM,
// non-ASCII text in strings and comments, and quotes or apostrophes beside brackets in
// strings, while it still caps the size and the nesting; --set lists are parsed strictly;
// a scene path that is not a regular file is refused before anything is read. Also the
// scene as stored (Config::to_toml) loads back the same for any string (item 12: a NUL
// in the title).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "drivers/scene.hpp"
#include "io/config.hpp"

using namespace rockcut;

namespace {

struct Registered {
  Registered() { register_builtin_scenes(); }
};
const Registered registered;

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_config_text(text, "s.toml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

std::string file_error(const std::string& path) {
  try {
    load_config(path, {});
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for " << path;
  return "";
}

void expect_has(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

std::string title_of(const std::string& text) {
  return load_config_text(text, "s.toml", {}).str("title");
}

}  // namespace

TEST(SceneGuard, ValidTomlThatTheOldGuardRefusedLoads) {
  EXPECT_EQ(title_of("\xEF\xBB\xBFscene = \"cut\"\ntitle = \"bom\"\n"), "bom");
  EXPECT_EQ(
      title_of("scene = \"cut\"\ntitle = \"Granit, f\xC3\xA9ldspath \xE2\x80\x93 \xE5\xB2\xA9\"\n"),
      "Granit, f\xC3\xA9ldspath \xE2\x80\x93 \xE5\xB2\xA9");
  EXPECT_EQ(title_of("scene = \"cut\"\n# d\xC3\xA9j\xC3\xA0 vu, it's [here]\ntitle = \"x\"\n"),
            "x");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"the rock's [hard] {core}\"\n"
                     "[pick]\ncorner_radius_mm = 1.0\n"),
            "the rock's [hard] {core}");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = 'say \"[[[[[[[[[[\"'\n"), "say \"[[[[[[[[[[\"");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"\"\"a \"quoted\" [x]\nline\"\"\"\n"),
            "a \"quoted\" [x]\nline");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = '''it's\n[[[[[[[[[['''\n"), "it's\n[[[[[[[[[[");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"esc \\\" ' [\"\n"), "esc \" ' [");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"\"\"two quotes at the end\"\"\"\"\"\n"),
            "two quotes at the end\"\"");
}

TEST(SceneGuard, SizeNestingAndBytesAreStillCapped) {
  expect_has(error_of("scene = \"cut\"\nx = [[[[[[[[[[1]]]]]]]]]]\n"),
             {"s.toml", "line 2", "nested deeper than 8"});
  expect_has(error_of("scene = \"cut\"\nx = {a={b={c={d={e={f={g={h={i=1}}}}}}}}}\n"), {"nested"});
  expect_has(error_of("scene = \"cut\"\ntitle = caf\xC3\xA9\n"), {"s.toml", "line 2", "non-ASCII"});
  expect_has(error_of("scene = \"cut\"\ntitle = \"\xC3\x28\"\n"), {"s.toml", "not valid UTF-8"});
  expect_has(error_of("scene = \"cut\"\ntitle = \"\xED\xA0\x80\"\n"),
             {"not valid UTF-8"});  // a surrogate
  expect_has(error_of("scene = \"cut\"\ntitle = \"a\x01\"\n"), {"control character"});
  expect_has(error_of(std::string(2u << 20, '#')), {"1 MiB"});
}

// toml++ 3.3.0 reaches __builtin_unreachable when it asks whether most non-ASCII
// characters are whitespace (io/toml_guard.cpp): the guard refuses them where it would ask.
// The first is the fuzz test's finding (tests/fuzz/regressions/material/).
TEST(SceneGuard, NonAsciiWhereTomlppAsksForWhitespaceIsRefused) {
  // A quote inside a bare value opens no string: the text after it is outside one.
  expect_has(error_of("scene = \"cut\"\nx = 50(cp'''''\xEF\xBB\xBD = 1\n"),
             {"s.toml", "line 2", "non-ASCII"});
  expect_has(error_of("scene = \"cut\"\nx = 1'\xC3\xA9'\n"), {"line 2", "non-ASCII"});
  expect_has(error_of("scene = \"cut\"\ntitle = 'x' '\xC3\xA9'\n"), {"line 2", "non-ASCII"});
  // After a line-ending backslash of a multi-line basic string (valid TOML).
  expect_has(error_of("scene = \"cut\"\ntitle = \"\"\"a \\\n  \xC3\xA9\"\"\"\n"),
             {"line 3", "line-ending backslash"});
  expect_has(error_of("scene = \"cut\"\ntitle = \"\"\"a\\ \xC3\xA9\"\"\"\n"),
             {"line 2", "line-ending backslash"});
  // An escaped non-ASCII character in a multi-line basic string, a key's or a value's (the
  // fuzz test's finding, tests/fuzz/regressions/config/).
  expect_has(error_of("scene = \"cut\"\n\"\"\"a\\\xEF\xBB\xBD\"\"\" = 1\n"),
             {"line 2", "backslash before non-ASCII"});
  expect_has(error_of("scene = \"cut\"\ntitle = \"\"\"a\\\xC3\xA9\"\"\"\n"),
             {"line 2", "backslash before non-ASCII"});
  // A bare value runs to a value terminator, quotes and brackets in it included (the
  // fuzz test's findings in a material file, tests/fuzz/regressions/material/).
  expect_has(error_of("scene = \"cut\"\nx = 40.'\xEF\xBB\xAF'\n"), {"line 2", "non-ASCII"});
  expect_has(error_of("scene = \"cut\"\nx = 1['\xC3\xA9'\n"), {"line 2", "non-ASCII"});
  expect_has(error_of("scene = \"cut\"\nx = 1='\xC3\xA9'\n"), {"line 2", "non-ASCII"});
  expect_has(error_of("scene = \"cut\"\nx = [1, 2.'\xC3\xA9']\n"), {"line 2", "non-ASCII"});
  // Strings still open wherever TOML puts them, and hold any text.
  EXPECT_EQ(title_of("scene = \"cut\"\n\"title\" = \"\xC3\xA9\"\n"), "\xC3\xA9");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"\"\"a \\\n  b\xC3\xA9\"\"\"\n"), "a b\xC3\xA9");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"x\"\n[pick]\n\"corner_radius_mm\" = 1.0\n"), "x");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"x\"\npick.\"corner_radius_mm\" = 1.0\n"), "x");
  EXPECT_EQ(title_of("scene = \"cut\"\ntitle = \"x\"\n[\"pick\"]\ncorner_radius_mm = 1.0\n"), "x");
  EXPECT_EQ(
      title_of("scene = \"cut\"\npick = { \"corner_radius_mm\" = 1.0 }\ntitle = '\xC3\xA9'\n"),
      "\xC3\xA9");
  EXPECT_EQ(
      title_of("scene = \"cut\"\ntitle = \"x\"\n[output]\nmaps_at_mm = [\n  1.0, # \xC3\xA9\n]\n"),
      "x");
}

TEST(SceneGuard, MalformedSetListsAreRefused) {
  const std::string base = "scene = \"cut\"\n";
  for (const char* bad :
       {"output.maps_at_mm=0.5 1.0 1.5", "output.maps_at_mm=[0.5, 1.0]]",
        "output.maps_at_mm=[[0.5]]", "output.maps_at_mm=[0.5,,1.0]", "output.maps_at_mm=0.5]",
        "output.maps_at_mm=[0.5", "output.maps_at_mm=,", "sim.gravity_m_s2=[0 -9.81]"})
    expect_has(error_of(base, {bad}), {"--set", "list of numbers"});
  const Config c = load_config_text(base, "s.toml", {"output.maps_at_mm=[0.5, 1.0,]"});
  EXPECT_EQ(c.list("output.maps_at_mm"), (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(
      load_config_text(base, "s.toml", {"output.maps_at_mm=0.25,0.5"}).list("output.maps_at_mm"),
      (std::vector<double>{0.25, 0.5}));
  EXPECT_TRUE(
      load_config_text(base, "s.toml", {"output.maps_at_mm=[]"}).list("output.maps_at_mm").empty());
  expect_has(error_of(base, {"title=\xFF"}), {"--set", "UTF-8"});
}

TEST(SceneGuard, ScenePathsThatAreNotRegularFilesAreRefused) {
  expect_has(file_error("/tmp"), {"'/tmp'", "scene file", "is a directory"});
  expect_has(file_error("/dev/null"), {"'/dev/null'", "character device"});
  // /dev/zero would read 4 GB before the old size check; now it is refused at once.
  const auto t0 = std::chrono::steady_clock::now();
  expect_has(file_error("/dev/zero"), {"character device"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  // /proc/self/mem is a "regular file" of size 0 that cannot be read from its start.
  expect_has(file_error("/proc/self/mem"), {"/proc/self/mem", "read error"});
  const std::string fifo = ::testing::TempDir() + "rockcut_guard_fifo_" + std::to_string(getpid());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_has(file_error(fifo), {"pipe"});  // refused without waiting for a writer
  std::remove(fifo.c_str());
  expect_has(file_error("/nonexistent/scene.toml"), {"/nonexistent/scene.toml", "No such file"});
}

TEST(SceneGuard, AnyStringIsStoredSoThatItLoadsBackTheSame) {
  // TOML escapes: a NUL, a newline, a quote, a backslash, a tab, DEL, non-ASCII.
  const std::string text =
      "scene = \"cut\"\ntitle = \"a\\u0000b \\n \\\" \\\\ \\t \\u007f \xC3\xA9\"\n";
  const Config c = load_config_text(text, "s.toml", {});
  ASSERT_EQ(c.str("title"), std::string("a\0b \n \" \\ \t \x7f \xC3\xA9", 16));
  const std::string stored = c.to_toml();
  EXPECT_EQ(stored.find('\0'), std::string::npos);  // HDF5 string attributes end at a NUL
  const Config again = load_config_text(stored, "again.toml", {});
  EXPECT_EQ(again.str("title"), c.str("title"));
  EXPECT_EQ(again.to_toml(), stored);
}
