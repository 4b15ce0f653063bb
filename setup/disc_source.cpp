// rockcut: discs from CSV files and from a frame of a results file.
#include "setup/disc_source.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/csv_table.hpp"
#include "io/results_h5.hpp"

namespace rockcut {

uint8_t parse_fixity(const std::string& text) {
  if (text.empty() || text == "none") return kFree;
  if (text == "all") return kFixAll;
  uint8_t f = kFree;
  for (char c : text) {
    const uint8_t bit = c == 'x' ? kFixX : c == 'y' ? kFixY : c == 'r' ? kFixRot : 0;
    if (!bit || (f & bit))
      throw std::invalid_argument("fixity '" + text +
                                  "': expected the letters x, y, r (each once), all or none");
    f |= bit;
  }
  return f;
}

std::string fixity_text(uint8_t fix) {
  if (fix == kFree) return "none";
  std::string s;
  if (fix & kFixX) s += 'x';
  if (fix & kFixY) s += 'y';
  if (fix & kFixRot) s += 'r';
  return s;
}

namespace {

// A length in metres from NAME_m or NAME_mm, whichever the file has (exactly one).
double length(const CsvTable& csv, size_t r, const std::string& name) {
  const bool m = csv.has(name + "_m"), mm = csv.has(name + "_mm");
  if (m == mm)
    throw std::runtime_error(csv.path() + ": needs exactly one of the columns " + name + "_m, " +
                             name + "_mm");
  return m ? csv.number(r, name + "_m") : 1e-3 * csv.number(r, name + "_mm");
}

}  // namespace

std::vector<DiscRecord> read_disc_csv(const std::string& path) {
  const CsvTable csv(path, {"id", "x_m", "x_mm", "y_m", "y_mm", "r_m", "r_mm", "vx_m_s", "vy_m_s",
                            "spin_rad_s", "material", "fix"});
  std::vector<DiscRecord> out;
  for (size_t r = 0; r < csv.rows(); ++r) {
    DiscRecord d;
    d.id = csv.has("id") ? csv.id(r, "id") : uint32_t(r + 1);
    d.x = length(csv, r, "x");
    d.y = length(csv, r, "y");
    d.r = length(csv, r, "r");
    if (!(d.r > 0)) csv.fail(r, csv.has("r_m") ? "r_m" : "r_mm", "radius <= 0");
    if (csv.has("vx_m_s")) d.vx = csv.number(r, "vx_m_s");
    if (csv.has("vy_m_s")) d.vy = csv.number(r, "vy_m_s");
    if (csv.has("spin_rad_s")) d.w = csv.number(r, "spin_rad_s");
    if (csv.has("material")) d.material = csv.text(r, "material");
    if (csv.has("fix")) {
      try {
        d.fix = parse_fixity(csv.text(r, "fix"));
      } catch (const std::invalid_argument& e) {
        csv.fail(r, "fix", e.what());
      }
    }
    out.push_back(d);
  }
  if (out.empty()) throw std::runtime_error(path + ": no discs");
  return out;
}

std::vector<BondRecord> read_bond_csv(const std::string& path) {
  const CsvTable csv(path, {"id_a", "id_b", "tn", "ts"});
  if (!csv.has("id_a") || !csv.has("id_b"))
    throw std::runtime_error(path + ": needs the columns id_a and id_b");
  if (csv.has("tn") != csv.has("ts"))
    throw std::runtime_error(path + ": give both strength columns tn and ts, or neither");
  std::vector<BondRecord> out;
  for (size_t r = 0; r < csv.rows(); ++r) {
    BondRecord b;
    b.a = csv.id(r, "id_a");
    b.b = csv.id(r, "id_b");
    if (b.a == b.b) csv.fail(r, "id_b", "a disc cannot be bonded to itself");
    if (csv.has("tn")) {
      b.tn = csv.number(r, "tn");
      b.ts = csv.number(r, "ts");
      if (!(b.tn > 0 && b.ts > 0)) csv.fail(r, "tn", "strengths must be > 0");
    }
    out.push_back(b);
  }
  return out;
}

ResultsState read_results_state(const std::string& path, long frame) {
  const ResultsReader rd(path);
  if (rd.frames() == 0) throw std::runtime_error("results file '" + path + "' has no frames");
  const long nf = long(rd.frames());
  const long k = frame < 0 ? nf + frame : frame;
  if (k < 0 || k >= nf)
    throw std::runtime_error("results file '" + path + "': frame " + std::to_string(frame) +
                             " requested, file has " + std::to_string(nf) + " (0.." +
                             std::to_string(nf - 1) + ", or -1 for the last)");
  const ResultsFrame fr = rd.frame(size_t(k));
  const std::vector<uint8_t> fix = rd.fixity();
  const std::vector<int32_t> mat = rd.material();
  const std::vector<std::string> names = rd.material_names();
  ResultsState st;
  st.step = fr.step;
  st.time = fr.time;
  st.frame = size_t(k);
  std::vector<char> present(fr.id.size(), 0);
  for (size_t s = 0; s < fr.id.size(); ++s) {
    if (!std::isfinite(fr.x[s])) continue;  // removed before this frame
    present[s] = 1;
    DiscRecord d;
    d.id = fr.id[s];
    d.x = fr.x[s];
    d.y = fr.y[s];
    d.r = fr.r[s];
    d.vx = fr.vx[s];
    d.vy = fr.vy[s];
    d.w = fr.w[s];
    d.fix = fix[s];
    if (mat[s] >= 0 && size_t(mat[s]) < names.size()) d.material = names[size_t(mat[s])];
    st.discs.push_back(d);
  }
  const BondState b = rd.bonds();
  st.bond_model = b.model;
  for (size_t q = 0; q < b.size(); ++q) {
    if (!fr.bond_intact[q] || b.i[q] >= present.size() || b.j[q] >= present.size()) continue;
    if (!present[b.i[q]] || !present[b.j[q]]) continue;
    st.bonds.push_back({fr.id[b.i[q]], fr.id[b.j[q]], b.tn[q], b.ts[q]});
  }
  return st;
}

}  // namespace rockcut
