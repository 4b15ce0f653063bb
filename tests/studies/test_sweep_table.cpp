// Tests of the sweep tables: CSV and TOML parsing, names and errors, flattened summaries.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "studies/sweep.hpp"

namespace fs = std::filesystem;
using namespace rockcut;

namespace {

std::string tmpdir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("rockcut_test_sweep_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Box scene small enough for ~0.1 s a row.
std::string box_scene(const std::string& dir) {
  const std::string p = dir + "/box.toml";
  write(p,
        "scene = \"box\"\n[box]\nwidth_mm = 6.0\nheight_mm = 6.0\nsteps = 200\nrelax_steps = 50\n"
        "top_speed_m_s = 0.5\n");
  return p;
}

}  // namespace

TEST(SweepTable, CsvQuotesNamesAndErrors) {
  const std::string dir = tmpdir("csv");
  const std::string scene = box_scene(dir);
  const SweepTable t = parse_sweep_csv(
      "# comment\nscene,seed,output.maps_at_mm\n" + scene + ",3,\"[0.5, 1.0]\"\n" + scene + ",4,\n",
      dir + "/t.csv", "");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].name, "row-000");
  EXPECT_EQ(t.rows[1].name, "row-001");
  ASSERT_EQ(t.rows[0].sets.size(), 2u);
  EXPECT_EQ(t.rows[0].sets[1].second, "[0.5, 1.0]");
  EXPECT_EQ(t.rows[1].sets.size(), 1u);  // the empty cell is not set
  EXPECT_EQ(t.columns, (std::vector<std::string>{"seed", "output.maps_at_mm"}));
  try {
    parse_sweep_csv("seed,box.steps\n1\n", dir + "/t.csv", scene);
    FAIL() << "a short row must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_sweep_csv("seed\n1\n", dir + "/t.csv", ""), std::runtime_error);  // no scene
  EXPECT_THROW(parse_sweep_csv("name,seed\na,1\na,2\n", dir + "/t.csv", scene), std::runtime_error);
  EXPECT_THROW(parse_sweep_csv("name,seed\na/b,1\n", dir + "/t.csv", scene), std::runtime_error);
}

TEST(SweepTable, TomlRows) {
  const std::string dir = tmpdir("toml");
  box_scene(dir);
  const SweepTable t = parse_sweep_toml(
      "scene = \"box.toml\"\n[[row]]\nname = \"a\"\nseed = 2\nbox.steps = 100\n"
      "[[row]]\nseed = 3\nbox = { width_mm = 7.5 }\n",
      dir + "/t.toml", "");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].name, "a");
  EXPECT_EQ(t.rows[1].name, "row-001");
  EXPECT_EQ(t.rows[0].scene, fs::path(dir + "/box.toml").lexically_normal().string());
  // toml++ keeps keys sorted: look the value up by key.
  auto it = std::find_if(t.rows[1].sets.begin(), t.rows[1].sets.end(),
                         [](const auto& kv) { return kv.first == "box.width_mm"; });
  ASSERT_NE(it, t.rows[1].sets.end());
  EXPECT_EQ(it->second, "7.5");
  EXPECT_THROW(parse_sweep_toml("[[row]]\nseed = 1\n", dir + "/t.toml", ""), std::runtime_error);
  EXPECT_THROW(parse_sweep_toml("junk = 1\n[[row]]\nseed = 1\n", dir + "/t.toml", "box.toml"),
               std::runtime_error);
}

TEST(SweepTable, FlattenNumeric) {
  const auto f = flatten_numeric(nlohmann::json::parse(
      R"({"a": 1, "b": {"c": 2.5, "d": true}, "e": [1, 2, 3], "s": "x", "scene": {"k": 1}})"));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].first, "a");
  EXPECT_EQ(f[1].first, "b.c");
  EXPECT_EQ(f[2].second, 1.0);
  EXPECT_EQ(f[3].first, "e.count");
  EXPECT_EQ(f[3].second, 3.0);
}
