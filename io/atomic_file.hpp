// rockcut: files that appear complete or not at all (write a temp, fsync, rename).
// Every output of the program goes through here, so that a full disk, an I/O error or a
// kill leaves the previous complete file (or none), never a partial one, and a target
// that is not a regular file (a device, a folder, a FIFO) is never replaced.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace rockcut {

// A write that failed (disk full, I/O error, a refused target): the message names the file.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes bytes to path through "path.tmp.<pid>", fsync and rename; throws OutputError
// naming the path.
void write_file_atomic(const std::string& path, const std::string& bytes);

// For files a library writes itself (HDF5, PNG, a movie): write to temp_path(), then
// commit() fsyncs it and renames it over path. Destroyed without commit, the temp is
// removed, so a failed writer leaves the previous complete file (or none).
class AtomicFile {
 public:
  // Refuses (OutputError) a path that exists and is not a regular file.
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
  // Leaves the temp where it is, uncommitted (a resumable results.h5.partial).
  void keep_temp();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

// Writes bytes to path (truncating) and fsyncs it, without any rename; `what` (default:
// path) is the file the error message names.
void write_file_synced(const std::string& path, const std::string& bytes,
                       const std::string& what = "");

// Throws OutputError when path exists and is not a regular file (or a link to one).
void refuse_non_regular_target(const std::string& path);

// Removes the temps of atomic writes ("NAME.tmp.<pid>") that a killed process left in dir;
// call it only while no other process writes there (under the folder's RunLock).
// Returns the names removed.
std::vector<std::string> remove_stale_temps(const std::string& dir);

// Removes dir/NAME for each name that exists, so that a run that stops before writing its
// tables leaves none of an earlier run's. Throws OutputError naming a file it cannot remove.
void remove_outputs(const std::string& dir, const std::vector<std::string>& names);

// fsync of an existing file, then of its directory (so that a rename is durable).
void fsync_path(const std::string& path);
void fsync_parent_dir(const std::string& path);

// Fault injection for tests: ROCKCUT_FAIL_WRITE="NAME[@N][:ERRNO]" makes the N-th
// (default first) write through write_file_synced to a file whose name (without
// folders) is NAME fail with ERRNO (ENOSPC, the default, EIO, EDQUOT or EFBIG), as a full
// disk would; ":KILL" sends the process SIGKILL there instead, its temp just created, and
// ":DELAY" makes that write half a second late (a slow disk). Several faults: comma
// separated. Returns the errno to fail with, or 0.
int injected_write_fault(const std::string& path);

}  // namespace rockcut
