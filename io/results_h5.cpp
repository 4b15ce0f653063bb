// rockcut: the results file, HDF5 laid out after H5MD 1.1, plus an XDMF sidecar for ParaView.
#include "io/results_h5.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/h5file.hpp"
#include "io/provenance.hpp"
#include "io/results_layout.hpp"
#include "io/wall_outline.hpp"

namespace rockcut {

namespace {

using namespace results_layout;

// H5MD time-dependent element: step, time and value with frame_dims after the frame axis.
template <class T>
void create_element(h5::File& f, const std::string& g, const h5::Dims& frame_dims) {
  f.create_series<int64_t>(g + "/step", {});
  f.create_series<double>(g + "/time", {});
  f.create_series<T>(g + "/value", frame_dims);
}

template <class T>
void append_element(h5::File& f, const std::string& g, int64_t step, double time,
                    const std::vector<T>& v) {
  f.append_one<int64_t>(g + "/step", step);
  f.append_one<double>(g + "/time", time);
  f.append(g + "/value", v);
}

}  // namespace

std::string xdmf_path_for(const std::string& h5_path) {
  size_t dot = h5_path.rfind('.');
  size_t slash = h5_path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return h5_path + ".xdmf";
  return h5_path.substr(0, dot) + ".xdmf";
}

ResultsWriter::ResultsWriter(const std::string& path, const nlohmann::json& prov,
                             const std::string& scene_toml, uint64_t seed)
    : path_(path), h5tmp_(path, path + ".partial") {
  file_ = std::make_unique<h5::File>(h5::File::create(h5tmp_.temp_path()));
  h5::File& f = *file_;
  f.ensure_group("/h5md");
  f.set_attr("/h5md", "version", std::vector<int32_t>{1, 1});
  f.ensure_group("/h5md/author");
  f.set_attr("/h5md/author", "name", prov.value("author", std::string("rockcut user")));
  f.ensure_group("/h5md/creator");
  write_provenance_attrs(f, "/h5md/creator", prov);
  f.set_attr("/h5md/creator", "name", std::string("rockcut"));
  f.set_attr("/h5md/creator", "version", prov.value("version", std::string("unknown")));
  f.set_attr("/h5md/creator", "git_hash", prov.value("git_hash", std::string("unknown")));
  f.ensure_group("/parameters");
  f.set_attr("/parameters", "scene_toml", scene_toml);
  f.set_attr("/parameters", "seed", std::to_string(seed));  // a string: uint64 fits exactly
  f.flush();
}

ResultsWriter::ResultsWriter(Reopen, const std::string& path)
    : path_(path), h5tmp_(path, path + ".partial") {}

std::unique_ptr<ResultsWriter> ResultsWriter::resume(const std::string& path,
                                                     const nlohmann::json& prov,
                                                     const std::string& scene_toml, uint64_t seed,
                                                     const Model& m, std::string* note) {
  const std::string partial = path + ".partial";
  std::string why;
  if (!std::ifstream(partial) && std::ifstream(path) &&
      std::rename(path.c_str(), partial.c_str()) != 0)
    why = "cannot rename '" + path + "' to '" + partial + "'";
  if (why.empty() && !std::ifstream(partial))
    why = "no '" + partial + "' or '" + path + "' to continue";
  if (why.empty()) {
    try {
      std::unique_ptr<ResultsWriter> w(new ResultsWriter(Reopen{}, path));
      w->reopen(scene_toml, seed, m);
      return w;
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  if (note) *note = "results file started anew (frames before the checkpoint are lost): " + why;
  auto w = std::make_unique<ResultsWriter>(path, prov, scene_toml, seed);
  w->write_static(m);
  return w;
}

// Keeps what the killed (or stopped) run wrote up to the checkpoint's step.
void ResultsWriter::reopen(const std::string& scene_toml, uint64_t seed, const Model& m) {
  const std::string tmp = h5tmp_.temp_path();
  {
    const ResultsReader r(tmp);  // validates shapes; throws naming the file
    if (r.scene_toml() != scene_toml) throw std::runtime_error("'" + tmp + "' holds another scene");
    if (r.seed() != seed) throw std::runtime_error("'" + tmp + "' holds another seed");
  }
  file_ = std::make_unique<h5::File>(h5::File::open_rw(tmp));
  h5::File& f = *file_;
  ids_ = f.read<uint32_t>(kRock + "/id");
  n_ = ids_.size();
  for (size_t k = 0; k < n_; ++k) slot_.emplace(ids_[k], k);
  for (size_t k = 0; k < m.p.size(); ++k)
    if (!slot_.count(m.p.id.size() == m.p.size() ? m.p.id[k] : uint32_t(k)))
      throw std::runtime_error("'" + tmp + "' lacks disc id " + std::to_string(m.p.id[k]));
  walls_ = f.shape("/walls/value").at(1);
  if (walls_ != m.walls.walls.size())
    throw std::runtime_error("'" + tmp + "' has another wall count");
  if (f.shape("/bonds/i").at(0) != m.bonds.size())
    throw std::runtime_error("'" + tmp + "' has another bond table");
  // Frames up to the checkpoint's step stay (steps increase along the file).
  const std::vector<int64_t> steps = f.read<int64_t>(kRock + "/position/step");
  frames_ = 0;
  while (size_t(frames_) < steps.size() && steps[frames_] <= m.step) ++frames_;
  for (const char* g : {"position", "velocity", "angular_velocity", "speed", "fragment_id"})
    for (const char* d : {"/step", "/time", "/value"})
      f.resize_series(kRock + "/" + g + d, frames_);
  for (const char* d : {"/step", "/time", "/value"})
    f.resize_series(std::string("/walls") + d, frames_);
  // Files from before the line cells of results.xdmf cannot be continued (resume()
  // then starts a new one).
  if (!f.is_dataset("/lines/cracks/nodes") || (walls_ > 0 && !f.is_dataset("/lines/walls/nodes")))
    throw std::runtime_error("'" + tmp + "' lacks the crack and wall line cells (an older file)");
  if (walls_ > 0) {
    f.resize_series("/lines/walls/nodes", frames_);
    outline_ = {size_t(f.shape("/lines/walls/group").at(0)),
                size_t(f.shape("/lines/walls/nodes").at(1))};
  }
  times_ = f.read<double>(kRock + "/position/time");
  // Cracks are written in log order: keep those of the checkpoint's log.
  const std::vector<int64_t> cs = f.read<int64_t>("/cracks/step");
  size_t keep = 0;
  while (keep < cs.size() && keep < m.cracks.size() && cs[keep] <= m.step) ++keep;
  for (const char* c : kCrackCols) f.resize_series(std::string("/cracks/") + c, keep);
  f.resize_series("/lines/cracks/nodes", 2 * keep);
  f.resize_series("/lines/cracks/connectivity", keep);
  cracks_written_ = keep;
  history_names_ = f.list("/observables/history");
  for (const auto& n : history_names_) f.resize_series("/observables/history/" + n, 0);
  history_rows_ = 0;
  write_bond_state(m.bonds);
  static_done_ = true;
  f.flush();
}

ResultsWriter::~ResultsWriter() {
  try {
    if (file_) file_->close();
  } catch (...) {
  }
  // The run failed or stopped before close(): PATH.partial stays, as after a kill, valid up
  // to its last flush, so that --resume keeps the frames before the checkpoint; it never
  // takes the final name. (A writer that failed in its constructor removes it.)
  h5tmp_.keep_temp();
}

void ResultsWriter::write_static(const Model& m) {
  if (static_done_) throw std::runtime_error(path_ + ": write_static called twice");
  h5::File& f = *file_;
  const ParticleState& p = m.p;
  n_ = p.size();
  ids_.resize(n_);
  for (size_t k = 0; k < n_; ++k) {
    ids_[k] = p.id.size() == n_ ? p.id[k] : static_cast<uint32_t>(k);
    if (!slot_.emplace(ids_[k], k).second)
      throw std::runtime_error(path_ + ": duplicate disc id " + std::to_string(ids_[k]));
  }
  f.ensure_group(kRock + "/box");
  f.set_attr(kRock + "/box", "dimension", int64_t{2});
  f.set_attr(kRock + "/box", "boundary", std::vector<std::string>{"none", "none"});
  f.write(kRock + "/id", {n_}, ids_);
  f.write(kRock + "/radius", {n_}, p.r);
  f.set_attr(kRock + "/radius", "unit", std::string("m"));
  std::vector<int32_t> mat(p.mat.begin(), p.mat.end());
  if (mat.size() != n_) mat.assign(n_, 0);
  f.write(kRock + "/material", {n_}, mat);
  // Material names, so that a frame read back as another run's state keeps its materials.
  std::vector<std::string> names;
  for (const Material& mt : m.params.materials) names.push_back(mt.name);
  f.set_attr(kRock + "/material", "names", names.empty() ? std::vector<std::string>{""} : names);
  std::vector<uint8_t> fix(p.fix.begin(), p.fix.end());
  if (fix.size() != n_) fix.assign(n_, 0);
  f.write(kRock + "/fixity", {n_}, fix);
  f.set_attr(kRock + "/fixity", "flags", std::string("1 x, 2 y, 4 rotation: fixed velocity"));
  create_element<double>(f, kRock + "/position", {n_, 2});
  create_element<double>(f, kRock + "/velocity", {n_, 2});
  create_element<double>(f, kRock + "/angular_velocity", {n_});
  create_element<double>(f, kRock + "/speed", {n_});
  create_element<int32_t>(f, kRock + "/fragment_id", {n_});
  f.set_attr(kRock + "/position/value", "unit", std::string("m"));
  f.set_attr(kRock + "/velocity/value", "unit", std::string("m s-1"));
  f.set_attr(kRock + "/angular_velocity/value", "unit", std::string("rad s-1"));
  f.set_attr(kRock + "/speed/value", "unit", std::string("m s-1"));
  // Walls: one row of kWallColumns per wall and frame.
  walls_ = m.walls.walls.size();
  create_element<double>(f, "/walls", {walls_, static_cast<hsize_t>(kWallColumns)});
  f.set_attr("/walls/value", "columns", std::string(kWallCols));
  f.set_attr("/walls", "group_names",
             m.walls.group_names.empty() ? std::vector<std::string>{""} : m.walls.group_names);
  // The walls as line cells for results.xdmf: fixed cells, nodes per frame.
  if (walls_ > 0) {
    const WallOutline wo = wall_outline_layout(m.walls.walls);
    f.write("/lines/walls/connectivity", {wo.group.size(), 2}, wo.connectivity);
    f.write("/lines/walls/group", {wo.group.size()}, wo.group);
    f.create_series<double>("/lines/walls/nodes", {wo.nodes, 2});
    outline_ = {wo.group.size(), wo.nodes};
  }
  const BondState& b = m.bonds;
  size_t nb = b.size();
  f.write("/bonds/i", {nb}, b.i);
  f.write("/bonds/j", {nb}, b.j);
  f.write("/bonds/tn", {nb}, b.tn.size() == nb ? b.tn : std::vector<double>(nb, 0.0));
  f.write("/bonds/ts", {nb}, b.ts.size() == nb ? b.ts : std::vector<double>(nb, 0.0));
  f.write("/bonds/model", {1}, std::vector<int32_t>{static_cast<int32_t>(b.model)});
  write_bond_state(b);
  for (const char* c : kCrackCols) {
    std::string col = std::string("/cracks/") + c;
    if (is_int_crack_column(c))
      f.create_series<int64_t>(col, {});
    else
      f.create_series<double>(col, {});
  }
  // Each crack as a line cell (its two ends) for results.xdmf.
  f.create_series<double>("/lines/cracks/nodes", {2});
  f.create_series<int64_t>("/lines/cracks/connectivity", {2});
  f.ensure_group("/observables/history");
  static_done_ = true;
  f.flush();
}

void ResultsWriter::write_bond_state(const BondState& b) {
  size_t nb = b.i.size();
  std::vector<uint8_t> intact = b.intact.size() == nb ? b.intact : std::vector<uint8_t>(nb, 1);
  std::vector<int64_t> brk =
      b.break_step.size() == nb ? b.break_step : std::vector<int64_t>(nb, -1);
  file_->write("/bonds/intact", {nb}, intact);
  file_->write("/bonds/break_step", {nb}, brk);
}

void ResultsWriter::write_walls(const Model& m) {
  if (m.walls.walls.size() != walls_)
    throw std::runtime_error(path_ + ": wall count changed from " + std::to_string(walls_) +
                             " to " + std::to_string(m.walls.walls.size()));
  std::vector<double> v;
  v.reserve(walls_ * kWallColumns);
  for (const Wall& w : m.walls.walls)
    for (double x :
         {double(w.shape), double(w.group), w.ax, w.ay, w.bx, w.by, w.cx, w.cy, w.rho, w.a0, w.a1})
      v.push_back(x);
  append_element(*file_, "/walls", m.step, m.time, v);
  if (walls_ > 0) file_->append("/lines/walls/nodes", wall_outline_nodes(m.walls.walls));
}

void ResultsWriter::append_frame(const Model& m, const std::vector<int32_t>& fragment_id) {
  if (!static_done_) throw std::runtime_error(path_ + ": append_frame before write_static");
  const ParticleState& p = m.p;
  const size_t np = p.size();
  if (!fragment_id.empty() && fragment_id.size() != np)
    throw std::runtime_error(path_ + ": fragment_id has " + std::to_string(fragment_id.size()) +
                             " entries for " + std::to_string(np) + " discs");
  // Slot of each current disc: identity unless discs were removed.
  std::vector<size_t> slot(np);
  bool identity = np == n_;
  for (size_t k = 0; k < np; ++k) {
    uint32_t id = p.id.size() == np ? p.id[k] : static_cast<uint32_t>(k);
    if (identity && ids_[k] == id) {
      slot[k] = k;
      continue;
    }
    identity = false;
    auto it = slot_.find(id);
    if (it == slot_.end())
      throw std::runtime_error(path_ + ": disc id " + std::to_string(id) +
                               " was not in write_static");
    slot[k] = it->second;
  }
  const double nan = std::nan("");
  std::vector<double> pos(2 * n_, nan), vel(2 * n_, nan), w(n_, nan), speed(n_, nan);
  std::vector<int32_t> frag(n_, kFragmentRemoved);
  for (size_t k = 0; k < np; ++k) {
    size_t s = slot[k];
    pos[2 * s] = p.x[k];
    pos[2 * s + 1] = p.y[k];
    vel[2 * s] = p.vx[k];
    vel[2 * s + 1] = p.vy[k];
    w[s] = p.w[k];
    speed[s] = std::hypot(p.vx[k], p.vy[k]);
    frag[s] = fragment_id.empty() ? kFragmentUnknown : fragment_id[k];
  }
  h5::File& f = *file_;
  append_element(f, kRock + "/position", m.step, m.time, pos);
  append_element(f, kRock + "/velocity", m.step, m.time, vel);
  append_element(f, kRock + "/angular_velocity", m.step, m.time, w);
  append_element(f, kRock + "/speed", m.step, m.time, speed);
  append_element(f, kRock + "/fragment_id", m.step, m.time, frag);
  write_walls(m);
  write_bond_state(m.bonds);
  write_cracks(m.cracks);
  times_.push_back(m.time);
  ++frames_;
  f.flush();
}

void ResultsWriter::write_cracks(const std::vector<CrackEvent>& c) {
  if (!static_done_) throw std::runtime_error(path_ + ": write_cracks before write_static");
  if (c.size() < cracks_written_)
    throw std::runtime_error(path_ + ": crack log shrank from " + std::to_string(cracks_written_) +
                             " to " + std::to_string(c.size()));
  size_t n = c.size() - cracks_written_;
  if (n == 0) return;
  std::vector<int64_t> step(n), type(n), i(n), j(n);
  std::vector<double> t(n), x(n), y(n), angle(n), len(n), energy(n), pen(n);
  for (size_t k = 0; k < n; ++k) {
    const CrackEvent& e = c[cracks_written_ + k];
    step[k] = e.step;
    type[k] = static_cast<int64_t>(e.type);
    i[k] = e.i;
    j[k] = e.j;
    t[k] = e.time;
    x[k] = e.x;
    y[k] = e.y;
    angle[k] = e.angle;
    len[k] = e.length;
    energy[k] = e.energy;
    pen[k] = e.penetration;
  }
  h5::File& f = *file_;
  f.append_rows("/cracks/step", step.data(), n);
  f.append_rows("/cracks/time", t.data(), n);
  f.append_rows("/cracks/x", x.data(), n);
  f.append_rows("/cracks/y", y.data(), n);
  f.append_rows("/cracks/angle", angle.data(), n);
  f.append_rows("/cracks/length", len.data(), n);
  f.append_rows("/cracks/type", type.data(), n);
  f.append_rows("/cracks/i", i.data(), n);
  f.append_rows("/cracks/j", j.data(), n);
  f.append_rows("/cracks/energy", energy.data(), n);
  f.append_rows("/cracks/penetration", pen.data(), n);
  // The crack line: length R_A + R_B through the contact point, along `angle`.
  std::vector<double> nodes(4 * n);
  std::vector<int64_t> conn(2 * n);
  for (size_t k = 0; k < n; ++k) {
    const double hx = 0.5 * len[k] * std::cos(angle[k]), hy = 0.5 * len[k] * std::sin(angle[k]);
    nodes[4 * k] = x[k] - hx;
    nodes[4 * k + 1] = y[k] - hy;
    nodes[4 * k + 2] = x[k] + hx;
    nodes[4 * k + 3] = y[k] + hy;
    conn[2 * k] = int64_t(2 * (cracks_written_ + k));
    conn[2 * k + 1] = conn[2 * k] + 1;
  }
  f.append_rows("/lines/cracks/nodes", nodes.data(), 4 * n);  // values, two per node
  f.append_rows("/lines/cracks/connectivity", conn.data(), 2 * n);
  cracks_written_ = c.size();
  f.flush();
}

void ResultsWriter::write_history(const std::vector<std::string>& names,
                                  const std::vector<std::vector<double>>& cols) {
  if (!static_done_) throw std::runtime_error(path_ + ": write_history before write_static");
  if (names.size() != cols.size())
    throw std::runtime_error(path_ + ": history has " + std::to_string(names.size()) +
                             " names and " + std::to_string(cols.size()) + " columns");
  if (history_names_.empty()) {
    for (const auto& n : names) {
      if (n.empty() || n.find('/') != std::string::npos)
        throw std::runtime_error(path_ + ": bad history column name '" + n + "'");
      file_->create_series<double>("/observables/history/" + n, {});
    }
    history_names_ = names;
  } else {
    // A reopened file lists its columns in HDF5's (alphabetical) order: compare as sets.
    std::vector<std::string> a = names, b = history_names_;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b) throw std::runtime_error(path_ + ": history columns changed between calls");
    history_names_ = names;
  }
  size_t rows = cols.empty() ? 0 : cols[0].size();
  for (size_t c = 0; c < cols.size(); ++c)
    if (cols[c].size() != rows)
      throw std::runtime_error(path_ + ": history column '" + names[c] + "' has " +
                               std::to_string(cols[c].size()) + " rows, expected " +
                               std::to_string(rows));
  if (rows < history_rows_) throw std::runtime_error(path_ + ": history shrank");
  for (size_t c = 0; c < cols.size(); ++c)
    file_->append_rows("/observables/history/" + names[c], cols[c].data() + history_rows_,
                       rows - history_rows_);
  history_rows_ = rows;
  file_->flush();
}

void ResultsWriter::close() {
  if (!file_) throw std::runtime_error(path_ + ": closed twice");
  if (!static_done_) {
    Model empty;
    write_static(empty);
  }
  // Per frame, the cracks logged by then (the log and the frames both run in step order).
  const std::vector<int64_t> cs = file_->read<int64_t>("/cracks/step");
  const std::vector<int64_t> fs = file_->read<int64_t>(kRock + "/position/step");
  frame_cracks_.clear();
  for (int64_t st : fs)
    frame_cracks_.push_back(size_t(std::upper_bound(cs.begin(), cs.end(), st) - cs.begin()));
  file_->close();
  file_.reset();
  h5tmp_.commit();
  write_file_atomic(xdmf_path_for(path_), xdmf_text());
}

}  // namespace rockcut
