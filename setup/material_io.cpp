// rockcut: material files (TOML) with checked keys, types and ranges.
#include "setup/material_io.hpp"

#include <sys/stat.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/read_file.hpp"

namespace rockcut {
namespace {

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw std::runtime_error(file + ": key '" + key + "': " + what);
}

std::string show(const toml::node& n) {
  std::ostringstream o;
  if (n.is_table()) return "a table";
  if (n.is_array()) return "an array";
  n.visit([&](auto&& v) { o << v; });
  return o.str();
}

// A number in [lo, hi] (integers accepted as numbers).
double number(const std::string& file, const std::string& key, const toml::node& n, double lo,
              double hi) {
  double v;
  if (auto d = n.value_exact<double>())
    v = *d;
  else if (auto i = n.value_exact<int64_t>())
    v = double(*i);
  else
    fail(file, key, "expected a number, got " + show(n));
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream o;
    o << "value " << show(n) << " out of range [" << lo << ", " << hi << "]";
    fail(file, key, o.str());
  }
  return v;
}

using Setter = std::function<void(const toml::node&)>;

// Applies each key of a table through its setter; an unknown key is an error.
void apply(const std::string& file, const std::string& prefix, const toml::table& t,
           const std::map<std::string, Setter>& setters, const std::vector<std::string>& tables) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    bool is_sub = false;
    for (const auto& s : tables) is_sub |= s == key;
    if (is_sub) continue;
    auto it = setters.find(key);
    if (it == setters.end()) fail(file, prefix + key, "unknown key (value " + show(v) + ")");
    it->second(v);
  }
}

}  // namespace

Material load_material(const std::string& path, SpecimenSpec* spec_out,
                       CalibrationRecord* rec_out) {
  return parse_material(read_input_file(path, kMaxSceneBytes, "material file"), path, spec_out,
                        rec_out);
}

Material parse_material(const std::string& raw, const std::string& path, SpecimenSpec* spec_out,
                        CalibrationRecord* rec_out) {
  // The scene parser's guards: nothing odd reaches toml++.
  const std::string text = strip_utf8_bom(raw);
  guard_toml(text, path);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << path << ":" << e.source().begin.line << ": " << e.description();
    throw std::runtime_error(o.str());
  }
  Material m;
  double ratio = 2.5;
  bool have_kn = false;
  const std::string& f = path;
  auto num = [&](const char* key, double& dst, double lo, double hi) {
    return Setter([&, key, lo, hi](const toml::node& n) { dst = number(f, key, n, lo, hi); });
  };
  std::map<std::string, Setter> top = {
      {"name",
       [&](const toml::node& n) {
         auto s = n.value_exact<std::string>();
         if (!s || s->empty()) fail(f, "name", "expected a non-empty string, got " + show(n));
         m.name = *s;
       }},
      {"density_kg_m3", num("density_kg_m3", m.density, 1.0, 1e5)},
      {"kn_N_per_m", Setter([&](const toml::node& n) {
         m.kn = number(f, "kn_N_per_m", n, 1.0, 1e16);
         have_kn = true;
       })},
      {"kn_over_ks", num("kn_over_ks", ratio, 0.1, 1e3)},
      {"friction", num("friction", m.mu, 0.0, 10.0)},
      {"bond",
       [&](const toml::node& n) {
         auto s = n.value_exact<std::string>();
         if (!s || (*s != "contact" && *s != "parallel" && *s != "none"))
           fail(f, "bond", "expected \"contact\", \"parallel\" or \"none\", got " + show(n));
         m.bond = *s == "contact" ? BondModel::kContact
                                  : (*s == "parallel" ? BondModel::kParallel : BondModel::kNone);
       }},
      {"tn_mean_N", num("tn_mean_N", m.tn_mean, 0.0, 1e12)},
      {"tn_std_N", num("tn_std_N", m.tn_std, 0.0, 1e12)},
      {"ts_mean_N", num("ts_mean_N", m.ts_mean, 0.0, 1e12)},
      {"ts_std_N", num("ts_std_N", m.ts_std, 0.0, 1e12)},
      {"pb_lambda", num("pb_lambda", m.pb_lambda, 0.01, 10.0)},
      {"pb_kn_Pa_per_m", num("pb_kn_Pa_per_m", m.pb_kn, 0.0, 1e20)},
      {"pb_ks_Pa_per_m", num("pb_ks_Pa_per_m", m.pb_ks, 0.0, 1e20)},
      {"pb_tn_mean_Pa", num("pb_tn_mean_Pa", m.pb_tn_mean, 0.0, 1e12)},
      {"pb_tn_std_Pa", num("pb_tn_std_Pa", m.pb_tn_std, 0.0, 1e12)},
      {"pb_ts_mean_Pa", num("pb_ts_mean_Pa", m.pb_ts_mean, 0.0, 1e12)},
      {"pb_ts_std_Pa", num("pb_ts_std_Pa", m.pb_ts_std, 0.0, 1e12)},
  };
  apply(f, "", root, top, {"specimen", "calibration"});
  if (!have_kn) fail(f, "kn_N_per_m", "missing (the particle normal stiffness is required)");
  m.ks = m.kn / ratio;
  if (m.bond == BondModel::kContact && !(m.tn_mean > 0.0 && m.ts_mean > 0.0))
    fail(f, "tn_mean_N", "a contact bond needs positive tn_mean_N and ts_mean_N");
  if (m.bond == BondModel::kParallel)
    for (const auto& [key, v] : {std::pair<const char*, double>{"pb_kn_Pa_per_m", m.pb_kn},
                                 {"pb_ks_Pa_per_m", m.pb_ks},
                                 {"pb_tn_mean_Pa", m.pb_tn_mean},
                                 {"pb_ts_mean_Pa", m.pb_ts_mean}})
      if (!(v > 0.0)) fail(f, key, "a parallel bond needs it positive (missing?)");

  SpecimenSpec spec;
  double rmin_mm = spec.rmin * 1e3, rmax_mm = spec.rmax * 1e3, w_mm = spec.width * 1e3,
         h_mm = spec.height * 1e3, d_mm = spec.diameter * 1e3;
  if (auto* t = root["specimen"].as_table()) {
    std::map<std::string, Setter> ss = {
        {"rmin_mm", num("specimen.rmin_mm", rmin_mm, 1e-3, 1e3)},
        {"rmax_mm", num("specimen.rmax_mm", rmax_mm, 1e-3, 1e3)},
        {"porosity", num("specimen.porosity", spec.porosity, 0.01, 0.5)},
        {"width_mm", num("specimen.width_mm", w_mm, 0.1, 1e5)},
        {"height_mm", num("specimen.height_mm", h_mm, 0.1, 1e5)},
        {"brazilian_diameter_mm", num("specimen.brazilian_diameter_mm", d_mm, 0.1, 1e5)},
        {"generation_kn_N_per_m", num("specimen.generation_kn_N_per_m", spec.kn, 1.0, 1e16)},
    };
    apply(f, "specimen.", *t, ss, {});
  } else if (root.contains("specimen")) {
    fail(f, "specimen", "expected a table");
  }
  if (rmax_mm < rmin_mm) fail(f, "specimen.rmax_mm", "smaller than rmin_mm");
  spec.rmin = rmin_mm * 1e-3;
  spec.rmax = rmax_mm * 1e-3;
  spec.width = w_mm * 1e-3;
  spec.height = h_mm * 1e-3;
  spec.diameter = d_mm * 1e-3;
  spec.density = m.density;
  if (spec_out) *spec_out = spec;

  CalibrationRecord rec;
  if (auto* t = root["calibration"].as_table()) {
    rec.present = true;
    double seeds = 0, iters = 0;
    std::map<std::string, Setter> cs = {
        {"target_ucs_MPa", num("calibration.target_ucs_MPa", rec.target_ucs_MPa, 0, 1e5)},
        {"target_tensile_MPa",
         num("calibration.target_tensile_MPa", rec.target_tensile_MPa, 0, 1e5)},
        {"target_E_GPa", num("calibration.target_E_GPa", rec.target_E_GPa, 0, 1e5)},
        {"target_poisson", num("calibration.target_poisson", rec.target_poisson, -1, 0.5)},
        {"ucs_MPa", num("calibration.ucs_MPa", rec.ucs_MPa, 0, 1e5)},
        {"ucs_spread_MPa", num("calibration.ucs_spread_MPa", rec.ucs_spread_MPa, 0, 1e5)},
        {"tensile_MPa", num("calibration.tensile_MPa", rec.tensile_MPa, 0, 1e5)},
        {"tensile_spread_MPa",
         num("calibration.tensile_spread_MPa", rec.tensile_spread_MPa, 0, 1e5)},
        {"E_GPa", num("calibration.E_GPa", rec.E_GPa, 0, 1e5)},
        {"E_spread_GPa", num("calibration.E_spread_GPa", rec.E_spread_GPa, 0, 1e5)},
        {"poisson", num("calibration.poisson", rec.poisson, -1, 1)},
        {"poisson_spread", num("calibration.poisson_spread", rec.poisson_spread, 0, 1)},
        {"seeds", num("calibration.seeds", seeds, 0, 1e6)},
        {"iterations", num("calibration.iterations", iters, 0, 1e6)},
        {"seconds", num("calibration.seconds", rec.seconds, 0, 1e9)},
        {"platen_speed_m_per_s",
         num("calibration.platen_speed_m_per_s", rec.platen_speed_m_per_s, 0, 1e3)},
    };
    apply(f, "calibration.", *t, cs, {});
    rec.seeds = int(seeds);
    rec.iterations = int(iters);
  } else if (root.contains("calibration")) {
    fail(f, "calibration", "expected a table");
  }
  if (rec_out) *rec_out = rec;
  return m;
}

void save_material(const std::string& path, const Material& m, const SpecimenSpec& spec,
                   const CalibrationRecord* rec) {
  std::ostringstream o;
  char b[160];
  auto kv = [&](const char* key, double v, const char* comment) {
    std::snprintf(b, sizeof b, "%s = %.10g%s%s\n", key, v, comment[0] ? "    # " : "", comment);
    std::string line(b);
    // TOML wants a float to look like one.
    const size_t eq = line.find(" = ") + 3;
    const size_t end = line.find_first_of(" \n", eq);
    const std::string val = line.substr(eq, end - eq);
    if (val.find_first_of(".eEn") == std::string::npos) line.insert(end, ".0");
    o << line;
  };
  o << "# rockcut material: micro parameters of the contact-bonded disc model\n";
  o << "name = \"" << m.name << "\"\n";
  kv("density_kg_m3", m.density, "");
  kv("kn_N_per_m", m.kn, "particle normal stiffness");
  kv("kn_over_ks", m.kn / m.ks, "particle normal / shear stiffness");
  kv("friction", m.mu, "");
  o << "bond = \""
    << (m.bond == BondModel::kContact    ? "contact"
        : m.bond == BondModel::kParallel ? "parallel"
                                         : "none")
    << "\"\n";
  kv("tn_mean_N", m.tn_mean, "contact bond normal strength, per thickness t");
  kv("tn_std_N", m.tn_std, "");
  kv("ts_mean_N", m.ts_mean, "contact bond shear strength");
  kv("ts_std_N", m.ts_std, "");
  if (m.bond == BondModel::kParallel) {
    kv("pb_lambda", m.pb_lambda, "");
    kv("pb_kn_Pa_per_m", m.pb_kn, "");
    kv("pb_ks_Pa_per_m", m.pb_ks, "");
    kv("pb_tn_mean_Pa", m.pb_tn_mean, "");
    kv("pb_tn_std_Pa", m.pb_tn_std, "");
    kv("pb_ts_mean_Pa", m.pb_ts_mean, "");
    kv("pb_ts_std_Pa", m.pb_ts_std, "");
  }
  o << "\n[specimen]    # the packing the micro parameters were calibrated on\n";
  kv("rmin_mm", spec.rmin * 1e3, "");
  kv("rmax_mm", spec.rmax * 1e3, "");
  kv("porosity", spec.porosity, "target porosity of the generation");
  kv("width_mm", spec.width * 1e3, "UCS specimen");
  kv("height_mm", spec.height * 1e3, "");
  kv("brazilian_diameter_mm", spec.diameter * 1e3, "");
  kv("generation_kn_N_per_m", spec.kn, "particle stiffness of the generation cycles");
  if (rec && rec->present) {
    o << "\n[calibration] # achieved (mean and spread over seeds), for the record\n";
    kv("target_ucs_MPa", rec->target_ucs_MPa, "");
    kv("target_tensile_MPa", rec->target_tensile_MPa, "");
    kv("target_E_GPa", rec->target_E_GPa, "");
    kv("target_poisson", rec->target_poisson, "");
    kv("ucs_MPa", rec->ucs_MPa, "");
    kv("ucs_spread_MPa", rec->ucs_spread_MPa, "");
    kv("tensile_MPa", rec->tensile_MPa, "");
    kv("tensile_spread_MPa", rec->tensile_spread_MPa, "");
    kv("E_GPa", rec->E_GPa, "");
    kv("E_spread_GPa", rec->E_spread_GPa, "");
    kv("poisson", rec->poisson, "");
    kv("poisson_spread", rec->poisson_spread, "");
    kv("seeds", rec->seeds, "");
    kv("iterations", rec->iterations, "");
    kv("seconds", rec->seconds, "");
    kv("platen_speed_m_per_s", rec->platen_speed_m_per_s, "");
  }
  write_file_atomic(path, o.str());
}

std::string find_material(const std::string& name) {
  const std::string file =
      name.size() > 5 && name.substr(name.size() - 5) == ".toml" ? name : name + ".toml";
  std::vector<std::string> dirs = {"materials"};
  if (const char* env = std::getenv("ROCKCUT_MATERIALS")) dirs.push_back(env);
#ifdef ROCKCUT_SOURCE_DIR
  dirs.push_back(std::string(ROCKCUT_SOURCE_DIR) + "/materials");
#endif
  std::string tried;
  for (const auto& d : dirs) {
    const std::string p = d + "/" + file;
    struct stat st;
    if (stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return p;
    tried += (tried.empty() ? "" : ", ") + p;
  }
  throw std::runtime_error("material '" + name + "' not found (tried " + tried + ")");
}

}  // namespace rockcut
