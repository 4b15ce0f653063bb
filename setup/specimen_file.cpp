// rockcut: the specimen file (a cache of a generated packing): writing it, reading it back
// with every field checked, and deciding whether a cache on disk may stand in for a
// generation. File layout (docs/user/calibration.md):
//
//   rockcut-specimen 2
//   shape rectangle | circle
//   seed N
//   <key> <value>          the spec and the report, 17 significant digits
//   recipe_hash <16 hex>   hash of the spec and seed that made it (specimen_recipe_hash)
//   discs N
//   x y r                  N lines [m]
//   end <16 hex>           hash of the N disc lines as written
#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/read_file.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

namespace {

// Bumped whenever make_specimen's algorithm changes, so that caches made by the old
// one no longer match any recipe and are rebuilt (2: the kick averaged over a changed
// step, under the packing's relaxation).
constexpr int kGeneratorVersion = 2;
constexpr const char* kHeader2 = "rockcut-specimen 2";
constexpr const char* kHeader1 = "rockcut-specimen 1";
// A disc line is at least "0 0 1\n".
constexpr size_t kMinDiscLine = 6;

std::string hex(uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Incremental FNV-1a over bytes, for the disc lines.
struct Fnv {
  uint64_t h = 0xcbf29ce484222325ull;
  void add(const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  }
};

}  // namespace

uint64_t specimen_recipe_hash(const SpecimenSpec& p, uint64_t seed) {
  std::string s = "generator " + std::to_string(kGeneratorVersion) + " seed " +
                  std::to_string(seed) + " shape " +
                  (p.shape == SpecimenShape::kCircle ? "circle" : "rectangle");
  for (double v : {p.x0, p.y0, p.width, p.height, p.diameter, p.rmin, p.rmax, p.porosity, p.density,
                   p.kn, p.stress_level, p.ubf_ratio, p.gap_tol})
    s += " " + g17(v);
  s += " " + std::to_string(p.max_cycles);
  Fnv h;
  h.add(s);
  return h.h;
}

std::string specimen_text(const Specimen& s) {
  const SpecimenSpec& p = s.spec;
  const SpecimenReport& r = s.report;
  std::string f;
  auto kv = [&](const char* key, double v) { f += std::string(key) + " " + g17(v) + "\n"; };
  f += std::string(kHeader2) + "\n";
  f += std::string("shape ") + (p.shape == SpecimenShape::kCircle ? "circle" : "rectangle") + "\n";
  f += "seed " + std::to_string(s.seed) + "\n";
  kv("x0", p.x0);
  kv("y0", p.y0);
  kv("width", p.width);
  kv("height", p.height);
  kv("diameter", p.diameter);
  kv("rmin", p.rmin);
  kv("rmax", p.rmax);
  kv("porosity_target", p.porosity);
  kv("density", p.density);
  kv("kn_generation", p.kn);
  kv("stress_level", p.stress_level);
  kv("ubf_target", p.ubf_ratio);
  kv("gap_tol", p.gap_tol);
  kv("max_cycles", p.max_cycles);
  kv("porosity", r.porosity);
  kv("coordination", r.coordination);
  kv("residual_stress", r.residual_stress);
  kv("ubf_ratio", r.ubf_ratio);
  kv("ubf_cycled", r.ubf_cycled);
  kv("cycling_capped", r.cycling_capped);
  kv("cycles", r.cycles);
  kv("floaters_grown", r.floaters_grown);
  kv("floaters_removed", r.floaters_removed);
  kv("seconds", r.seconds);
  f += "recipe_hash " + hex(specimen_recipe_hash(p, s.seed)) + "\n";
  f += "discs " + std::to_string(s.size()) + "\n";
  Fnv h;
  for (size_t k = 0; k < s.size(); ++k) {
    const std::string line = g17(s.x[k]) + " " + g17(s.y[k]) + " " + g17(s.r[k]) + "\n";
    h.add(line);
    f += line;
  }
  f += "end " + hex(h.h) + "\n";
  return f;
}

void save_specimen(const Specimen& s, const std::string& path) {
  write_file_atomic(path, specimen_text(s));
}

namespace {

// Reads the file line by line, naming the file and the line in every error.
struct Reader {
  const std::string& path;
  const std::string& text;
  size_t at = 0;
  int line_no = 0;

  bool next(std::string& line) {
    if (at >= text.size()) return false;
    size_t nl = text.find('\n', at);
    if (nl == std::string::npos) nl = text.size();
    line = text.substr(at, nl - at);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    at = nl + 1;
    ++line_no;
    return true;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + why);
  }
};

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

// The "key value" header lines: every key known, none twice.
void read_header_value(Specimen& s, const std::string& key, const std::string& val, Reader& in) {
  if (key == "shape") {
    if (val != "rectangle" && val != "circle")
      in.fail("shape must be rectangle or circle, not '" + val + "'");
    s.spec.shape = val == "circle" ? SpecimenShape::kCircle : SpecimenShape::kRectangle;
    return;
  }
  if (key == "seed") {
    char* end = nullptr;
    errno = 0;
    s.seed = std::strtoull(val.c_str(), &end, 10);
    if (val.empty() || *end || errno || val[0] == '-') in.fail("bad seed '" + val + "'");
    return;
  }
  double v;
  if (!parse_number(val, v)) in.fail("bad number '" + val + "' for " + key);
  SpecimenSpec& p = s.spec;
  SpecimenReport& r = s.report;
  struct Slot {
    const char* key;
    double* d;
    int* i;
  };
  const Slot slots[] = {{"x0", &p.x0, nullptr},
                        {"y0", &p.y0, nullptr},
                        {"width", &p.width, nullptr},
                        {"height", &p.height, nullptr},
                        {"diameter", &p.diameter, nullptr},
                        {"rmin", &p.rmin, nullptr},
                        {"rmax", &p.rmax, nullptr},
                        {"porosity_target", &p.porosity, nullptr},
                        {"density", &p.density, nullptr},
                        {"kn_generation", &p.kn, nullptr},
                        {"stress_level", &p.stress_level, nullptr},
                        {"ubf_target", &p.ubf_ratio, nullptr},
                        {"gap_tol", &p.gap_tol, nullptr},
                        {"max_cycles", nullptr, &p.max_cycles},
                        {"porosity", &r.porosity, nullptr},
                        {"coordination", &r.coordination, nullptr},
                        {"residual_stress", &r.residual_stress, nullptr},
                        {"ubf_ratio", &r.ubf_ratio, nullptr},
                        {"ubf_cycled", &r.ubf_cycled, nullptr},
                        {"cycling_capped", nullptr, &r.cycling_capped},
                        {"cycles", nullptr, &r.cycles},
                        {"floaters_grown", nullptr, &r.floaters_grown},
                        {"floaters_removed", nullptr, &r.floaters_removed},
                        {"seconds", &r.seconds, nullptr}};
  for (const Slot& sl : slots)
    if (key == sl.key) {
      if (sl.d) {
        *sl.d = v;
      } else {
        if (v != std::floor(v) || std::fabs(v) > 2e9) in.fail(key + " must be an integer");
        *sl.i = int(v);
      }
      return;
    }
  in.fail("unknown key '" + key + "'");
}

// One "x y r" line: exactly three finite numbers.
void read_disc(Specimen& s, size_t k, const std::string& line, Reader& in) {
  std::istringstream ls(line);
  std::string a, b, c, extra;
  ls >> a >> b >> c;
  double v[3];
  if (!parse_number(a, v[0]) || !parse_number(b, v[1]) || !parse_number(c, v[2]) || (ls >> extra))
    in.fail("disc " + std::to_string(k + 1) + ": want three numbers 'x y r', got '" + line + "'");
  s.x[k] = v[0];
  s.y[k] = v[1];
  s.r[k] = v[2];
}

}  // namespace

Specimen load_specimen(const std::string& path) {
  // A specimen of 10^7 discs is ~600 MB of text; anything larger is not a cache we wrote.
  return parse_specimen(read_input_file(path, size_t{1} << 30, "specimen file"), path);
}

namespace {

// The header lines up to "discs N": every key known, none twice, the spec's all there.
// Returns N.
uint64_t read_header(Specimen& s, Reader& in, bool v2) {
  std::vector<std::string> seen;
  std::string line;
  while (in.next(line)) {
    std::istringstream ls(line);
    std::string key, val, extra;
    ls >> key >> val;
    if (key.empty()) in.fail("empty line in the header");
    if (ls >> extra) in.fail("'" + key + "': one value expected, found more");
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      in.fail("'" + key + "' appears twice");
    seen.push_back(key);
    char* end = nullptr;
    if (key == "discs") {
      errno = 0;
      const uint64_t n = std::strtoull(val.c_str(), &end, 10);
      if (val.empty() || *end || errno || val[0] == '-') in.fail("bad disc count '" + val + "'");
      for (const char* k : {"shape", "seed", "x0", "y0", "width", "height", "diameter", "rmin",
                            "rmax", "porosity_target", "density", "kn_generation"})
        if (std::find(seen.begin(), seen.end(), k) == seen.end())
          in.fail("the header lacks '" + std::string(k) + "'");
      if (v2 && !s.recipe_hash) in.fail("the header lacks 'recipe_hash'");
      return n;
    }
    if (key == "recipe_hash") {
      s.recipe_hash = std::strtoull(val.c_str(), &end, 16);
      if (val.size() != 16 || *end) in.fail("bad recipe_hash '" + val + "'");
    } else {
      read_header_value(s, key, val, in);
    }
  }
  throw std::runtime_error(in.path + ": missing 'discs' line (truncated?)");
}

// The n disc lines, then (version 2) the "end" line with their hash, then nothing.
void read_discs(Specimen& s, uint64_t n, Reader& in, bool v2) {
  if (n == 0) in.fail("the specimen holds no discs");
  // Checked before any allocation: a count the file cannot hold is refused, not tried.
  const uint64_t room = (in.text.size() - std::min(in.at, in.text.size())) / kMinDiscLine;
  if (n > room)
    in.fail("claims " + std::to_string(n) + " discs, but the rest of the file holds at most " +
            std::to_string(room) + " disc lines (truncated or damaged)");
  s.x.resize(n);
  s.y.resize(n);
  s.r.resize(n);
  Fnv h;
  std::string line;
  for (size_t k = 0; k < n; ++k) {
    if (!in.next(line))
      throw std::runtime_error(in.path + ": holds " + std::to_string(k) +
                               " disc lines, its header says " + std::to_string(n) +
                               " (truncated)");
    read_disc(s, k, line, in);
    h.add(line + "\n");
  }
  if (v2) {
    if (!in.next(line) || line.rfind("end ", 0) != 0)
      throw std::runtime_error(in.path + ": no 'end' line after the " + std::to_string(n) +
                               " discs (truncated, or more discs than the header says)");
    if (line != "end " + hex(h.h))
      in.fail("the disc lines do not match their hash (the file was changed after it was written)");
  }
  while (in.next(line))
    if (line.find_first_not_of(" \t") != std::string::npos)
      in.fail("trailing data after the " + std::to_string(n) + " discs");
}

}  // namespace

Specimen parse_specimen(const std::string& text, const std::string& path) {
  Reader in{path, text};
  std::string line;
  if (!in.next(line) || (line != kHeader2 && line != kHeader1))
    throw std::runtime_error(path + ":1: not a rockcut specimen file (no '" + kHeader2 + "' line)");
  const bool v2 = line == kHeader2;
  Specimen s;
  read_discs(s, read_header(s, in, v2), in, v2);
  check_specimen(s, path);
  SpecimenReport& rep = s.report;
  rep.discs = s.size();
  rep.rmin = 1e300;
  rep.rmax = 0.0;
  double rsum = 0.0;
  for (double r : s.r) {
    rsum += r;
    rep.rmin = std::min(rep.rmin, r);
    rep.rmax = std::max(rep.rmax, r);
  }
  rep.rmean = rsum / double(s.size());
  return s;
}

void check_specimen(const Specimen& s, const std::string& where) {
  const SpecimenSpec& p = s.spec;
  auto bad = [&](const std::string& why) { throw std::runtime_error(where + ": " + why); };
  auto positive = [&](const char* key, double v) {
    if (!(std::isfinite(v) && v > 0))
      bad("'" + std::string(key) + "' = " + g17(v) + " is not positive");
  };
  positive("rmin", p.rmin);
  positive("rmax", p.rmax);
  positive("density", p.density);
  positive("kn_generation", p.kn);
  if (p.rmax < p.rmin) bad("rmax " + g17(p.rmax) + " is below rmin " + g17(p.rmin));
  if (!(p.porosity > 0 && p.porosity < 0.5))
    bad("porosity_target " + g17(p.porosity) + " is outside (0, 0.5)");
  const bool circle = p.shape == SpecimenShape::kCircle;
  if (circle) {
    positive("diameter", p.diameter);
  } else {
    positive("width", p.width);
    positive("height", p.height);
  }
  if (s.x.size() != s.y.size() || s.x.size() != s.r.size()) bad("x, y and r differ in length");
  if (s.size() == 0) bad("the specimen holds no discs");
  // Relaxation shrinks every radius by a few per cent; a floater grows by at most 30 % in
  // each of three rounds and 2 % in each of eight passes, 1.3^3 x 1.02^8 < 2.6
  // (setup/specimen.cpp): outside these bounds no generation of the recipe put a disc.
  const double r_lo = 0.5 * p.rmin, r_hi = 2.6 * p.rmax;
  double solid = 0.0;
  for (size_t k = 0; k < s.size(); ++k) {
    const std::string disc = "disc " + std::to_string(k + 1) + " (x " + g17(s.x[k]) + ", y " +
                             g17(s.y[k]) + ", r " + g17(s.r[k]) + ")";
    if (!(std::isfinite(s.x[k]) && std::isfinite(s.y[k]))) bad(disc + ": position not finite");
    if (!(s.r[k] >= r_lo && s.r[k] <= r_hi))
      bad(disc + ": radius outside [" + g17(r_lo) + ", " + g17(r_hi) +
          "], the range the recipe's rmin and rmax allow");
    // The disc may cross the box only by a fraction of its radius (an overlap with a wall).
    const double slack = 0.5 * s.r[k];
    const bool inside =
        circle ? std::hypot(s.x[k] - p.x0, s.y[k] - p.y0) + s.r[k] <= 0.5 * p.diameter + slack
               : s.x[k] - s.r[k] >= p.x0 - slack && s.x[k] + s.r[k] <= p.x0 + p.width + slack &&
                     s.y[k] - s.r[k] >= p.y0 - slack && s.y[k] + s.r[k] <= p.y0 + p.height + slack;
    if (!inside) bad(disc + ": outside the specimen's box");
    solid += M_PI * s.r[k] * s.r[k];
  }
  const double area = circle ? 0.25 * M_PI * p.diameter * p.diameter : p.width * p.height;
  const double porosity = 1.0 - solid / area;
  // Generation ends within a few hundredths of its target (docs/user/calibration.md: 0.17 for
  // 0.16); far from it, the discs are not the packing the header describes.
  if (std::fabs(porosity - p.porosity) > 0.08)
    bad("the discs leave a porosity of " + g17(porosity) + ", far from the target " +
        g17(p.porosity) + " (discs missing, added or resized)");
}

bool load_specimen_cache(const std::string& path, const SpecimenSpec& spec, uint64_t seed,
                         Specimen& out, std::string& why) {
  Specimen s;
  try {
    s = load_specimen(path);
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
  if (!s.recipe_hash) {
    why = path + ": written by an older rockcut (no recipe hash)";
    return false;
  }
  const uint64_t want = specimen_recipe_hash(spec, seed);
  if (specimen_recipe_hash(s.spec, s.seed) != s.recipe_hash) {
    why = path + ": its header does not match its recipe hash (edited)";
    return false;
  }
  if (s.recipe_hash != want) {
    why = path +
          ": made with another recipe (seed, size, radii, porosity, density or generation "
          "settings)";
    return false;
  }
  out = std::move(s);
  return true;
}

}  // namespace rockcut
