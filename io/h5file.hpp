// rockcut: a small checked RAII layer over the HDF5 C API.
// Every call's return code is checked; failures throw std::runtime_error naming the file and
// object.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rockcut::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  Hid() = default;
  explicit Hid(hid_t id) : id_(id) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Hid& operator=(Hid&& o) noexcept;
  ~Hid() { reset(); }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: passes straight to the C API
  bool valid() const { return id_ >= 0; }
  void reset();
  hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// Maps C++ element types to HDF5 native types.
template <class T>
hid_t native();
template <>
inline hid_t native<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t native<int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
inline hid_t native<int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
inline hid_t native<uint32_t>() {
  return H5T_NATIVE_UINT32;
}
template <>
inline hid_t native<uint8_t>() {
  return H5T_NATIVE_UINT8;
}

// Shape of a dataset as read back.
using Dims = std::vector<hsize_t>;

// One open HDF5 file. Paths inside it are absolute ("/particles/rock/position/value");
// missing parent groups are created on write.
class File {
 public:
  static File create(const std::string& path);  // truncates
  static File open_read(const std::string& path);
  static File open_rw(const std::string& path);
  const std::string& path() const { return path_; }
  hid_t id() const { return file_.get(); }
  void flush();
  void close();

  bool exists(const std::string& obj) const;
  void ensure_group(const std::string& group);
  std::vector<std::string> list(const std::string& group) const;  // member names
  bool is_dataset(const std::string& obj) const;

  // Attributes on any object (group or dataset).
  void set_attr(const std::string& obj, const std::string& name, const std::string& value);
  void set_attr(const std::string& obj, const std::string& name, int64_t value);
  void set_attr(const std::string& obj, const std::string& name, double value);
  void set_attr(const std::string& obj, const std::string& name, const std::vector<int32_t>& v);
  void set_attr(const std::string& obj, const std::string& name, const std::vector<std::string>& v);
  bool has_attr(const std::string& obj, const std::string& name) const;
  std::string attr_string(const std::string& obj, const std::string& name) const;
  std::vector<std::string> attr_strings(const std::string& obj, const std::string& name) const;
  int64_t attr_int(const std::string& obj, const std::string& name) const;
  std::vector<int32_t> attr_ints(const std::string& obj, const std::string& name) const;

  // Fixed-shape dataset written in one go.
  template <class T>
  void write(const std::string& obj, const Dims& dims, const std::vector<T>& data) {
    write_raw(obj, native<T>(), dims, data.data(), data.size());
  }
  // Extendable dataset whose first dimension grows by one frame per append.
  template <class T>
  void create_series(const std::string& obj, const Dims& frame_dims) {
    create_series_raw(obj, native<T>(), frame_dims);
  }
  template <class T>
  void append(const std::string& obj, const std::vector<T>& frame) {
    append_raw(obj, native<T>(), frame.data(), frame.size());
  }
  // Appends rows.size() / frame-size frames at once (a table grows by many rows).
  template <class T>
  void append_rows(const std::string& obj, const T* rows, size_t count) {
    append_raw(obj, native<T>(), rows, count);
  }
  template <class T>
  void append_one(const std::string& obj, T value) {
    append_raw(obj, native<T>(), &value, 1);
  }

  // Shrinks (or grows) an extendable dataset to n entries along dimension 0.
  void resize_series(const std::string& obj, hsize_t n);

  Dims shape(const std::string& obj) const;
  // Whole dataset, converted to T by HDF5.
  template <class T>
  std::vector<T> read(const std::string& obj) const {
    std::vector<T> out(element_count(obj, false));
    read_raw(obj, native<T>(), out.data(), out.size(), nullptr);
    return out;
  }
  // Frame k of a series (a hyperslab of one index along dimension 0).
  template <class T>
  std::vector<T> read_frame(const std::string& obj, hsize_t k) const {
    std::vector<T> out(element_count(obj, true));
    read_raw(obj, native<T>(), out.data(), out.size(), &k);
    return out;
  }

  // Throws naming the file, the object and HDF5's innermost reason; an OutputError when
  // the file was opened for writing.
  [[noreturn]] void fail(const std::string& obj, const std::string& what) const;

 private:
  File(hid_t id, std::string path, bool writable)
      : file_(id), path_(std::move(path)), writable_(writable) {}
  void write_raw(const std::string& obj, hid_t type, const Dims& dims, const void* data,
                 size_t count);
  void create_series_raw(const std::string& obj, hid_t type, const Dims& frame_dims);
  void append_raw(const std::string& obj, hid_t type, const void* data, size_t count);
  // Elements of the whole dataset, or of one frame (all dimensions but the first).
  size_t element_count(const std::string& obj, bool one_frame) const;
  void read_raw(const std::string& obj, hid_t type, void* out, size_t count,
                const hsize_t* frame) const;
  Hid open_object(const std::string& obj) const;
  void ensure_parent(const std::string& obj);
  template <class Fn>
  void attr_write(const std::string& obj, const std::string& name, hid_t type, hid_t space,
                  Fn&& write);

  Hid file_;
  std::string path_;
  bool writable_ = false;  // failures of a file we write are OutputErrors (a full disk)
};

// Turns off HDF5's own error stack printing (we report errors by exception) and its
// shutdown at exit; call it before any other HDF5 call.
void silence_hdf5_errors();
// True when the file starts with the HDF5 signature (cheap check before H5Fopen).
bool is_hdf5(const std::string& path);
// The innermost message of the current HDF5 error stack ("" if none).
std::string last_error();

}  // namespace rockcut::h5
