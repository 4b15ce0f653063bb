// rockcut: scene files (TOML) checked against a schema of documented keys.
#include "io/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "io/read_file.hpp"

namespace rockcut {
namespace {

std::map<std::string, Schema>& registry() {
  static std::map<std::string, Schema> r;
  return r;
}

const char* type_name(KeyType t) {
  switch (t) {
    case KeyType::kFloat:
      return "number";
    case KeyType::kInt:
      return "integer";
    case KeyType::kBool:
      return "boolean";
    case KeyType::kString:
      return "string";
    case KeyType::kFloatList:
      return "list of numbers";
  }
  return "?";
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

// A TOML node as it would appear in a file, for error messages. Arrays and tables are
// written here: toml++ 3.3's formatter sizes an array's floats by log10 and casts a
// negative result for |x| < 1 to size_t (UBSan, found by tests/fuzz).
std::string node_text(const toml::node& node) {
  if (const toml::array* a = node.as_array()) {
    std::string s = "[";
    for (size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + node_text(*a->get(i));
    return s + "]";
  }
  if (const toml::table* t = node.as_table()) {
    std::string s = "{";
    const char* sep = " ";
    for (auto&& [k, v] : *t) {
      s += sep + std::string(k.str()) + " = " + node_text(v);
      sep = ", ";
    }
    return s + (t->empty() ? "}" : " }");
  }
  std::ostringstream o;
  node.visit([&o](auto&& el) { o << el; });
  return o.str();
}

[[noreturn]] void fail_at(const std::string& file, const std::string& key, const std::string& val,
                          const std::string& why) {
  throw ConfigError(file + ": key " + quote(key) + " = " + val + ": " + why);
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(out);
}

// Checks a number against the spec's range (and integrality for integers).
void check_number(const std::string& file, const KeySpec& ks, double v, const std::string& text) {
  if (!std::isfinite(v)) fail_at(file, ks.key, text, "not a finite number");
  if (ks.type == KeyType::kInt && v != std::floor(v)) fail_at(file, ks.key, text, "not an integer");
  if (v < ks.lo || v > ks.hi) {
    std::ostringstream o;
    o << "out of range [" << ks.lo << ", " << ks.hi << "]";
    fail_at(file, ks.key, text, o.str());
  }
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// The items of a list given as text: "[1, 2.5]" or "1, 2.5", a trailing comma allowed as
// in TOML, "[]" or "" empty. False for stray or nested brackets and empty items.
bool split_list(const std::string& text, std::vector<std::string>& items) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '[') {
    if (t.size() < 2 || t.back() != ']') return false;
    t = trim(t.substr(1, t.size() - 2));
  }
  if (t.find_first_of("[]") != std::string::npos) return false;
  if (t.empty()) return true;
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) items.push_back(trim(item));
  if (t.back() == ',') items.push_back("");  // getline drops an empty last field
  if (items.size() > 1 && items.back().empty()) items.pop_back();  // the trailing comma
  for (const std::string& i : items)
    if (i.empty()) return false;
  return true;
}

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

// Parses a value given as text (defaults and --set overrides).
Value value_from_text(const std::string& file, const KeySpec& ks, const std::string& text) {
  Value v;
  v.type = ks.type;
  switch (ks.type) {
    case KeyType::kFloat:
    case KeyType::kInt:
      if (!parse_double(text, v.num))
        fail_at(file, ks.key, quote(text), std::string("expected a ") + type_name(ks.type));
      check_number(file, ks, v.num, text);
      break;
    case KeyType::kBool:
      if (text != "true" && text != "false")
        fail_at(file, ks.key, quote(text), "expected true or false");
      v.flag = text == "true";
      break;
    case KeyType::kString:
      if (!valid_utf8(text)) fail_at(file, ks.key, quote(text), "not valid UTF-8 text");
      v.str = text;
      break;
    case KeyType::kFloatList: {
      std::vector<std::string> items;
      if (!split_list(text, items))
        fail_at(file, ks.key, quote(text),
                "expected a list of numbers: [a, b, ...], the items separated by commas");
      for (const std::string& item : items) {
        double d;
        if (!parse_double(item, d))
          fail_at(file, ks.key, quote(text),
                  "expected a list of numbers; '" + item + "' is not one");
        check_number(file, ks, d, item);
        v.list.push_back(d);
      }
      break;
    }
  }
  if (!ks.choices.empty() && ks.type == KeyType::kString &&
      std::find(ks.choices.begin(), ks.choices.end(), v.str) == ks.choices.end()) {
    std::string all;
    for (auto& c : ks.choices) all += (all.empty() ? "" : ", ") + c;
    fail_at(file, ks.key, quote(text), "expected one of: " + all);
  }
  return v;
}

// Converts one TOML node to a Value of the spec's type.
Value value_from_node(const std::string& file, const KeySpec& ks, const toml::node& node) {
  const std::string text = node_text(node);
  auto wrong = [&]() {
    fail_at(file, ks.key, text, std::string("expected a ") + type_name(ks.type));
  };
  Value v;
  v.type = ks.type;
  if (ks.type == KeyType::kFloat || ks.type == KeyType::kInt) {
    if (auto d = node.value_exact<double>())
      v.num = *d;
    else if (auto i = node.value_exact<int64_t>())
      v.num = double(*i);
    else
      wrong();
    check_number(file, ks, v.num, text);
  } else if (ks.type == KeyType::kBool) {
    auto b = node.value_exact<bool>();
    if (!b) wrong();
    v.flag = *b;
  } else if (ks.type == KeyType::kString) {
    auto s = node.value_exact<std::string>();
    if (!s) wrong();
    return value_from_text(file, ks, *s);
  } else {
    const toml::array* arr = node.as_array();
    if (!arr) wrong();
    for (const toml::node& item : *arr) {
      double d;
      if (auto x = item.value_exact<double>())
        d = *x;
      else if (auto i = item.value_exact<int64_t>())
        d = double(*i);
      else
        wrong();
      check_number(file, ks, d, text);
      v.list.push_back(d);
    }
  }
  return v;
}

// Flattens nested tables into dotted keys.
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = node.as_table())
      flatten(*sub, key, out);
    else
      out.emplace_back(key, &node);
  }
}

const KeySpec* find_key(const Schema& a, const Schema& b, const std::string& key) {
  for (const Schema* s : {&a, &b})
    for (const KeySpec& ks : *s)
      if (ks.key == key) return &ks;
  return nullptr;
}

Schema& common_registry() {
  static Schema s;
  return s;
}

}  // namespace

void register_common_schema(Schema schema) { common_registry() = std::move(schema); }
const Schema& common_schema() { return common_registry(); }

void register_schema(const std::string& scene_type, Schema schema) {
  registry()[scene_type] = std::move(schema);
}

std::vector<std::string> scene_types() {
  std::vector<std::string> out;
  for (auto& [k, v] : registry()) out.push_back(k);
  return out;
}

const Schema& schema_for(const std::string& scene_type, const std::string& file) {
  auto it = registry().find(scene_type);
  if (it == registry().end()) {
    std::string all;
    for (auto& t : scene_types()) all += (all.empty() ? "" : ", ") + t;
    fail_at(file, "scene", quote(scene_type), "unknown scene type; expected one of: " + all);
  }
  return it->second;
}

Config load_config_text(const std::string& raw, const std::string& name,
                        const std::vector<std::string>& overrides) {
  const std::string text = strip_utf8_bom(raw);
  guard_toml(text, name);
  toml::table tbl;
  try {
    tbl = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw ConfigError(o.str());
  }
  std::vector<std::pair<std::string, const toml::node*>> items;
  flatten(tbl, "", items);
  Config cfg;
  cfg.file = name;
  cfg.scene = "box";
  // The scene type may itself be overridden.
  for (auto& [k, node] : items)
    if (k == "scene") {
      auto s = node->value_exact<std::string>();
      if (!s) fail_at(name, "scene", "?", "expected a string");
      cfg.scene = *s;
    }
  for (const std::string& o : overrides)
    if (o.rfind("scene=", 0) == 0) cfg.scene = o.substr(6);
  const Schema& common = common_schema();
  const Schema& own = schema_for(cfg.scene, name);
  for (const Schema* s : {&common, &own})
    for (const KeySpec& ks : *s)
      cfg.values[ks.key] = value_from_text("default of " + name, ks, ks.def);
  for (auto& [k, node] : items) {
    const KeySpec* ks = find_key(common, own, k);
    if (!ks)
      fail_at(name, k, node_text(*node),
              "unknown key for scene type " + quote(cfg.scene) + " (see rockcut scene-help)");
    cfg.values[k] = value_from_node(name, *ks, *node);
    cfg.given.push_back(k);
  }
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos) throw ConfigError("--set " + quote(o) + ": expected key=value");
    const std::string k = o.substr(0, eq), v = o.substr(eq + 1);
    const KeySpec* ks = find_key(common, own, k);
    if (!ks) fail_at("--set", k, quote(v), "unknown key for scene type " + quote(cfg.scene));
    cfg.values[k] = value_from_text("--set", *ks, v);
    cfg.given.push_back(k);
  }
  return cfg;
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text;
  try {
    text = read_input_file(path, kMaxSceneBytes, "scene file");
  } catch (const InputFileError& e) {
    throw ConfigError(e.what());
  }
  return load_config_text(text, path, overrides);
}

const Value& lookup(const Config& c, const std::string& key, KeyType t) {
  auto it = c.values.find(key);
  if (it == c.values.end() || it->second.type != t)
    throw std::logic_error("rockcut: scene key " + key + " read with the wrong type or undeclared");
  return it->second;
}

double Config::num(const std::string& key) const {
  auto it = values.find(key);
  if (it != values.end() && it->second.type == KeyType::kInt) return it->second.num;
  return lookup(*this, key, KeyType::kFloat).num;
}
long long Config::integer(const std::string& key) const {
  return static_cast<long long>(lookup(*this, key, KeyType::kInt).num);
}
bool Config::flag(const std::string& key) const { return lookup(*this, key, KeyType::kBool).flag; }
const std::string& Config::str(const std::string& key) const {
  return lookup(*this, key, KeyType::kString).str;
}
const std::vector<double>& Config::list(const std::string& key) const {
  return lookup(*this, key, KeyType::kFloatList).list;
}
void Config::fail(const std::string& key, const std::string& why) const {
  std::ostringstream shown;
  auto it = values.find(key);
  if (it != values.end()) {
    const Value& v = it->second;
    if (v.type == KeyType::kString)
      shown << quote(v.str);
    else if (v.type == KeyType::kBool)
      shown << (v.flag ? "true" : "false");
    else if (v.type == KeyType::kFloatList)
      shown << "[" << v.list.size() << " numbers]";
    else
      shown << v.num;
  }
  fail_at(file, key, shown.str(), why);
}

nlohmann::json Config::to_json() const {
  nlohmann::json j;
  for (auto& [k, v] : values) {
    switch (v.type) {
      case KeyType::kFloat:
        j[k] = v.num;
        break;
      case KeyType::kInt:
        j[k] = static_cast<long long>(v.num);
        break;
      case KeyType::kBool:
        j[k] = v.flag;
        break;
      case KeyType::kString:
        j[k] = v.str;
        break;
      case KeyType::kFloatList:
        j[k] = v.list;
        break;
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
    switch (v.type) {
      case KeyType::kFloat:
        o << v.num;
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
        for (size_t q = 0; q < v.list.size(); ++q) o << (q ? ", " : "") << v.list[q];
        o << "]";
        break;
      }
    }
    o << "\n";
  }
  return o.str();
}

std::string scene_help_markdown() {
  std::ostringstream o;
  auto table = [&](const Schema& s) {
    o << "| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
    for (const KeySpec& ks : s) {
      o << "| `" << ks.key << "` | " << type_name(ks.type) << " | " << ks.unit << " | `" << ks.def
        << "` | ";
      if (!ks.choices.empty()) {
        for (size_t q = 0; q < ks.choices.size(); ++q) o << (q ? ", " : "") << ks.choices[q];
      } else if (ks.type == KeyType::kFloat || ks.type == KeyType::kInt ||
                 ks.type == KeyType::kFloatList) {
        o << "[" << ks.lo << ", " << ks.hi << "]";
      }
      o << " | " << ks.doc << " |\n";
    }
    o << "\n";
  };
  o << "# Scene keys\n\nEvery scene file holds `scene = \"TYPE\"` and any of the keys below; "
       "any other key is an error. Units are in the key names.\n\n## Keys of every scene\n\n";
  table(common_schema());
  for (auto& t : scene_types()) {
    o << "## scene = \"" << t << "\"\n\n";
    table(registry()[t]);
  }
  return o.str();
}

}  // namespace rockcut
