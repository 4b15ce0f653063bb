// rockcut: scene files: the good path, and malformed scenes refused with a ConfigError
// that names the file, the key and the value. Also: docs/user/scene-keys.md and the parser agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "drivers/scene.hpp"
#include "io/config.hpp"
#include "setup/material_io.hpp"
#include "tests/support/files.hpp"

using namespace rockcut;

namespace {

struct Registered {
  Registered() { register_builtin_scenes(); }
};
const Registered registered;

// The ConfigError's message; fails the test when none is thrown.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {},
                     const std::string& name = "bad.toml") {
  try {
    load_config_text(text, name, sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

void expect_names(const std::string& msg, std::initializer_list<const char*> parts) {
  for (const char* p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

// A value written as in a scene file, from a schema default.
std::string toml_value(KeyType t, const std::string& def) {
  return t == KeyType::kString ? "\"" + def + "\"" : def;
}

using rockcut::fixture::slurp;

}  // namespace

TEST(Config, GoodSceneAndOverrides) {
  const Config c =
      load_config_text("scene = \"cut\"\nseed = 7\n[pick]\ncorner_radius_mm = 1.5\n", "good.toml",
                       {"cut.stop_penetration_mm=0.25", "output.maps_at_mm=[0.1, 0.2]"});
  EXPECT_EQ(c.scene, "cut");
  EXPECT_EQ(c.integer("seed"), 7);
  EXPECT_DOUBLE_EQ(c.num("pick.corner_radius_mm"), 1.5);
  EXPECT_DOUBLE_EQ(c.num("cut.stop_penetration_mm"), 0.25);
  EXPECT_EQ(c.list("output.maps_at_mm"), (std::vector<double>{0.1, 0.2}));
  EXPECT_DOUBLE_EQ(c.num("pick.cone_angle_deg"), 75.0);  // default filled
  // The resolved scene re-loads to the same values.
  const Config again = load_config_text(c.to_toml(), "again.toml", {});
  EXPECT_EQ(again.to_toml(), c.to_toml());
}

TEST(Config, NegativeZeroWritesAFloatThatReadsBackTheSame) {
  // CI's fuzzer: "movie_every_mm =-0.0" wrote "-0", which re-read as the integer 0.
  const Config c = load_config_text(
      "scene = \"cut\"\n[output]\nmovie_every_mm = -0.0\nmaps_at_mm = [-0.0, 1.0]\n", "z.toml", {});
  const std::string once = c.to_toml();
  EXPECT_NE(once.find("output.movie_every_mm = -0.0\n"), std::string::npos) << once;
  EXPECT_NE(once.find("output.maps_at_mm = [-0.0, 1]\n"), std::string::npos) << once;
  EXPECT_EQ(load_config_text(once, "again.toml", {}).to_toml(), once);
}

TEST(Config, UnknownKeyNamesFileKeyAndValue) {
  expect_names(error_of("scene = \"cut\"\n[pick]\ncorner_radios_mm = 2.0\n"),
               {"bad.toml", "pick.corner_radios_mm", "2", "unknown key"});
  expect_names(error_of("scene = \"cut\"\n", {"pick.nope=3"}), {"--set", "pick.nope", "3"});
}

TEST(Config, UnknownListOrTableKeyIsWrittenOutInTheMessage) {
  // Written by node_text itself, not toml++'s formatter, which misbehaves on |x| < 1 in arrays
  // (tests/fuzz/regressions/config/array-of-tables-small-float.toml).
  expect_names(error_of("scene = \"cut\"\n[[b]]\nep = -0.5\nmm = -5.0\n"),
               {"bad.toml", "'b'", "[{ ep = -0.5, mm = -5.0 }]", "unknown key"});
  expect_names(error_of("scene = \"cut\"\nxs = [0.25, [1, 2], {}]\n"),
               {"'xs'", "[0.25, [1, 2], {}]"});
}

TEST(Config, WrongTypeNamesFileKeyAndValue) {
  expect_names(error_of("scene = \"cut\"\n[pick]\ncorner_radius_mm = \"two\"\n"),
               {"bad.toml", "pick.corner_radius_mm", "two"});
  expect_names(error_of("scene = \"cut\"\nseed = 1.5\n"), {"bad.toml", "seed", "1.5"});
  expect_names(error_of("scene = \"cut\"\n[output]\nresults_h5 = 1\n"),
               {"bad.toml", "output.results_h5", "1"});
  expect_names(error_of("scene = 3\n"), {"bad.toml", "scene"});
}

TEST(Config, NegativeRadiusAndOutOfRange) {
  expect_names(error_of("scene = \"cut\"\n[pick]\ncorner_radius_mm = -1.0\n"),
               {"bad.toml", "pick.corner_radius_mm", "-1"});
  expect_names(error_of("scene = \"box\"\n[box]\nrmin_mm = -0.2\n"),
               {"bad.toml", "box.rmin_mm", "-0.2"});
  expect_names(error_of("scene = \"cut\"\n[pick]\nattack_angle_deg = 95\n"),
               {"bad.toml", "pick.attack_angle_deg", "95"});
  expect_names(error_of("scene = \"cut\"\n[output]\nmaps_at_mm = [0.5, -1.0]\n"),
               {"bad.toml", "output.maps_at_mm", "-1"});
  expect_names(error_of("scene = \"cut\"\n[sim]\ndamping = \"sticky\"\n"),
               {"bad.toml", "sim.damping", "sticky"});
  expect_names(error_of("scene = \"nosuch\"\n"), {"bad.toml", "scene", "nosuch"});
}

TEST(Config, NonNumberSetIsRefused) {
  expect_names(error_of("scene = \"cut\"\n", {"pick.corner_radius_mm=abc"}),
               {"--set", "pick.corner_radius_mm", "abc"});
  expect_names(error_of("scene = \"cut\"\n", {"pick.corner_radius_mm=1e999"}),
               {"--set", "pick.corner_radius_mm", "1e999"});
  expect_names(error_of("scene = \"cut\"\n", {"pick.corner_radius_mm=nan"}),
               {"pick.corner_radius_mm", "nan"});
  expect_names(error_of("scene = \"cut\"\n", {"seed"}), {"--set", "seed", "key=value"});
}

TEST(Config, ControlBytesAndDeepNestingAreRefused) {
  expect_names(error_of(std::string("scene = \"cut\"\nseed = 1\x01\n")),
               {"bad.toml", "control character"});
  expect_names(error_of(std::string("scene = \"cut\"\n\0seed = 1\n", 22)),
               {"bad.toml", "control character"});
  expect_names(error_of("scene = \"cut\"\nx = [[[[[[[[[[1]]]]]]]]]]\n"), {"bad.toml", "nested"});
  // Non-ASCII text is TOML only inside strings and comments (tests/io/test_scene_guard.cpp).
  expect_names(error_of("scene = \"cut\"\ntitle = caf\xc3\xa9\n"), {"bad.toml", "non-ASCII"});
  expect_names(error_of("scene = \"cut\"\n[pick\n"),
               {"bad.toml"});  // parser's own error, with line
  expect_names(error_of(std::string(2u << 20, '#')), {"bad.toml", "1 MiB"});
}

TEST(Config, MissingFileIsNamed) {
  try {
    load_config("/nonexistent/scene.toml", {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml"), std::string::npos);
  }
}

// A scene using every key of its type (at its default) parses and holds each key.
TEST(Config, EverySchemaKeyOfEverySceneTypeParses) {
  for (const std::string& type : scene_types()) {
    std::ostringstream t;
    t << "scene = \"" << type << "\"\n";
    size_t keys = 1;
    const std::vector<std::string>& unused = unused_common_keys(type);
    for (const Schema* s : {&common_schema(), &schema_for(type, "test")})
      for (const KeySpec& ks : *s) {
        if (ks.key == "scene") continue;
        if (std::find(unused.begin(), unused.end(), ks.key) != unused.end()) continue;
        t << ks.key << " = " << toml_value(ks.type, ks.def) << "\n";
        ++keys;
      }
    Config c;
    ASSERT_NO_THROW(c = load_config_text(t.str(), type + ".toml", {})) << t.str();
    EXPECT_EQ(c.given.size(), keys) << type;  // scene itself is given too
    // And an undocumented key beside them is refused.
    expect_names(error_of(t.str() + "undocumented_key_xyz = 1\n", {}, type + ".toml"),
                 {"undocumented_key_xyz", "unknown key"});
  }
}

// docs/user/scene-keys.md lists every key of every type, and only keys the parser accepts.
TEST(Config, SceneKeysDocumentMatchesTheParser) {
  const std::string doc = slurp(std::string(ROCKCUT_TEST_DATA) + "/../../docs/user/scene-keys.md");
  ASSERT_FALSE(doc.empty()) << "docs/user/scene-keys.md missing";
  struct DocKey {
    std::string key, type, def;
  };
  std::map<std::string, std::vector<DocKey>> keys;  // section ("" for common) -> its rows
  std::string section;
  std::istringstream in(doc);
  std::string line;
  const std::regex sec("^## scene = \"([a-z_]+)\""),
      row("^\\| `([A-Za-z0-9_.]+)` \\| ([a-z ]+) \\|[^|]*\\| `([^`]*)` \\|");
  std::smatch m;
  while (std::getline(in, line)) {
    if (line.rfind("## Keys of every scene", 0) == 0)
      section = "";
    else if (std::regex_search(line, m, sec))
      section = m[1];
    else if (std::regex_search(line, m, row))
      keys[section].push_back({m[1], m[2], m[3]});
  }
  ASSERT_FALSE(keys[""].empty()) << "no common keys found in docs/user/scene-keys.md";
  std::vector<std::string> types = scene_types();
  for (const std::string& type : types) {
    ASSERT_TRUE(keys.count(type)) << "docs/user/scene-keys.md has no section for scene type "
                                  << type;
    // A scene holding every documented key, at its documented default, parses.
    std::vector<std::string> documented;
    std::string text = "scene = \"" + type + "\"\n";
    const std::vector<std::string>& unused = unused_common_keys(type);
    for (const auto* list : {&keys[""], &keys[type]})
      for (const DocKey& d : *list) {
        if (list == &keys[""] && std::find(unused.begin(), unused.end(), d.key) != unused.end())
          continue;
        documented.push_back(d.key);
        if (d.key != "scene")
          text += d.key + " = " + (d.type == "string" ? "\"" + d.def + "\"" : d.def) + "\n";
      }
    EXPECT_NO_THROW(load_config_text(text, "doc-" + type + ".toml", {})) << text;
    std::vector<std::string> schema;
    for (const Schema* s : {&common_schema(), &schema_for(type, "test")})
      for (const KeySpec& ks : *s)
        if (std::find(unused.begin(), unused.end(), ks.key) == unused.end())
          schema.push_back(ks.key);
    std::sort(documented.begin(), documented.end());
    std::sort(schema.begin(), schema.end());
    EXPECT_EQ(documented, schema)
        << "scene type " << type
        << ": regenerate with build/rockcut scene-help > docs/user/scene-keys.md";
  }
  EXPECT_EQ(keys.size(), types.size() + 1)
      << "docs/user/scene-keys.md documents a scene type the parser lacks";
}

// Every shipped scene file parses, and the material it names is shipped too.
TEST(Config, ShippedScenesParse) {
  const std::filesystem::path dir = std::filesystem::path(ROCKCUT_TEST_DATA) / "../../scenes";
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    Config c;
    ASSERT_NO_THROW(c = load_config(e.path().string(), {})) << e.path();
    if (!c.values.count("material")) continue;
    const std::string mat = c.str("material");  // a name or a path, as the cut scene takes it
    if (!std::filesystem::exists(mat)) {
      EXPECT_NO_THROW(find_material(mat)) << e.path() << " names material " << mat;
    }
  }
  EXPECT_GE(n, 5u) << "scenes/ holds cut, cut-pb, ucs, brazilian and box";
}

// Lists of tables ([[disc]] rows of the discs scene): fields checked like keys, defaults
// filled, required fields demanded, rows set with --set LIST[N].FIELD=VALUE, and the
// resolved scene re-loads to the same rows.
TEST(Config, TableListRowsAreCheckedAndRoundTrip) {
  const std::string text =
      "scene = \"discs\"\nrun.steps = 10\n"
      "disc = [{ x_mm = 1, y_mm = 2, r_mm = 0.5 }, { x_mm = 3, y_mm = 2, r_mm = 0.5, fix = \"xy\" "
      "}]\n"
      "[[material]]\nname = \"m\"\n";
  const Config c = load_config_text(text, "rows.toml", {"disc[2].vx_m_s=1.5"});
  ASSERT_EQ(c.rows("disc").size(), 2u);
  EXPECT_DOUBLE_EQ(c.rows("disc")[0].num("x_mm"), 1.0);
  EXPECT_DOUBLE_EQ(c.rows("disc")[0].num("vx_m_s"), 0.0);  // default
  EXPECT_DOUBLE_EQ(c.rows("disc")[1].num("vx_m_s"), 1.5);  // --set
  EXPECT_EQ(c.rows("disc")[1].str("fix"), "xy");
  EXPECT_TRUE(c.rows("disc")[1].has("fix"));
  EXPECT_FALSE(c.rows("disc")[0].has("fix"));
  EXPECT_EQ(c.rows("material")[0].str("name"), "m");
  EXPECT_TRUE(c.rows("wall").empty());
  const Config again = load_config_text(c.to_toml(), "again.toml", {});
  EXPECT_EQ(again.to_toml(), c.to_toml());
  EXPECT_EQ(again.rows("disc").size(), 2u);
  EXPECT_EQ(c.to_json()["disc"][1]["vx_m_s"], 1.5);

  const std::string scene = "scene = \"discs\"\n", mat = "[[material]]\nname = \"m\"\n";
  const std::string base = scene + mat;
  expect_names(error_of(scene + mat + "[[disc]]\nx_mm = 1\nr_mm = 1\n"),
               {"bad.toml", "disc[1].y_mm", "required"});
  expect_names(error_of(scene + mat + "[[disc]]\nx_mm = 1\ny_mm = 1\nr_mm = 1\nmass = 3\n"),
               {"bad.toml", "disc[1].mass", "unknown field"});
  expect_names(error_of(scene + mat + "[[disc]]\nx_mm = 1\ny_mm = 1\nr_mm = -1\n"),
               {"bad.toml", "disc[1].r_mm", "-1", "out of range"});
  expect_names(error_of(scene + mat + "[[wall]]\nshape = \"circle\"\n"),
               {"bad.toml", "wall[1].shape", "circle"});
  expect_names(error_of(scene + "disc = 3\n" + mat), {"bad.toml", "'disc'", "list of tables"});
  expect_names(error_of(scene + "disc = [1, 2]\n" + mat),
               {"bad.toml", "disc[1]", "expected a table"});
  // A scene key written below a [[table]] belongs to the table: the message says so.
  expect_names(error_of(scene + mat + "run.steps = 3\n"),
               {"material[1].run.steps", "above the first [[...]]"});
  expect_names(error_of(base, {"disc[1].x_mm=1"}), {"--set", "disc[1].x_mm", "1..0"});
  expect_names(error_of(base, {"material[1].colour=red"}), {"--set", "material[1].colour"});
  expect_names(error_of(base, {"disc=[]"}), {"--set", "disc", "[[disc]]"});
}

// A key a scene type does not use is refused, in the file and with --set, so that a run
// never echoes a setting it did not apply (the lab scenes write no checkpoints).
TEST(Config, KeysASceneDoesNotUseAreRefused) {
  expect_names(error_of("scene = \"ucs\"\n[output]\ncheckpoint_every = 10\n"),
               {"bad.toml", "output.checkpoint_every", "not used by scene type 'ucs'"});
  expect_names(error_of("scene = \"brazilian\"\n", {"output.checkpoint_every_s=5"}),
               {"--set", "output.checkpoint_every_s", "brazilian"});
  const Config c = load_config_text("scene = \"ucs\"\n", "ucs.toml", {});
  EXPECT_FALSE(c.to_json().contains("output.checkpoint_every"));  // not echoed either
  EXPECT_TRUE(c.to_json().contains("sim.dt_safety"));             // acts (labtests: SimKeysAct)
  EXPECT_NO_THROW(load_config_text("scene = \"cut\"\noutput.checkpoint_every = 10\n", "c", {}));
}
