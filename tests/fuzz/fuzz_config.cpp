// rockcut: libFuzzer target for the scene parser (load_config_text), built with clang 14
// by tests/fuzz/run.sh. Only io/config*.cpp are linked: the schemas of the scene types
// are read at start-up from docs/user/scene-keys.md (which a test keeps equal to the
// binary's `rockcut scene-help`), so the fuzzer sees the real keys, types and ranges.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "io/config.hpp"

namespace {

using rockcut::KeySpec;
using rockcut::KeyType;

KeyType type_of(const std::string& t) {
  if (t == "number") return KeyType::kFloat;
  if (t == "integer") return KeyType::kInt;
  if (t == "boolean") return KeyType::kBool;
  if (t == "list of numbers") return KeyType::kFloatList;
  if (t == "list of tables") return KeyType::kTableList;
  return KeyType::kString;
}

// Rows "| `key` | type | unit | `default` | range | meaning |" under "## ..." headings.
void load_schemas(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "fuzz_config: cannot read %s (set ROCKCUT_SCENE_KEYS)\n", path.c_str());
    std::exit(2);
  }
  const std::regex sec("^## scene = \"([a-z_]+)\"");
  const std::regex row("^\\| `([^`]+)` \\| ([a-z ]+) \\| ([^|]*) \\| `([^`]*)` \\| ([^|]*) \\|");
  std::map<std::string, rockcut::Schema> types;
  rockcut::Schema common;
  std::string section, line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, sec)) {
      section = m[1];
      types[section];
      continue;
    }
    if (!std::regex_search(line, m, row)) continue;
    KeySpec k{m[1], type_of(m[2]), m[4], m[3], ""};
    k.required = k.def == "required";
    const std::string range = m[5];
    double lo, hi;
    if (std::sscanf(range.c_str(), "[%lf, %lf]", &lo, &hi) == 2) {
      k.lo = lo, k.hi = hi;
    } else if (k.type == KeyType::kString && !range.empty() && range != " ") {
      std::stringstream ss(range);
      std::string c;
      while (std::getline(ss, c, ',')) {
        c.erase(0, c.find_first_not_of(' '));
        c.erase(c.find_last_not_of(' ') + 1);
        if (!c.empty()) k.choices.push_back(c);
      }
    }
    rockcut::Schema& target = section.empty() ? common : types[section];
    // "LIST[].FIELD" rows are the fields of the list of tables above them.
    const size_t dot = k.key.find("[].");
    if (dot != std::string::npos) {
      if (!target.empty() && target.back().key == k.key.substr(0, dot)) {
        k.key = k.key.substr(dot + 3);
        target.back().fields.push_back(k);
      }
      continue;
    }
    target.push_back(k);
  }
  for (auto& [name, schema] : types) rockcut::register_schema(name, schema);
  if (common.empty() || types.empty()) {
    std::fprintf(stderr, "fuzz_config: no schemas found in %s\n", path.c_str());
    std::exit(2);
  }
  rockcut::register_common_schema(common);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* p = std::getenv("ROCKCUT_SCENE_KEYS");
  load_schemas(p ? p : "docs/user/scene-keys.md");
  return 0;
}

// Any input must either parse or throw a ConfigError; anything else (a crash, another
// exception, a sanitizer report) is a bug. The first line may carry --set overrides.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  if (text.rfind("#set ", 0) == 0) {
    const size_t nl = text.find('\n');
    sets.push_back(text.substr(5, nl == std::string::npos ? std::string::npos : nl - 5));
  }
  try {
    const rockcut::Config c = rockcut::load_config_text(text, "fuzz.toml", sets);
    // A scene that loads must write a TOML that loads again to the same scene.
    const std::string again = c.to_toml();
    const rockcut::Config d = rockcut::load_config_text(again, "again.toml", {});
    if (d.to_toml() != again) std::abort();
  } catch (const rockcut::ConfigError&) {
  }
  return 0;
}
