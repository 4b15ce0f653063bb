// rockcut: files that appear complete or not at all (write a temp, fsync, rename).
#pragma once
#include <string>

namespace rockcut {

// Writes bytes to path through "path.tmp.<pid>", fsync and rename; throws naming the path.
void write_file_atomic(const std::string& path, const std::string& bytes);

// For files a library writes itself (HDF5, PNG): write to temp_path(), then commit()
// fsyncs it and renames it over path. Destroyed without commit, the temp is removed,
// so a failed writer leaves the previous complete file (or none), never a partial one.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  // A temp of the caller's choosing, left as it is if it exists (a writer that reopens
  // its own unfinished temp, e.g. results.h5.partial on --resume).
  AtomicFile(std::string path, std::string temp);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& o) noexcept;
  ~AtomicFile();
  const std::string& path() const { return path_; }
  const std::string& temp_path() const { return temp_; }
  bool committed() const { return committed_; }
  void commit();
  // Removes the temp without committing (also what the destructor does).
  void abandon();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

// Writes bytes to path (truncating) and fsyncs it, without any rename.
void write_file_synced(const std::string& path, const std::string& bytes);

// fsync of an existing file, then of its directory (so that a rename is durable).
void fsync_path(const std::string& path);
void fsync_parent_dir(const std::string& path);

}  // namespace rockcut
