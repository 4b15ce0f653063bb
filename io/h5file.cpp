// rockcut: a small checked RAII layer over the HDF5 C API.
// Every call's return code is checked; failures throw std::runtime_error naming the file and
// object.
#include "io/h5file.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace rockcut::h5 {

namespace {

// Closes any identifier with the close call of its kind.
void close_any(hid_t id) {
  switch (H5Iget_type(id)) {
    case H5I_FILE:
      H5Fclose(id);
      break;
    case H5I_GROUP:
      H5Gclose(id);
      break;
    case H5I_DATASET:
      H5Dclose(id);
      break;
    case H5I_DATASPACE:
      H5Sclose(id);
      break;
    case H5I_DATATYPE:
      H5Tclose(id);
      break;
    case H5I_ATTR:
      H5Aclose(id);
      break;
    case H5I_GENPROP_LST:
      H5Pclose(id);
      break;
    default:
      break;
  }
}

// A variable-length UTF-8 string type.
Hid vlen_string_type() {
  Hid t(H5Tcopy(H5T_C_S1));
  if (!t.valid() || H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0)
    throw std::runtime_error("HDF5: cannot build a string type");
  return t;
}

size_t product(const Dims& d, size_t from) {
  size_t n = 1;
  for (size_t k = from; k < d.size(); ++k) n *= static_cast<size_t>(d[k]);
  return n;
}

}  // namespace

std::string last_error() {
  std::string text;
  auto cb = [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
    auto* t = static_cast<std::string*>(data);
    if (n == 0 && e->desc) *t = e->desc;  // the innermost cause
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, cb, &text);
  // A system call's failure reads "file write failed: time = ..., errno = 28, error
  // message = 'No space left on device', ...": the system's message is what a user needs.
  const std::string key = "error message = '";
  const size_t at = text.find(key);
  if (at != std::string::npos) {
    const size_t end = text.find('\'', at + key.size());
    return text.substr(at + key.size(), end == std::string::npos ? end : end - at - key.size());
  }
  return text;
}

Hid& Hid::operator=(Hid&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = std::exchange(o.id_, H5I_INVALID_HID);
  }
  return *this;
}

void Hid::reset() {
  if (id_ >= 0) close_any(id_);
  id_ = H5I_INVALID_HID;
}

void silence_hdf5_errors() {
  static bool done = false;
  if (!done) {
    // No library shutdown at exit: a file whose close failed (a full disk) stays in
    // HDF5's tables, and closing it again at exit crashed (SIGSEGV in H5F__close_cb).
    // Every file is closed explicitly and checked, so nothing is lost by skipping it.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  done = true;
}

bool is_hdf5(const std::string& path) {
  // The superblock signature sits at offset 0 (or 512, 1024, ... with a user block).
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(path, std::ios::binary);
  char buf[8];
  return in.read(buf, 8) && std::memcmp(buf, sig, 8) == 0;
}

void File::fail(const std::string& obj, const std::string& what) const {
  const std::string why = last_error();
  const std::string msg = "HDF5 file '" + path_ + "'" +
                          (obj.empty() ? "" : ", object '" + obj + "'") + ": " + what +
                          (why.empty() ? "" : " (" + why + ")");
  if (writable_) throw OutputError(msg);
  throw std::runtime_error(msg);
}

File File::create(const std::string& path) {
  silence_hdf5_errors();
  refuse_non_regular_target(path);
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) {
    const std::string why = last_error();
    throw OutputError("HDF5 file '" + path + "': cannot create" +
                      (why.empty() ? "" : " (" + why + ")"));
  }
  return File(id, path, true);
}

File File::open_read(const std::string& path) {
  silence_hdf5_errors();
  if (!std::ifstream(path))
    throw std::runtime_error("HDF5 file '" + path + "': cannot open (missing?)");
  if (!is_hdf5(path)) throw std::runtime_error("HDF5 file '" + path + "': not an HDF5 file");
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    std::string why = last_error();
    throw std::runtime_error("HDF5 file '" + path +
                             "': cannot open (truncated or damaged HDF5 file" +
                             (why.empty() ? "" : ": " + why) + ")");
  }
  return File(id, path, false);
}

File File::open_rw(const std::string& path) {
  silence_hdf5_errors();
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0) throw OutputError("HDF5 file '" + path + "': cannot open for writing");
  return File(id, path, true);
}

void File::flush() {
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) fail("", "flush failed");
}

void File::close() {
  if (!file_.valid()) return;
  // Released first so that a failed close is not retried by the destructor.
  if (H5Fclose(file_.release()) < 0) fail("", "close failed");
}

bool File::exists(const std::string& obj) const {
  // H5Lexists needs every intermediate link to exist, so walk the path.
  size_t pos = 0;
  while (pos != std::string::npos && pos + 1 < obj.size()) {
    size_t next = obj.find('/', pos + 1);
    std::string prefix = obj.substr(0, next);
    htri_t e = H5Lexists(file_, prefix.c_str(), H5P_DEFAULT);
    if (e <= 0) return false;
    pos = next;
  }
  return true;
}

void File::ensure_group(const std::string& group) {
  if (exists(group)) return;
  Hid lcpl(H5Pcreate(H5P_LINK_CREATE));
  if (!lcpl.valid() || H5Pset_create_intermediate_group(lcpl, 1) < 0) fail(group, "property list");
  Hid g(H5Gcreate2(file_, group.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) fail(group, "cannot create group");
}

void File::ensure_parent(const std::string& obj) {
  size_t slash = obj.rfind('/');
  if (slash != std::string::npos && slash > 0) ensure_group(obj.substr(0, slash));
}

std::vector<std::string> File::list(const std::string& group) const {
  std::vector<std::string> names;
  auto cb = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  if (!exists(group)) fail(group, "group missing");
  if (H5Literate_by_name(file_, group.c_str(), H5_INDEX_NAME, H5_ITER_INC, nullptr, cb, &names,
                         H5P_DEFAULT) < 0)
    fail(group, "cannot list group");
  return names;
}

bool File::is_dataset(const std::string& obj) const {
  if (!exists(obj)) return false;
  H5O_info_t info;
  if (H5Oget_info_by_name(file_, obj.c_str(), &info, H5P_DEFAULT) < 0) return false;
  return info.type == H5O_TYPE_DATASET;
}

Hid File::open_object(const std::string& obj) const {
  if (!exists(obj)) fail(obj, "missing");
  Hid o(H5Oopen(file_, obj.c_str(), H5P_DEFAULT));
  if (!o.valid()) fail(obj, "cannot open");
  return o;
}

template <class Fn>
void File::attr_write(const std::string& obj, const std::string& name, hid_t type, hid_t space,
                      Fn&& write) {
  if (!exists(obj)) ensure_group(obj);
  Hid o = open_object(obj);
  if (H5Aexists(o, name.c_str()) > 0 && H5Adelete(o, name.c_str()) < 0)
    fail(obj, "cannot replace attribute '" + name + "'");
  Hid a(H5Acreate2(o, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!a.valid() || write(a.get()) < 0) fail(obj, "cannot write attribute '" + name + "'");
}

void File::set_attr(const std::string& obj, const std::string& name, const std::string& value) {
  Hid t = vlen_string_type();
  Hid s(H5Screate(H5S_SCALAR));
  const char* p = value.c_str();
  attr_write(obj, name, t, s, [&](hid_t a) { return H5Awrite(a, t, &p); });
}

void File::set_attr(const std::string& obj, const std::string& name, int64_t value) {
  Hid s(H5Screate(H5S_SCALAR));
  attr_write(obj, name, H5T_NATIVE_INT64, s,
             [&](hid_t a) { return H5Awrite(a, H5T_NATIVE_INT64, &value); });
}

void File::set_attr(const std::string& obj, const std::string& name, double value) {
  Hid s(H5Screate(H5S_SCALAR));
  attr_write(obj, name, H5T_NATIVE_DOUBLE, s,
             [&](hid_t a) { return H5Awrite(a, H5T_NATIVE_DOUBLE, &value); });
}

void File::set_attr(const std::string& obj, const std::string& name,
                    const std::vector<int32_t>& v) {
  hsize_t n = v.size();
  Hid s(H5Screate_simple(1, &n, nullptr));
  attr_write(obj, name, H5T_NATIVE_INT32, s,
             [&](hid_t a) { return H5Awrite(a, H5T_NATIVE_INT32, v.data()); });
}

void File::set_attr(const std::string& obj, const std::string& name,
                    const std::vector<std::string>& v) {
  Hid t = vlen_string_type();
  hsize_t n = v.size();
  Hid s(H5Screate_simple(1, &n, nullptr));
  std::vector<const char*> ptrs;
  for (const auto& x : v) ptrs.push_back(x.c_str());
  attr_write(obj, name, t, s, [&](hid_t a) { return H5Awrite(a, t, ptrs.data()); });
}

bool File::has_attr(const std::string& obj, const std::string& name) const {
  if (!exists(obj)) return false;
  return H5Aexists_by_name(file_, obj.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string File::attr_string(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name)) fail(obj, "attribute '" + name + "' missing");
  Hid a(H5Aopen_by_name(file_, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  Hid t(H5Aget_type(a));
  if (!a.valid() || !t.valid() || H5Tget_class(t) != H5T_STRING)
    fail(obj, "attribute '" + name + "' is not a string");
  Hid s(H5Aget_space(a));
  if (H5Sget_simple_extent_npoints(s) != 1)
    fail(obj, "attribute '" + name + "' is not a scalar string");
  if (H5Tis_variable_str(t) > 0) {
    Hid mt = vlen_string_type();
    char* p = nullptr;
    if (H5Aread(a, mt, &p) < 0) fail(obj, "cannot read attribute '" + name + "'");
    std::string out = p ? p : "";
    H5free_memory(p);
    return out;
  }
  size_t n = H5Tget_size(t);
  std::string out(n, '\0');
  if (H5Aread(a, t, out.data()) < 0) fail(obj, "cannot read attribute '" + name + "'");
  out.resize(std::strlen(out.c_str()));
  return out;
}

std::vector<std::string> File::attr_strings(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name)) fail(obj, "attribute '" + name + "' missing");
  Hid a(H5Aopen_by_name(file_, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  Hid t(H5Aget_type(a));
  if (!a.valid() || !t.valid() || H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) <= 0)
    fail(obj, "attribute '" + name + "' is not a variable-length string array");
  Hid s(H5Aget_space(a));
  hssize_t n = H5Sget_simple_extent_npoints(s);
  if (n < 0) fail(obj, "attribute '" + name + "': bad dataspace");
  std::vector<char*> ptrs(static_cast<size_t>(n), nullptr);
  Hid mt = vlen_string_type();
  if (n > 0 && H5Aread(a, mt, ptrs.data()) < 0) fail(obj, "cannot read attribute '" + name + "'");
  std::vector<std::string> out;
  for (char* p : ptrs) {
    out.emplace_back(p ? p : "");
    H5free_memory(p);
  }
  return out;
}

std::vector<int32_t> File::attr_ints(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name)) fail(obj, "attribute '" + name + "' missing");
  Hid a(H5Aopen_by_name(file_, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  Hid t(H5Aget_type(a));
  if (!a.valid() || !t.valid() || H5Tget_class(t) != H5T_INTEGER)
    fail(obj, "attribute '" + name + "' is not an integer");
  Hid s(H5Aget_space(a));
  hssize_t n = H5Sget_simple_extent_npoints(s);
  if (n < 0) fail(obj, "attribute '" + name + "': bad dataspace");
  std::vector<int32_t> v(static_cast<size_t>(n));
  if (H5Aread(a, H5T_NATIVE_INT32, v.data()) < 0) fail(obj, "cannot read attribute '" + name + "'");
  return v;
}

int64_t File::attr_int(const std::string& obj, const std::string& name) const {
  if (!has_attr(obj, name)) fail(obj, "attribute '" + name + "' missing");
  Hid a(H5Aopen_by_name(file_, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  Hid s(H5Aget_space(a));
  int64_t v = 0;
  if (!a.valid() || H5Sget_simple_extent_npoints(s) != 1 || H5Aread(a, H5T_NATIVE_INT64, &v) < 0)
    fail(obj, "attribute '" + name + "' is not a scalar integer");
  return v;
}

void File::write_raw(const std::string& obj, hid_t type, const Dims& dims, const void* data,
                     size_t count) {
  if (product(dims, 0) != count) fail(obj, "data size does not match the shape");
  if (exists(obj)) {
    // Rewritten in place (e.g. bond states after every frame): same shape only.
    if (shape(obj) != dims) fail(obj, "rewrite with a different shape");
    Hid d(H5Dopen2(file_, obj.c_str(), H5P_DEFAULT));
    if (!d.valid() || (count > 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
      fail(obj, "cannot rewrite dataset");
    return;
  }
  ensure_parent(obj);
  Hid s(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  Hid d(H5Dcreate2(file_, obj.c_str(), type, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!s.valid() || !d.valid()) fail(obj, "cannot create dataset");
  if (count > 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(obj, "cannot write dataset");
}

void File::create_series_raw(const std::string& obj, hid_t type, const Dims& frame_dims) {
  ensure_parent(obj);
  Dims dims{0}, maxd{H5S_UNLIMITED}, chunk;
  dims.insert(dims.end(), frame_dims.begin(), frame_dims.end());
  // A zero-length frame axis is made unlimited: HDF5 refuses a chunk larger than a fixed dim.
  for (hsize_t d : frame_dims) maxd.push_back(d == 0 ? H5S_UNLIMITED : d);
  // About 64 KiB a chunk: one frame of a large system, many rows of a small table.
  size_t frame_bytes = std::max<size_t>(1, product(frame_dims, 0) * H5Tget_size(type));
  chunk.push_back(std::clamp<hsize_t>(65536 / frame_bytes, 1, 1024));
  for (hsize_t d : frame_dims) chunk.push_back(std::max<hsize_t>(d, 1));
  Hid s(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxd.data()));
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE));
  if (!s.valid() || !dcpl.valid() ||
      H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()) < 0)
    fail(obj, "cannot set up chunked dataset");
  Hid d(H5Dcreate2(file_, obj.c_str(), type, s, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  if (!d.valid()) fail(obj, "cannot create dataset");
}

void File::append_raw(const std::string& obj, hid_t type, const void* data, size_t count) {
  Hid d(H5Dopen2(file_, obj.c_str(), H5P_DEFAULT));
  if (!d.valid()) fail(obj, "cannot open dataset for append");
  Hid s(H5Dget_space(d));
  int rank = H5Sget_simple_extent_ndims(s);
  if (rank < 1) fail(obj, "bad dataspace");
  Dims dims(rank);
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  // count may hold several frames (rows of a table) at once.
  size_t frame = product(dims, 1);
  if (frame == 0 ? count != 0 : count % frame != 0)
    fail(obj, std::to_string(count) + " values is not a whole number of frames of " +
                  std::to_string(frame));
  hsize_t rows = frame == 0 ? 1 : count / frame;
  if (rows == 0) return;
  Dims start(rank, 0), extent = dims;
  start[0] = dims[0];
  extent[0] = dims[0] + rows;
  if (H5Dset_extent(d, extent.data()) < 0) fail(obj, "cannot extend dataset");
  Hid fs(H5Dget_space(d));
  Dims one = extent;
  one[0] = rows;
  Hid ms(H5Screate_simple(rank, one.data(), nullptr));
  if (!fs.valid() || !ms.valid() ||
      H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, one.data(), nullptr) < 0)
    fail(obj, "cannot select frame");
  if (count > 0 && H5Dwrite(d, type, ms, fs, H5P_DEFAULT, data) < 0)
    fail(obj, "cannot write frame");
}

void File::resize_series(const std::string& obj, hsize_t n) {
  Hid d(H5Dopen2(file_, obj.c_str(), H5P_DEFAULT));
  if (!d.valid()) fail(obj, "cannot open dataset to resize");
  Dims dims = shape(obj);
  if (dims.empty()) fail(obj, "cannot resize a scalar dataset");
  dims[0] = n;
  if (H5Dset_extent(d, dims.data()) < 0) fail(obj, "cannot resize dataset to " + std::to_string(n));
}

Dims File::shape(const std::string& obj) const {
  if (!is_dataset(obj)) fail(obj, "dataset missing");
  Hid d(H5Dopen2(file_, obj.c_str(), H5P_DEFAULT));
  Hid s(H5Dget_space(d));
  int rank = H5Sget_simple_extent_ndims(s);
  if (!d.valid() || rank < 0) fail(obj, "cannot read shape");
  Dims dims(rank);
  if (rank > 0 && H5Sget_simple_extent_dims(s, dims.data(), nullptr) < 0)
    fail(obj, "cannot read shape");
  return dims;
}

size_t File::element_count(const std::string& obj, bool one_frame) const {
  Dims d = shape(obj);
  if (one_frame && d.empty()) fail(obj, "scalar dataset has no frames");
  return product(d, one_frame ? 1 : 0);
}

void File::read_raw(const std::string& obj, hid_t type, void* out, size_t count,
                    const hsize_t* frame) const {
  Hid d(H5Dopen2(file_, obj.c_str(), H5P_DEFAULT));
  if (!d.valid()) fail(obj, "cannot open dataset");
  if (count == 0) return;
  if (!frame) {
    if (H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) fail(obj, "cannot read dataset");
    return;
  }
  Hid fs(H5Dget_space(d));
  int rank = H5Sget_simple_extent_ndims(fs);
  Dims dims(rank);
  H5Sget_simple_extent_dims(fs, dims.data(), nullptr);
  if (*frame >= dims[0])
    fail(obj, "frame " + std::to_string(*frame) + " out of range (" + std::to_string(dims[0]) +
                  " frames)");
  Dims start(rank, 0), one = dims;
  start[0] = *frame;
  one[0] = 1;
  Hid ms(H5Screate_simple(rank, one.data(), nullptr));
  if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, one.data(), nullptr) < 0 ||
      H5Dread(d, type, ms, fs, H5P_DEFAULT, out) < 0)
    fail(obj, "cannot read frame " + std::to_string(*frame));
}

}  // namespace rockcut::h5
