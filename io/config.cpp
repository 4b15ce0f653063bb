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

std::map<std::string, std::vector<std::string>>& unused_registry() {
  static std::map<std::string, std::vector<std::string>> r;
  return r;
}

}  // namespace

const char* key_type_name(KeyType t) {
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
    case KeyType::kTableList:
      return "list of tables";
  }
  return "?";
}

namespace {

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

// Parses a value given as text (defaults and --set overrides).
Value value_from_text(const std::string& file, const KeySpec& ks, const std::string& text) {
  Value v;
  v.type = ks.type;
  switch (ks.type) {
    case KeyType::kFloat:
    case KeyType::kInt:
      if (!parse_double(text, v.num))
        fail_at(file, ks.key, quote(text), std::string("expected a ") + key_type_name(ks.type));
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
    case KeyType::kTableList:
      fail_at(file, ks.key, quote(text),
              "a list of tables is written in the file ([[" + ks.key +
                  "]] sections); set a "
                  "field of row N with --set " +
                  ks.key + "[N].FIELD=VALUE");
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
    fail_at(file, ks.key, text, std::string("expected a ") + key_type_name(ks.type));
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
      double d = 0;  // wrong() throws; clang cannot see it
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

// A row of table list ks with its fields' defaults (required fields stay absent).
TableRow default_row(const std::string& file, const KeySpec& ks, size_t number) {
  TableRow row;
  row.file = file;
  row.name = ks.key + "[" + std::to_string(number) + "]";
  for (const KeySpec& f : ks.fields)
    if (!f.required) row.values[f.key] = value_from_text("default of " + file, f, f.def);
  return row;
}

const KeySpec* find_field(const KeySpec& ks, const std::string& field) {
  for (const KeySpec& f : ks.fields)
    if (f.key == field) return &f;
  return nullptr;
}

// The field's spec under the name the messages give it ("wall[2].friction").
KeySpec named_field(const TableRow& row, const KeySpec& f) {
  KeySpec named = f;
  named.key = row.name + "." + f.key;
  return named;
}

// The rows of a table list: an array of tables, each field checked against the spec.
std::vector<TableRow> rows_from_node(const std::string& file, const KeySpec& ks,
                                     const toml::node& node) {
  const toml::array* arr = node.as_array();
  if (!arr)
    fail_at(file, ks.key, node_text(node),
            "expected a list of tables ([[" + ks.key + "]] sections or [{...}, ...])");
  std::vector<TableRow> rows;
  for (size_t r = 0; r < arr->size(); ++r) {
    TableRow row = default_row(file, ks, r + 1);
    const toml::table* t = arr->get(r)->as_table();
    if (!t) fail_at(file, row.name, node_text(*arr->get(r)), "expected a table");
    std::vector<std::pair<std::string, const toml::node*>> items;
    flatten(*t, "", items);
    for (auto& [k, n] : items) {
      const KeySpec* f = find_field(ks, k);
      if (!f)
        fail_at(file, row.name + "." + k, node_text(*n),
                "unknown field of " + quote(ks.key) +
                    " (see rockcut scene-help; a key written below a [[" + ks.key +
                    "]] header belongs to it: write the scene's own keys above the first "
                    "[[...]] header)");
      row.values[k] = value_from_node(file, named_field(row, *f), *n);
      row.given.push_back(k);
    }
    for (const KeySpec& f : ks.fields)
      if (f.required && !row.values.count(f.key))
        fail_at(file, row.name + "." + f.key, "(missing)", "required in every " + ks.key + " row");
    rows.push_back(std::move(row));
  }
  return rows;
}

// --set LIST[N].FIELD=VALUE: one field of an existing row.
bool set_row_field(Config& cfg, const Schema& own, const std::string& key, const std::string& v) {
  const size_t lb = key.find('['), rb = key.find("].");
  if (lb == std::string::npos || rb == std::string::npos || rb < lb) return false;
  const std::string list = key.substr(0, lb), field = key.substr(rb + 2);
  const KeySpec* ks = nullptr;
  for (const KeySpec& k : own)
    if (k.key == list && k.type == KeyType::kTableList) ks = &k;
  if (!ks) fail_at("--set", key, quote(v), "no list of tables " + quote(list) + " in this scene");
  double n = 0;
  const std::string num = key.substr(lb + 1, rb - lb - 1);
  std::vector<TableRow>& rows = cfg.tables[list];
  if (!parse_double(num, n) || n != std::floor(n) || n < 1 || n > double(rows.size()))
    fail_at("--set", key, quote(v),
            "row number " + quote(num) + " is not one of 1.." + std::to_string(rows.size()));
  TableRow& row = rows[size_t(n) - 1];
  const KeySpec* f = find_field(*ks, field);
  if (!f) fail_at("--set", key, quote(v), "unknown field of " + quote(list));
  row.values[field] = value_from_text("--set", named_field(row, *f), v);
  row.given.push_back(field);
  return true;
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

void register_schema(const std::string& scene_type, Schema schema,
                     std::vector<std::string> unused_common) {
  registry()[scene_type] = std::move(schema);
  unused_registry()[scene_type] = std::move(unused_common);
}

const std::vector<std::string>& unused_common_keys(const std::string& scene_type) {
  static const std::vector<std::string> none;
  auto it = unused_registry().find(scene_type);
  return it == unused_registry().end() ? none : it->second;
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
  const std::vector<std::string>& unused = unused_common_keys(cfg.scene);
  auto refuse_unused = [&](const std::string& file, const std::string& k, const std::string& v) {
    if (std::find(unused.begin(), unused.end(), k) != unused.end())
      fail_at(file, k, v,
              "not used by scene type " + quote(cfg.scene) +
                  ": it would have no effect (see rockcut scene-help)");
  };
  for (const Schema* s : {&common, &own})
    for (const KeySpec& ks : *s) {
      if (std::find(unused.begin(), unused.end(), ks.key) != unused.end()) continue;
      if (ks.type == KeyType::kTableList)
        cfg.tables[ks.key] = {};
      else
        cfg.values[ks.key] = value_from_text("default of " + name, ks, ks.def);
    }
  for (auto& [k, node] : items) {
    refuse_unused(name, k, node_text(*node));
    const KeySpec* ks = find_key(common, own, k);
    if (!ks)
      fail_at(name, k, node_text(*node),
              "unknown key for scene type " + quote(cfg.scene) + " (see rockcut scene-help)");
    if (ks->type == KeyType::kTableList)
      cfg.tables[k] = rows_from_node(name, *ks, *node);
    else
      cfg.values[k] = value_from_node(name, *ks, *node);
    cfg.given.push_back(k);
  }
  for (const std::string& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos) throw ConfigError("--set " + quote(o) + ": expected key=value");
    const std::string k = o.substr(0, eq), v = o.substr(eq + 1);
    refuse_unused("--set", k, quote(v));
    if (set_row_field(cfg, own, k, v)) continue;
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

const Value& lookup(const std::map<std::string, Value>& values, const std::string& key, KeyType t) {
  auto it = values.find(key);
  if (it == values.end() || it->second.type != t)
    throw std::logic_error("rockcut: scene key " + key + " read with the wrong type or undeclared");
  return it->second;
}

double number(const std::map<std::string, Value>& values, const std::string& key) {
  auto it = values.find(key);
  if (it != values.end() && it->second.type == KeyType::kInt) return it->second.num;
  return lookup(values, key, KeyType::kFloat).num;
}

// A value as the messages show it.
std::string shown(const std::map<std::string, Value>& values, const std::string& key) {
  std::ostringstream o;
  auto it = values.find(key);
  if (it == values.end()) return o.str();
  const Value& v = it->second;
  if (v.type == KeyType::kString)
    o << quote(v.str);
  else if (v.type == KeyType::kBool)
    o << (v.flag ? "true" : "false");
  else if (v.type == KeyType::kFloatList)
    o << "[" << v.list.size() << " numbers]";
  else
    o << v.num;
  return o.str();
}

double Config::num(const std::string& key) const { return number(values, key); }
long long Config::integer(const std::string& key) const {
  return static_cast<long long>(lookup(values, key, KeyType::kInt).num);
}
bool Config::flag(const std::string& key) const { return lookup(values, key, KeyType::kBool).flag; }
const std::string& Config::str(const std::string& key) const {
  return lookup(values, key, KeyType::kString).str;
}
const std::vector<double>& Config::list(const std::string& key) const {
  return lookup(values, key, KeyType::kFloatList).list;
}
const std::vector<TableRow>& Config::rows(const std::string& key) const {
  auto it = tables.find(key);
  if (it == tables.end())
    throw std::logic_error("rockcut: scene key " + key + " is not a list of tables");
  return it->second;
}
void Config::fail(const std::string& key, const std::string& why) const {
  fail_at(file, key, shown(values, key), why);
}

bool TableRow::has(const std::string& f) const {
  return std::find(given.begin(), given.end(), f) != given.end();
}
double TableRow::num(const std::string& f) const { return number(values, f); }
long long TableRow::integer(const std::string& f) const {
  return static_cast<long long>(lookup(values, f, KeyType::kInt).num);
}
bool TableRow::flag(const std::string& f) const { return lookup(values, f, KeyType::kBool).flag; }
const std::string& TableRow::str(const std::string& f) const {
  return lookup(values, f, KeyType::kString).str;
}
const std::vector<double>& TableRow::list(const std::string& f) const {
  return lookup(values, f, KeyType::kFloatList).list;
}
void TableRow::fail(const std::string& f, const std::string& why) const {
  fail_at(file, name + "." + f, shown(values, f), why);
}

}  // namespace rockcut
