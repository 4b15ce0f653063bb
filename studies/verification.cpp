// rockcut: the verification suite's runner: cases, variants, the table.
#include "studies/verification.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "drivers/discs_model.hpp"
#include "drivers/scene.hpp"
#include "studies/verification_checks.hpp"

namespace rockcut {
namespace {

namespace fs = std::filesystem;

const char* const kBegin = "<!-- verification table -->";
const char* const kEnd = "<!-- end of verification table -->";

struct Variant {
  std::vector<std::string> sets;
  std::map<std::string, double> tolerance;
};

struct CaseFile {
  std::string name, dir, check;
  CaseParams params;
  std::vector<Variant> variants;  // one without settings when the case has none
};

std::map<std::string, double> tolerances(const CaseParams& p, const toml::node* n) {
  std::map<std::string, double> out;
  if (!n) return out;
  const toml::table* t = n->as_table();
  if (!t) p.fail("tolerance must be a table of quantity = relative error");
  for (auto&& [k, v] : *t) {
    auto d = v.value<double>();
    if (!d || !(*d > 0)) p.fail("tolerance." + std::string(k.str()) + " must be a number > 0");
    out[std::string(k.str())] = *d;
  }
  return out;
}

CaseFile read_case(const fs::path& dir) {
  CaseFile c;
  c.name = dir.filename().string();
  c.dir = dir.string();
  c.params.file = (dir / "case.toml").string();
  toml::table t;
  try {
    t = toml::parse_file(c.params.file);
  } catch (const toml::parse_error& e) {
    c.params.fail(std::string(e.description()));
  }
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    if (key != "description" && key != "check" && key != "ids" && key != "group" &&
        key != "tolerance" && key != "variant")
      c.params.fail("unknown key '" + key + "'");
  }
  c.check = t["check"].value_or(std::string());
  if (!verification_checks().count(c.check)) c.params.fail("unknown check '" + c.check + "'");
  if (const toml::array* ids = t["ids"].as_array())
    for (const toml::node& v : *ids) c.params.ids.push_back(v.value_or(-1.0));
  c.params.group = t["group"].value_or(std::string());
  c.params.tolerance = tolerances(c.params, t.get("tolerance"));
  if (const toml::array* vs = t["variant"].as_array()) {
    for (const toml::node& vn : *vs) {
      const toml::table* vt = vn.as_table();
      if (!vt) c.params.fail("each [[variant]] must be a table");
      Variant v;
      if (const toml::array* sets = (*vt)["set"].as_array())
        for (const toml::node& s : *sets) v.sets.push_back(s.value_or(std::string()));
      v.tolerance = tolerances(c.params, vt->get("tolerance"));
      c.variants.push_back(v);
    }
  }
  if (c.variants.empty()) c.variants.push_back({});
  return c;
}

std::string variant_name(const CaseFile& c, const Variant& v) {
  std::string n = c.name;
  for (const std::string& s : v.sets) n += " " + s;
  return n;
}

std::vector<VerificationRow> run_case(const CaseFile& c, const VerificationOptions& o) {
  std::vector<VerificationRow> rows;
  for (size_t k = 0; k < c.variants.size(); ++k) {
    const Variant& v = c.variants[k];
    const Config cfg = load_config(c.dir + "/scene.toml", v.sets);
    RunOptions ro;
    ro.out_dir = o.out + "/" + c.name + (c.variants.size() > 1 ? "/" + std::to_string(k + 1) : "");
    ro.scene_path = c.dir + "/scene.toml";
    ro.quiet = true;
    fs::remove_all(ro.out_dir);
    if (run_scene(cfg, ro) != 0)
      throw std::runtime_error(c.name + ": the scene's run failed (" + ro.out_dir + ")");
    const Model start = build_discs_model(cfg);
    CaseParams p = c.params;
    for (const auto& [q, t] : v.tolerance) p.tolerance[q] = t;
    const CaseRun run{variant_name(c, v), ro.out_dir, &cfg, &start};
    for (VerificationRow& r : verification_checks().at(c.check)(p, run)) {
      if (!o.quiet)
        std::printf("%-40s %-22s expected %-12.6g measured %-12.6g error %.3g%%%s\n",
                    r.name.c_str(), r.quantity.c_str(), r.expected, r.measured, 100 * r.error,
                    r.tolerance <= 0 ? " (reported)"
                    : r.pass         ? ""
                                     : "  FAIL");
      rows.push_back(r);
    }
  }
  return rows;
}

std::string percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", 100 * f);
  return b;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5g", v);
  return b;
}

}  // namespace

void CaseParams::fail(const std::string& why) const { throw std::runtime_error(file + ": " + why); }

std::vector<VerificationRow> run_verification(const VerificationOptions& o) {
  if (!fs::is_directory(o.dir)) throw std::runtime_error(o.dir + ": no such folder");
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(o.dir))
    if (e.is_directory() && fs::exists(e.path() / "case.toml")) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  for (const std::string& want : o.cases)
    if (std::none_of(dirs.begin(), dirs.end(),
                     [&](const fs::path& d) { return d.filename() == want; }))
      throw std::runtime_error(o.dir + ": no case '" + want + "'");
  std::vector<VerificationRow> rows;
  for (const fs::path& d : dirs) {
    if (!o.cases.empty() &&
        std::find(o.cases.begin(), o.cases.end(), d.filename().string()) == o.cases.end())
      continue;
    const std::vector<VerificationRow> r = run_case(read_case(d), o);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  return rows;
}

std::string verification_table(const std::vector<VerificationRow>& rows) {
  std::ostringstream o;
  o << "| case | quantity | analytical value | expected | measured | error | tolerance | |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const VerificationRow& r : rows)
    o << "| " << r.name << " | " << r.quantity << " | " << r.formula << " | " << number(r.expected)
      << " | " << number(r.measured) << " | " << percent(r.error) << " | "
      << (r.tolerance > 0 ? percent(r.tolerance) : "reported") << " | "
      << (r.tolerance <= 0 ? ""
          : r.pass         ? "pass"
                           : "**FAIL**")
      << " |\n";
  return o.str();
}

std::string verification_table_of(const std::string& readme) {
  const size_t a = readme.find(kBegin), b = readme.find(kEnd);
  if (a == std::string::npos || b == std::string::npos || b < a) return "";
  const size_t start = readme.find('\n', a) + 1;
  return readme.substr(start, b - start);
}

std::string replace_verification_table(const std::string& readme, const std::string& table) {
  const size_t a = readme.find(kBegin), b = readme.find(kEnd);
  if (a == std::string::npos || b == std::string::npos || b < a)
    throw std::runtime_error(std::string("the README lacks the markers ") + kBegin + " and " +
                             kEnd);
  const size_t start = readme.find('\n', a) + 1;
  return readme.substr(0, start) + table + readme.substr(b);
}

}  // namespace rockcut
