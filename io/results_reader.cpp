// rockcut: reading results.h5 back, every shape and every index checked before use.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "io/h5file.hpp"
#include "io/results_h5.hpp"
#include "io/results_layout.hpp"

namespace rockcut {

using namespace results_layout;

ResultsReader::ResultsReader(const std::string& path)
    : file_(std::make_unique<h5::File>(h5::File::open_read(path))) {
  validate();
}

ResultsReader::~ResultsReader() = default;

void ResultsReader::validate() {
  h5::File& f = *file_;
  auto bad = [&](const std::string& what) {
    throw std::runtime_error("results file '" + f.path() + "': " + what);
  };
  if (!f.exists("/h5md/creator"))
    bad("no /h5md/creator group: not an H5MD file written by rockcut");
  std::string creator =
      f.has_attr("/h5md/creator", "name") ? f.attr_string("/h5md/creator", "name") : "";
  if (creator != "rockcut") bad("written by '" + creator + "', not by rockcut");
  if (!f.has_attr("/h5md", "version") ||
      f.attr_ints("/h5md", "version") != std::vector<int32_t>{1, 1})
    bad("H5MD version attribute missing or not [1, 1]");
  auto need = [&](const std::string& ds) -> h5::Dims {
    if (!f.is_dataset(ds)) bad("dataset " + ds + " missing (incomplete file?)");
    return f.shape(ds);
  };
  h5::Dims rad = need(kRock + "/radius");
  if (rad.size() != 1) bad(kRock + "/radius is not one-dimensional");
  n_ = rad[0];
  if (need(kRock + "/id") != h5::Dims{n_}) bad(kRock + "/id does not match radius in length");
  h5::Dims st = need(kRock + "/position/step");
  if (st.size() != 1) bad(kRock + "/position/step is not one-dimensional");
  const hsize_t nf = st[0];
  struct Elem {
    std::string g;
    h5::Dims frame;
  };
  const h5::Dims wshape = need("/walls/value");
  if (wshape.size() != 3) bad("/walls/value is not three-dimensional (frames, walls, columns)");
  const hsize_t nw = wshape[1];
  for (const Elem& e : {Elem{kRock + "/position", {n_, 2}}, Elem{kRock + "/velocity", {n_, 2}},
                        Elem{kRock + "/angular_velocity", {n_}}, Elem{kRock + "/speed", {n_}},
                        Elem{kRock + "/fragment_id", {n_}},
                        Elem{"/walls", {nw, static_cast<hsize_t>(kWallColumns)}}}) {
    h5::Dims v{nf};
    v.insert(v.end(), e.frame.begin(), e.frame.end());
    if (need(e.g + "/step") != h5::Dims{nf} || need(e.g + "/time") != h5::Dims{nf} ||
        need(e.g + "/value") != v)
      bad(e.g + ": step, time and value disagree in shape (" + std::to_string(nf) + " frames of " +
          std::to_string(n_) + " discs expected)");
  }
  h5::Dims nb = need("/bonds/i");
  for (const char* c : {"j", "tn", "ts", "intact", "break_step"})
    if (need(std::string("/bonds/") + c) != nb)
      bad(std::string("/bonds/") + c + " length differs from /bonds/i");
  need("/bonds/model");
  h5::Dims nc = need("/cracks/step");
  for (const char* c : kCrackCols)
    if (need(std::string("/cracks/") + c) != nc)
      bad(std::string("/cracks/") + c + " length differs");
  if (!f.has_attr("/parameters", "scene_toml") || !f.has_attr("/parameters", "seed"))
    bad("/parameters lacks the scene_toml or seed attribute");
  steps_ = f.read<int64_t>(kRock + "/position/step");
  times_ = f.read<double>(kRock + "/position/time");
  if (!f.exists("/observables/history")) bad("/observables/history group missing");
  std::vector<std::string> h = history_names();
  for (const auto& n : h)
    if (need("/observables/history/" + n) != need("/observables/history/" + h[0]))
      bad("history column '" + n + "' length differs from '" + h[0] + "'");
  // The line cells of results.xdmf (absent from files written before them).
  if (f.is_dataset("/lines/cracks/nodes") &&
      (f.shape("/lines/cracks/nodes") != h5::Dims{2 * nc.at(0), 2} ||
       need("/lines/cracks/connectivity") != h5::Dims{nc.at(0), 2}))
    bad("/lines/cracks/nodes or /lines/cracks/connectivity does not match the crack count");
  if (f.is_dataset("/lines/walls/nodes") && f.shape("/lines/walls/nodes").at(0) != nf)
    bad("/lines/walls/nodes does not have one row per frame");
  validate_values();
}

// The static data and the crack log, entry by entry: what render and info index with.
void ResultsReader::validate_values() const {
  h5::File& f = *file_;
  auto bad = [&](const std::string& what) {
    throw std::runtime_error("results file '" + f.path() + "': " + what);
  };
  auto at = [](const std::string& ds, size_t k) { return ds + "[" + std::to_string(k) + "]"; };
  const std::vector<double> r = f.read<double>(kRock + "/radius");
  for (size_t k = 0; k < r.size(); ++k)
    if (!(std::isfinite(r[k]) && r[k] > 0))
      bad(at(kRock + "/radius", k) + " = " + std::to_string(r[k]) + ": not a positive radius");
  const std::vector<uint32_t> id = f.read<uint32_t>(kRock + "/id");
  std::unordered_set<uint32_t> ids(id.size());
  for (size_t k = 0; k < id.size(); ++k)
    if (!ids.insert(id[k]).second) bad(at(kRock + "/id", k) + ": disc id repeated");
  for (size_t k = 0; k < steps_.size(); ++k)
    if (steps_[k] < 0 || (k > 0 && steps_[k] < steps_[k - 1]) || !std::isfinite(times_[k]))
      bad(at(kRock + "/position/step", k) + ": frame steps must increase, times be finite");
  const std::vector<int32_t> model = f.read<int32_t>("/bonds/model");
  if (model.size() != 1 || model[0] < 0 || model[0] > int32_t(BondModel::kParallel))
    bad("/bonds/model: expected one value 0, 1 or 2");
  const BondState b = bonds();
  for (size_t k = 0; k < b.size(); ++k) {
    if (b.i[k] >= n_ || b.j[k] >= n_ || b.i[k] == b.j[k])
      bad(at("/bonds/i, j", k) + " = " + std::to_string(b.i[k]) + ", " + std::to_string(b.j[k]) +
          ": not two of the " + std::to_string(n_) + " discs");
    if (b.intact[k] > 1 || b.break_step[k] < -1 || !std::isfinite(b.tn[k]) ||
        !std::isfinite(b.ts[k]))
      bad(at("/bonds", k) + ": intact not 0 or 1, break_step below -1 or a strength not finite");
  }
  const std::vector<int64_t> type = f.read<int64_t>("/cracks/type");
  const std::vector<int64_t> ci = f.read<int64_t>("/cracks/i"), cj = f.read<int64_t>("/cracks/j");
  for (size_t k = 0; k < type.size(); ++k) {
    if (type[k] != 0 && type[k] != 1) bad(at("/cracks/type", k) + ": not 0 (tensile) or 1 (shear)");
    if (ci[k] < 0 || cj[k] < 0 || uint64_t(ci[k]) >= n_ || uint64_t(cj[k]) >= n_)
      bad(at("/cracks/i, j", k) + ": not discs of the file");
  }
  for (const CrackEvent& c : cracks())
    for (double v : {c.time, c.x, c.y, c.angle, c.length, c.energy, c.penetration})
      if (!std::isfinite(v))
        bad("/cracks: a value of crack at step " + std::to_string(c.step) + " is not finite");
  const size_t groups = wall_group_names().size();
  if (groups == 0) bad("/walls: no group_names attribute");
}

std::vector<CrackEvent> ResultsReader::cracks() const {
  h5::File& f = *file_;
  auto i64 = [&](const char* c) { return f.read<int64_t>(std::string("/cracks/") + c); };
  auto dbl = [&](const char* c) { return f.read<double>(std::string("/cracks/") + c); };
  auto step = i64("step"), type = i64("type"), i = i64("i"), j = i64("j");
  auto t = dbl("time"), x = dbl("x"), y = dbl("y"), a = dbl("angle"), l = dbl("length"),
       e = dbl("energy"), p = dbl("penetration");
  std::vector<CrackEvent> out(step.size());
  for (size_t k = 0; k < out.size(); ++k)
    out[k] = CrackEvent{step[k],
                        t[k],
                        x[k],
                        y[k],
                        a[k],
                        l[k],
                        static_cast<CrackType>(type[k]),
                        static_cast<uint32_t>(i[k]),
                        static_cast<uint32_t>(j[k]),
                        e[k],
                        p[k]};
  return out;
}

BondState ResultsReader::bonds() const {
  h5::File& f = *file_;
  BondState b;
  b.i = f.read<uint32_t>("/bonds/i");
  b.j = f.read<uint32_t>("/bonds/j");
  b.tn = f.read<double>("/bonds/tn");
  b.ts = f.read<double>("/bonds/ts");
  b.intact = f.read<uint8_t>("/bonds/intact");
  b.break_step = f.read<int64_t>("/bonds/break_step");
  std::vector<int32_t> model = f.read<int32_t>("/bonds/model");
  b.model = model.empty() ? BondModel::kNone : static_cast<BondModel>(model[0]);
  return b;
}

void ResultsReader::frame_bad(size_t k, const std::string& what) const {
  throw std::runtime_error("results file '" + file_->path() + "': frame " + std::to_string(k) +
                           ": " + what);
}

// A disc present at the frame has finite state; one removed is marked so.
void ResultsReader::check_frame(const ResultsFrame& fr, size_t k) const {
  for (size_t s = 0; s < n_; ++s) {
    const int32_t frag = fr.fragment_id[s];
    if (frag < kFragmentRemoved)
      frame_bad(k, "disc slot " + std::to_string(s) + ": fragment_id " + std::to_string(frag) +
                       " is none of the documented values");
    if (frag == kFragmentRemoved) continue;
    if (!(std::isfinite(fr.x[s]) && std::isfinite(fr.y[s]) && std::isfinite(fr.vx[s]) &&
          std::isfinite(fr.vy[s]) && std::isfinite(fr.w[s])))
      frame_bad(k, "disc slot " + std::to_string(s) +
                       ": position or velocity not finite for a disc not marked removed");
  }
}

ResultsFrame ResultsReader::frame(size_t k) const {
  h5::File& f = *file_;
  if (k >= frames())
    throw std::runtime_error("results file '" + f.path() + "': frame " + std::to_string(k) +
                             " requested, file has " + std::to_string(frames()));
  ResultsFrame fr;
  fr.step = steps_[k];
  fr.time = times_[k];
  fr.id = f.read<uint32_t>(kRock + "/id");
  fr.r = f.read<double>(kRock + "/radius");
  std::vector<double> pos = f.read_frame<double>(kRock + "/position/value", k);
  std::vector<double> vel = f.read_frame<double>(kRock + "/velocity/value", k);
  fr.x.resize(n_);
  fr.y.resize(n_);
  fr.vx.resize(n_);
  fr.vy.resize(n_);
  for (size_t s = 0; s < n_; ++s) {
    fr.x[s] = pos[2 * s];
    fr.y[s] = pos[2 * s + 1];
    fr.vx[s] = vel[2 * s];
    fr.vy[s] = vel[2 * s + 1];
  }
  fr.w = f.read_frame<double>(kRock + "/angular_velocity/value", k);
  fr.fragment_id = f.read_frame<int32_t>(kRock + "/fragment_id/value", k);
  check_frame(fr, k);
  std::vector<double> wv = f.read_frame<double>("/walls/value", k);
  const size_t groups = wall_group_names().size();
  for (size_t r = 0; r + kWallColumns <= wv.size(); r += kWallColumns) {
    const double* c = &wv[r];
    for (int q = 0; q < kWallColumns; ++q)
      if (!std::isfinite(c[q]))
        frame_bad(k, "/walls/value: wall " + std::to_string(r / kWallColumns) +
                         " has a value that is not finite");
    if ((c[0] != 0 && c[0] != 1) || c[1] < 0 || c[1] >= double(groups) || c[1] != std::floor(c[1]))
      frame_bad(k, "/walls/value: wall " + std::to_string(r / kWallColumns) +
                       " has a shape other than 0 or 1, or a group not in group_names");
    Wall w;
    w.shape = static_cast<WallShape>(static_cast<int>(c[0]));
    w.group = static_cast<int>(c[1]);
    w.ax = c[2];
    w.ay = c[3];
    w.bx = c[4];
    w.by = c[5];
    w.cx = c[6];
    w.cy = c[7];
    w.rho = c[8];
    w.a0 = c[9];
    w.a1 = c[10];
    fr.walls.push_back(w);
  }
  for (const CrackEvent& e : cracks())
    if (e.step <= fr.step) fr.cracks.push_back(e);
  // A bond holds at this frame unless it broke at or before the frame's step.
  BondState b = bonds();
  fr.bond_intact.resize(b.size());
  for (size_t q = 0; q < b.size(); ++q)
    fr.bond_intact[q] = b.break_step[q] < 0 || b.break_step[q] > fr.step;
  return fr;
}

std::vector<uint8_t> ResultsReader::fixity() const {
  // Files from before the fixity dataset: every disc free.
  if (!file_->is_dataset(kRock + "/fixity")) return std::vector<uint8_t>(n_, 0);
  std::vector<uint8_t> f = file_->read<uint8_t>(kRock + "/fixity");
  if (f.size() != n_)
    throw std::runtime_error("results file '" + file_->path() + "': " + kRock +
                             "/fixity does not match radius in length");
  return f;
}

std::vector<int32_t> ResultsReader::material() const {
  std::vector<int32_t> m = file_->read<int32_t>(kRock + "/material");
  if (m.size() != n_)
    throw std::runtime_error("results file '" + file_->path() + "': " + kRock +
                             "/material does not match radius in length");
  return m;
}

std::vector<std::string> ResultsReader::material_names() const {
  const std::string ds = kRock + "/material";
  return file_->has_attr(ds, "names") ? file_->attr_strings(ds, "names")
                                      : std::vector<std::string>{};
}

std::vector<std::string> ResultsReader::history_names() const {
  return file_->list("/observables/history");
}

std::vector<double> ResultsReader::history(const std::string& name) const {
  return file_->read<double>("/observables/history/" + name);
}

std::string ResultsReader::scene_toml() const {
  return file_->attr_string("/parameters", "scene_toml");
}

uint64_t ResultsReader::seed() const {
  std::string s = file_->attr_string("/parameters", "seed");
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    throw std::runtime_error("results file '" + file_->path() + "': seed '" + s +
                             "' is not a number");
  }
}

std::string ResultsReader::creator_attr(const std::string& name) const {
  return file_->has_attr("/h5md/creator", name) ? file_->attr_string("/h5md/creator", name) : "";
}

std::vector<std::string> ResultsReader::wall_group_names() const {
  h5::File& f = *file_;
  return f.has_attr("/walls", "group_names") ? f.attr_strings("/walls", "group_names")
                                             : std::vector<std::string>{};
}

namespace {

// Table headers and the scene's name/title keys, for a one-glance summary.
std::string scene_summary(const std::string& toml) {
  std::istringstream in(toml);
  std::string line, tables, name;
  size_t lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos) continue;
    if (line[a] == '[')
      tables += (tables.empty() ? "" : " ") + line.substr(a, line.find(']', a) - a + 1);
    if (name.empty() && (line.compare(a, 4, "name") == 0 || line.compare(a, 5, "title") == 0) &&
        line.find('=') != std::string::npos)
      name = line.substr(line.find('=') + 1);
  }
  return std::to_string(lines) + " lines" + (name.empty() ? "" : ", name" + name) +
         (tables.empty() ? "" : ", tables " + tables);
}

}  // namespace

std::string describe(const std::string& path) {
  ResultsReader r(path);
  std::ostringstream o;
  o << path << ": rockcut results (H5MD 1.1)\n"
    << "  creator  rockcut " << r.creator_attr("version") << ", git " << r.creator_attr("git_hash")
    << ", " << r.creator_attr("build_type") << ", " << r.creator_attr("date_utc") << " on "
    << r.creator_attr("host") << "\n"
    << "  scene    " << scene_summary(r.scene_toml()) << "; seed " << r.seed() << "\n"
    << "  discs    " << r.discs() << "\n  frames   " << r.frames();
  if (r.frames() > 0)
    o << " (steps " << r.steps().front() << " .. " << r.steps().back()
      << ", t = " << r.times().front() << " .. " << r.times().back() << " s)";
  BondState b = r.bonds();
  size_t intact = b.intact_count();
  o << "\n  bonds    " << b.size() << " (" << intact << " intact, " << b.size() - intact
    << " broken)\n";
  size_t tensile = 0, shear = 0;
  std::vector<CrackEvent> c = r.cracks();
  for (const auto& e : c) (e.type == CrackType::kTensile ? tensile : shear)++;
  o << "  cracks   " << c.size() << " (" << tensile << " tensile, " << shear << " shear)\n";
  std::vector<std::string> h = r.history_names();
  o << "  history  " << (h.empty() ? 0 : r.history(h[0]).size()) << " rows:";
  for (const auto& n : h) o << " " << n;
  o << "\n";
  return o.str();
}

}  // namespace rockcut
