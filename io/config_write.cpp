// rockcut: a resolved scene written out: as JSON (summaries), as TOML (re-loadable, in
// checkpoints and results files) and the key documentation (`rockcut scene-help`).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/config.hpp"

namespace rockcut {

namespace {

// A TOML basic string: quotes, backslashes and control characters escaped, so that any
// value (a NUL or a newline in a title included) writes a scene that loads back the same.
std::string toml_string(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += ch;
    } else if (c == '\n') {
      o += "\\n";
    } else if (c == '\t') {
      o += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

// A float that re-reads as the same float: -0.0 printed as "-0" would load back as the
// integer 0, so a scene with a negative zero would not write the same TOML twice.
void write_toml_float(std::ostream& o, double x) {
  if (x == 0.0 && std::signbit(x))
    o << "-0.0";
  else
    o << x;
}

nlohmann::json value_json(const Value& v) {
  switch (v.type) {
    case KeyType::kFloat:
      return v.num;
    case KeyType::kInt:
      return static_cast<long long>(v.num);
    case KeyType::kBool:
      return v.flag;
    case KeyType::kString:
      return v.str;
    case KeyType::kFloatList:
      return v.list;
    case KeyType::kTableList:
      break;
  }
  return nullptr;
}

void write_toml_value(std::ostream& o, const Value& v) {
  switch (v.type) {
    case KeyType::kFloat:
      write_toml_float(o, v.num);
      break;
    case KeyType::kInt:
      o << static_cast<long long>(v.num);
      break;
    case KeyType::kBool:
      o << (v.flag ? "true" : "false");
      break;
    case KeyType::kString:
      o << toml_string(v.str);
      break;
    case KeyType::kFloatList: {
      o << "[";
      for (size_t q = 0; q < v.list.size(); ++q) {
        o << (q ? ", " : "");
        write_toml_float(o, v.list[q]);
      }
      o << "]";
      break;
    }
    case KeyType::kTableList:
      break;
  }
}

}  // namespace

nlohmann::json Config::to_json() const {
  nlohmann::json j;
  for (auto& [k, v] : values) j[k] = value_json(v);
  for (auto& [k, rows] : tables) {
    j[k] = nlohmann::json::array();
    for (const TableRow& row : rows) {
      nlohmann::json r = nlohmann::json::object();
      for (auto& [f, v] : row.values) r[f] = value_json(v);
      j[k].push_back(r);
    }
  }
  j["scene"] = scene;
  return j;
}

std::string Config::to_toml() const {
  std::ostringstream o;
  o.precision(17);
  o << "scene = " << toml_string(scene) << "\n";
  for (auto& [k, v] : values) {
    if (k == "scene") continue;
    // Dotted keys are valid TOML at the top level.
    o << k << " = ";
    write_toml_value(o, v);
    o << "\n";
  }
  // The rows last: a [[table]] header opens a table for every line after it.
  for (auto& [k, rows] : tables)
    for (const TableRow& row : rows) {
      o << "[[" << k << "]]\n";
      for (auto& [f, v] : row.values) {
        o << f << " = ";
        write_toml_value(o, v);
        o << "\n";
      }
    }
  return o.str();
}

std::string scene_help_markdown() {
  std::ostringstream o;
  auto row = [&](const KeySpec& ks, const std::string& key) {
    o << "| `" << key << "` | " << key_type_name(ks.type) << " | " << ks.unit << " | `"
      << (ks.required ? "required" : ks.def) << "` | ";
    if (!ks.choices.empty()) {
      for (size_t q = 0; q < ks.choices.size(); ++q) o << (q ? ", " : "") << ks.choices[q];
    } else if (ks.type == KeyType::kFloat || ks.type == KeyType::kInt ||
               ks.type == KeyType::kFloatList) {
      o << "[" << ks.lo << ", " << ks.hi << "]";
    }
    o << " | " << ks.doc << " |\n";
  };
  auto table = [&](const Schema& s) {
    o << "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
    for (const KeySpec& ks : s) {
      row(ks, ks.key);
      // A list of tables: its rows' fields follow, as KEY[].FIELD.
      for (const KeySpec& f : ks.fields) row(f, ks.key + "[]." + f.key);
    }
    o << "\n";
  };
  o << "# Scene keys\n\nEvery scene file holds `scene = \"TYPE\"` and any of the keys below; "
       "any other key is an error. Units are in the key names. A list of tables is written as "
       "`[[KEY]]` sections (or `KEY = [{...}, ...]`), one per row, with the fields listed as "
       "`KEY[].FIELD`; `--set KEY[N].FIELD=VALUE` sets a field of row N (from 1).\n\n"
       "## Keys of every scene\n\n";
  table(common_schema());
  for (auto& t : scene_types()) {
    o << "## scene = \"" << t << "\"\n\n";
    table(schema_for(t, "scene-help"));
    const std::vector<std::string>& unused = unused_common_keys(t);
    if (unused.empty()) continue;
    o << "Not used by this scene type, and refused if given:";
    for (size_t q = 0; q < unused.size(); ++q) o << (q ? ", `" : " `") << unused[q] << "`";
    o << ".\n\n";
  }
  return o.str();
}

}  // namespace rockcut
