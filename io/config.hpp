// rockcut: scene files (TOML) checked against a schema of documented keys.
// Every key a scene may hold is declared with its type, unit, default, range and
// meaning; the parser accepts nothing else, and `rockcut scene-help` prints them.
#pragma once
#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockcut {

// kTableList: a list of tables ([[name]] rows in the file), each row checked against the
// spec's fields.
enum class KeyType { kFloat, kInt, kBool, kString, kFloatList, kTableList };

// "number", "integer", ... as the documentation names them.
const char* key_type_name(KeyType t);

struct KeySpec {
  std::string key;  // dotted path, e.g. "pick.corner_radius_mm"
  KeyType type;
  std::string def;  // default, written as in a scene file
  std::string unit;
  std::string doc;
  double lo = -1e308, hi = 1e308;    // inclusive range for numbers (each list item too)
  std::vector<std::string> choices;  // allowed strings, if restricted
  std::vector<KeySpec> fields;       // kTableList: the fields of one row
  bool required = false;             // a row field that has no default
};
using Schema = std::vector<KeySpec>;

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Value {
  KeyType type = KeyType::kFloat;
  double num = 0;
  bool flag = false;
  std::string str;
  std::vector<double> list;
};

// One row of a table list: every field with its value (given or default).
struct TableRow {
  std::string file;  // for error messages
  std::string name;  // "wall[2]": the list's key and the row's number, from 1
  std::map<std::string, Value> values;
  std::vector<std::string> given;  // fields set by the file or --set

  bool has(const std::string& field) const;  // given, not defaulted
  double num(const std::string& field) const;
  long long integer(const std::string& field) const;
  bool flag(const std::string& field) const;
  const std::string& str(const std::string& field) const;
  const std::vector<double>& list(const std::string& field) const;
  // Throws a ConfigError naming the file, the row, the field and its value.
  [[noreturn]] void fail(const std::string& field, const std::string& why) const;
};

// A resolved scene: every schema key with its value (given or default).
class Config {
 public:
  std::string file;   // where it came from, for error messages
  std::string scene;  // the scene type
  std::map<std::string, Value> values;
  std::map<std::string, std::vector<TableRow>> tables;  // the kTableList keys
  std::vector<std::string> given;                       // keys set by the file or --set

  double num(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool flag(const std::string& key) const;
  const std::string& str(const std::string& key) const;
  const std::vector<double>& list(const std::string& key) const;
  const std::vector<TableRow>& rows(const std::string& key) const;
  // Throws a ConfigError naming the file, the key and its value.
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

  std::string to_toml() const;  // the resolved scene, re-loadable
  nlohmann::json to_json() const;
};

// The schema of each scene type (registered by the scene modules).
const Schema& schema_for(const std::string& scene_type, const std::string& file);
std::vector<std::string> scene_types();
// unused_common: keys of the common schema that the scene type ignores; the parser
// refuses them for it (a key that does nothing is an error, not a silent no-op).
void register_schema(const std::string& scene_type, Schema schema,
                     std::vector<std::string> unused_common = {});
const std::vector<std::string>& unused_common_keys(const std::string& scene_type);
// Keys every scene has (seed, threads, output and integration settings): registered
// once by the layer that owns the scenes (drivers/scene.cpp), read by the parser.
void register_common_schema(Schema schema);
const Schema& common_schema();

// Largest scene (and material) file read.
inline constexpr size_t kMaxSceneBytes = size_t{1} << 20;

// Refuses, with a ConfigError naming `name` and the line, TOML text that has no business
// in a scene or material file, before toml++ sees it (Debian's toml++ 3.3.0 has
// input-triggered defects): over 1 MiB, control characters, malformed UTF-8, non-ASCII
// outside strings and comments, brackets nested deeper than 8. A tokenizer tells strings
// and comments apart, so any valid TOML 1.0 of that size and depth passes.
void guard_toml(const std::string& text, const std::string& name);  // io/toml_guard.cpp
// True when s is well-formed UTF-8 (no stray continuation byte, overlong form, surrogate).
bool valid_utf8(const std::string& s);

// Reads a scene file (a regular file of at most kMaxSceneBytes, checked before reading;
// a UTF-8 byte-order mark is skipped), applies --set key=value overrides, fills defaults
// and checks every key, through guard_toml first. A --set of list[N].field=value sets a
// field of row N of a table list.
Config load_config(const std::string& path, const std::vector<std::string>& overrides);
Config load_config_text(const std::string& text, const std::string& name,
                        const std::vector<std::string>& overrides);

// Documentation of every key of every scene type, as Markdown.
std::string scene_help_markdown();

}  // namespace rockcut
