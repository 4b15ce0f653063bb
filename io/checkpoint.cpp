// rockcut: checkpoints that restore the whole Model bit for bit, plus the driver's own state.
#include "io/checkpoint.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "engine/fields.hpp"
#include "io/atomic_file.hpp"
#include "io/read_file.hpp"

namespace rockcut {

// The structure-of-arrays containers write every array their for_each_field() lists;
// the plain structs below are written field by field, and these sizes catch a field
// added to them but not here.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(WallSet) == 7 * sizeof(std::vector<double>), "update checkpoint.cpp");
static_assert(sizeof(Wall) == 152, "update checkpoint.cpp");
static_assert(sizeof(CrackEvent) == 80, "update checkpoint.cpp");
static_assert(sizeof(Material) == 32 + 16 * 8, "update checkpoint.cpp");
static_assert(sizeof(SimParams) == 13 * 8 && offsetof(SimParams, energy) == 12 * 8 + 4,
              "update checkpoint.cpp");
static_assert(sizeof(EnergyLedger) == 6 * 8, "update checkpoint.cpp");
#endif

namespace {

constexpr char kMagic[8] = {'R', 'O', 'C', 'K', 'C', 'K', 'P', 'T'};
// 2: the Model no longer holds the cut's penetration (it is the cut driver's).
// 3: bonds and unbonded pairs as two lists in one ContactList (which holds the parallel
//    bonds' forces), the energy ledger; written by each container's field list.
constexpr uint32_t kVersion = 3;
constexpr uint32_t kByteOrder = 0x01020304;

// Appends plain values and arrays to a byte string.
struct Out {
  std::string b;
  bool bookkeeping = true;  // false: the energy switch and ledger are written as zeros
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    b.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<uint64_t>(v.size());
    if (!v.empty()) b.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<uint64_t>(s.size());
    b += s;
  }
};

// Reads them back with bounds checks; errors name the source and the section.
struct In {
  const char* p;
  const char* end;
  std::string what, section;
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("checkpoint '" + what + "': " + why + " (section " + section + ")");
  }
  void need(uint64_t n) const {
    if (n > static_cast<uint64_t>(end - p)) fail("truncated");
  }
  template <class T>
  void pod(T& v) {
    need(sizeof(T));
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
  }
  // A flag is one byte that must be 0 or 1: any other byte read as a bool is undefined
  // behaviour (a crafted file found it, tests/fuzz/regressions/checkpoint/).
  void pod(bool& v) {
    uint8_t b = 0;
    pod(b);
    if (b > 1) fail("a flag holds " + std::to_string(b) + ", not 0 or 1");
    v = b == 1;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    uint64_t n = 0;
    pod(n);
    if (n > static_cast<uint64_t>(end - p) / sizeof(T))
      fail("array length " + std::to_string(n) + " too large");
    v.resize(n);
    if (n) std::memcpy(v.data(), p, n * sizeof(T));
    p += n * sizeof(T);
  }
  void str(std::string& s) {
    uint64_t n = 0;
    pod(n);
    need(n);
    s.assign(p, n);
    p += n;
  }
};

// The energy switch and ledger are bookkeeping, not dynamics (output.energy changes no bit
// of the motion): the state hash sees them as off and zero, a checkpoint keeps them.
template <class IO, class T>
void io_bookkeeping(IO& io, T& v) {
  if constexpr (std::is_same_v<IO, Out>)
    if (!io.bookkeeping) return io.pod(T{});
  io.pod(v);
}

// The same field list serves writing and reading, so the two cannot drift apart.
template <class IO, class M>
void io_params(IO& io, M& prm) {
  auto& s = prm.sim;
  io.pod(s.thickness);
  io.pod(s.damping);
  io.pod(s.local_damping);
  io.pod(s.viscous_beta);
  io.pod(s.gx);
  io.pod(s.gy);
  io.pod(s.dt_safety);
  io.pod(s.dt_user);
  io.pod(s.dt_every);
  io.pod(s.skin_fraction);
  io.pod(s.guard_every);
  io.pod(s.guard_overlap);
  io.pod(s.threads);
  io_bookkeeping(io, s.energy);
  uint64_t n = prm.materials.size();
  io.pod(n);
  if constexpr (std::is_same_v<IO, In>) {
    if (n > 65536) io.fail("material count " + std::to_string(n));
    prm.materials.resize(n);
  }
  for (auto& m : prm.materials) {
    io.str(m.name);
    io.pod(m.density);
    io.pod(m.kn);
    io.pod(m.ks);
    io.pod(m.mu);
    io.pod(m.bond);
    io.pod(m.tn_mean);
    io.pod(m.tn_std);
    io.pod(m.ts_mean);
    io.pod(m.ts_std);
    io.pod(m.pb_lambda);
    io.pod(m.pb_kn);
    io.pod(m.pb_ks);
    io.pod(m.pb_tn_mean);
    io.pod(m.pb_tn_std);
    io.pod(m.pb_ts_mean);
    io.pod(m.pb_ts_std);
  }
}

// Every array of a structure-of-arrays container, in its field order.
template <class IO, class C>
void io_fields(IO& io, C& c) {
  c.for_each_field([&io](const char*, auto& v) { io.vec(v); });
}

template <class IO, class B>
void io_bonds(IO& io, B& b) {
  io_fields(io, b);
  io.pod(b.model);
}

template <class IO, class C>
void io_contacts(IO& io, C& c) {
  // The last evaluation's outputs too: the timestep estimate reads the pairs' state,
  // and bit-identity cannot depend on whether the engine reads them before writing.
  io_fields(io, c);
  uint64_t bonded = c.bonded;
  io.pod(bonded);
  if constexpr (std::is_same_v<IO, In>) {
    if (bonded > c.size())
      io.fail("bond list of " + std::to_string(bonded) + " pairs in a list of " +
              std::to_string(c.size()));
    c.bonded = bonded;
  }
}

template <class IO, class W>
void io_walls(IO& io, W& ws) {
  uint64_t n = ws.walls.size();
  io.pod(n);
  if constexpr (std::is_same_v<IO, In>) {
    if (n > static_cast<uint64_t>(io.end - io.p) / 8) io.fail("wall count " + std::to_string(n));
    ws.walls.resize(n);
  }
  for (auto& w : ws.walls) {
    io.pod(w.shape);
    for (auto* d : {&w.ax, &w.ay, &w.bx, &w.by, &w.cx, &w.cy, &w.rho, &w.a0, &w.a1, &w.vx, &w.vy,
                    &w.omega, &w.px, &w.py, &w.kn, &w.ks, &w.mu})
      io.pod(*d);
    io.pod(w.group);
  }
  uint64_t g = ws.group_names.size();
  io.pod(g);
  if constexpr (std::is_same_v<IO, In>) {
    if (g > static_cast<uint64_t>(io.end - io.p) / 8) io.fail("group count " + std::to_string(g));
    ws.group_names.resize(g);
  }
  for (auto& s : ws.group_names) io.str(s);
  io.vec(ws.group_fx);
  io.vec(ws.group_fy);
  io.vec(ws.group_m);
  io.vec(ws.group_refx);
  io.vec(ws.group_refy);
}

template <class IO, class M>
void io_run(IO& io, M& m) {
  io_fields(io, m.wall_contacts);
  uint64_t n = m.cracks.size();
  io.pod(n);
  if constexpr (std::is_same_v<IO, In>) {
    if (n > static_cast<uint64_t>(io.end - io.p) / 8) io.fail("crack count " + std::to_string(n));
    m.cracks.resize(n);
  }
  for (auto& c : m.cracks) {
    io.pod(c.step);
    io.pod(c.time);
    io.pod(c.x);
    io.pod(c.y);
    io.pod(c.angle);
    io.pod(c.length);
    io.pod(c.type);
    io.pod(c.i);
    io.pod(c.j);
    io.pod(c.energy);
    io.pod(c.penetration);
  }
  io.pod(m.step);
  io.pod(m.time);
  io.pod(m.dt);
  io.pod(m.dt_critical);
  io.vec(m.x_ref);
  io.vec(m.y_ref);
  io.pod(m.wall_travel);
  io.pod(m.skin);
  io.pod(m.need_rebuild);
  io_bookkeeping(io, m.energy);
}

// Sections in file order; the tag is the index, the name appears in error messages.
const char* const kSections[] = {"params", "particles", "bonds",  "contacts", "walls",
                                 "run",    "rng",       "driver", "scene"};
constexpr uint32_t kSectionCount = 9;

// Writes tag, a size placeholder, the body, then patches the size: no copy of the body.
template <class Fill>
void section(Out& o, uint32_t tag, Fill&& fill) {
  o.pod(tag);
  size_t at = o.b.size();
  o.pod(uint64_t{0});
  fill(o);
  uint64_t size = o.b.size() - at - sizeof(uint64_t);
  std::memcpy(&o.b[at], &size, sizeof size);
}

void model_sections(Out& o, const Model& m) {
  section(o, 0, [&](Out& s) { io_params(s, m.params); });
  section(o, 1, [&](Out& s) { io_fields(s, m.p); });
  section(o, 2, [&](Out& s) { io_bonds(s, m.bonds); });
  section(o, 3, [&](Out& s) { io_contacts(s, m.contacts); });
  section(o, 4, [&](Out& s) { io_walls(s, m.walls); });
  section(o, 5, [&](Out& s) { io_run(s, m); });
  std::ostringstream rng;
  rng << m.rng;
  section(o, 6, [&](Out& s) { s.str(rng.str()); });
}

// Bytes of the big arrays, to reserve the buffer once.
size_t size_hint(const Model& m) {
  size_t n = fields::bytes(m.p) + fields::bytes(m.bonds) + fields::bytes(m.contacts) +
             fields::bytes(m.wall_contacts) + m.cracks.size() * 80 + m.x_ref.size() * 16;
  return n + 65536;
}

bool file_exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::string read_all(const std::string& path) {
  return read_input_file(path, std::numeric_limits<size_t>::max(), "checkpoint");
}

}  // namespace

uint64_t checksum64(const void* data, size_t n) {
  // FNV-1a over 8-byte words: each step is a bijection of the state, so any change
  // confined to one word always changes the result.
  const unsigned char* p = static_cast<const unsigned char*>(data);
  uint64_t h = 0xcbf29ce484222325ull;
  const uint64_t prime = 0x100000001b3ull;
  size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    uint64_t w;
    std::memcpy(&w, p + k, 8);
    h = (h ^ w) * prime;
  }
  for (; k < n; ++k) h = (h ^ p[k]) * prime;
  return (h ^ n) * prime;
}

uint64_t model_hash(const Model& m) {
  Out o;
  o.bookkeeping = false;
  o.b.reserve(size_hint(m));
  model_sections(o, m);
  return checksum64(o.b.data(), o.b.size());
}

std::string checkpoint_bytes(const Model& m, const nlohmann::json& driver,
                             const std::string& scene) {
  Out o;
  o.b.reserve(size_hint(m) + scene.size());
  o.b.append(kMagic, 8);
  o.pod(kVersion);
  o.pod(kByteOrder);
  model_sections(o, m);
  section(o, 7, [&](Out& s) { s.str(driver.dump()); });
  section(o, 8, [&](Out& s) { s.str(scene); });
  uint64_t sum = checksum64(o.b.data(), o.b.size());
  o.pod(sum);
  return o.b;
}

void parse_checkpoint(const std::string& bytes, const std::string& what, Model& out,
                      nlohmann::json& driver, std::string& scene) {
  In in{bytes.data(), bytes.data() + bytes.size(), what, "header"};
  if (std::memcmp(bytes.data(), kMagic, std::min<size_t>(8, bytes.size())) != 0)
    in.fail("not a rockcut checkpoint (bad magic)");
  if (bytes.size() < 16 + 8) in.fail("truncated");
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  in.p += 8;
  uint32_t version = 0, order = 0;
  in.pod(version);
  in.pod(order);
  if (order != kByteOrder) in.fail("written on a machine of other byte order");
  if (version != kVersion)
    in.fail("format version " + std::to_string(version) + ", this build reads " +
            std::to_string(kVersion));
  if (checksum64(bytes.data(), bytes.size() - 8) != stored)
    in.fail("checksum mismatch: the file is truncated or corrupted");
  in.end -= 8;
  Model m;
  std::string driver_text;
  for (uint32_t tag = 0; tag < kSectionCount; ++tag) {
    in.section = kSections[tag];
    uint32_t got = 0;
    in.pod(got);
    if (got != tag) in.fail("found section tag " + std::to_string(got));
    uint64_t size = 0;
    in.pod(size);
    in.need(size);
    In s{in.p, in.p + size, what, kSections[tag]};
    switch (tag) {
      case 0:
        io_params(s, m.params);
        break;
      case 1:
        io_fields(s, m.p);
        break;
      case 2:
        io_bonds(s, m.bonds);
        break;
      case 3:
        io_contacts(s, m.contacts);
        break;
      case 4:
        io_walls(s, m.walls);
        break;
      case 5:
        io_run(s, m);
        break;
      case 6: {
        std::string state;
        s.str(state);
        std::istringstream is(state);
        is >> m.rng;
        if (is.fail()) s.fail("bad random generator state");
        break;
      }
      case 7:
        s.str(driver_text);
        break;
      case 8:
        s.str(scene);
        break;
    }
    if (s.p != s.end) s.fail("section size mismatch");
    in.p += size;
  }
  in.section = "end";
  if (in.p != in.end) in.fail("trailing bytes");
  try {
    driver = nlohmann::json::parse(driver_text);
  } catch (const std::exception& e) {
    throw std::runtime_error("checkpoint '" + what + "': driver state is not JSON: " + e.what());
  }
  check_model(m, what);
  out = std::move(m);
}

void save_checkpoint(const std::string& dir, const Model& m, const nlohmann::json& driver,
                     const std::string& scene) {
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST)
    throw OutputError("checkpoint folder '" + dir + "': cannot create: " + std::strerror(errno));
  const std::string cur = dir + "/" + kCheckpointFile, prev = dir + "/" + kCheckpointPrev;
  AtomicFile f(cur);  // a failed write removes its temp and leaves both checkpoints as they are
  write_file_synced(f.temp_path(), checkpoint_bytes(m, driver, scene), cur);
  // The new file is complete; only now does the old one step back to .prev, as a hard
  // link, so that checkpoint.bin exists at every instant (a rename would leave a moment
  // without it, and a kill then would resume from the older file).
  if (file_exists(cur)) {
    refuse_non_regular_target(prev);
    if (file_exists(prev) && std::remove(prev.c_str()) != 0)
      throw OutputError("cannot remove '" + prev + "': " + std::strerror(errno));
    if (::link(cur.c_str(), prev.c_str()) != 0 && std::rename(cur.c_str(), prev.c_str()) != 0)
      throw OutputError("cannot keep '" + cur + "' as '" + prev + "': " + std::strerror(errno));
  }
  f.commit();
}

bool load_checkpoint(const std::string& dir, Model& m, nlohmann::json& driver, std::string& scene,
                     std::string* note) {
  const std::string cur = dir + "/" + kCheckpointFile, prev = dir + "/" + kCheckpointPrev;
  std::string errors;
  for (const std::string& path : {cur, prev}) {
    if (!file_exists(path)) {
      if (path == cur && file_exists(prev)) errors += "'" + cur + "' missing; ";
      continue;
    }
    try {
      parse_checkpoint(read_all(path), path, m, driver, scene);
      if (!errors.empty()) {
        std::string msg =
            "warning: " + errors + "resumed from the previous checkpoint '" + path + "'";
        std::cerr << msg << "\n";
        if (note) *note = msg;
      }
      return true;
    } catch (const std::runtime_error& e) {
      errors += std::string(e.what()) + "; ";
    }
  }
  if (errors.empty()) return false;
  throw std::runtime_error("no usable checkpoint in '" + dir +
                           "': " + errors.substr(0, errors.size() - 2));
}

}  // namespace rockcut
