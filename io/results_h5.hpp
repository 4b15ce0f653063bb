// rockcut: the results file, HDF5 laid out after H5MD 1.1, plus an XDMF sidecar for ParaView.
// The layout is documented in docs/user/results-format.md.
#pragma once
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/model.hpp"
#include "io/atomic_file.hpp"

namespace rockcut {

namespace h5 {
class File;
}

// Columns of walls/value, one row per wall and frame.
inline constexpr int kWallColumns = 11;  // shape group ax ay bx by cx cy rho a0 a1
// fragment_id values with special meaning.
inline constexpr int32_t kFragmentUnknown = -2;  // caller gave none
inline constexpr int32_t kFragmentRemoved = -3;  // disc no longer in the model

// Writes results.h5 (through the temp PATH.partial: it appears under its final name only
// at close) and, at close, the XDMF sidecar beside it (same stem, .xdmf). Every append is
// flushed, so the temp file is a valid, readable HDF5 file between appends.
class ResultsWriter {
 public:
  ResultsWriter(const std::string& path, const nlohmann::json& provenance,
                const std::string& scene_toml, uint64_t seed);
  // For --resume from a checkpoint of model m: reopens PATH.partial (left by a killed
  // run) or else PATH (closed by a run stopped on a signal; it becomes PATH.partial again
  // until close), keeps the frames and cracks up to m.step and drops the rest, and drops
  // the history (the driver rewrites it whole at close). Static data is already there:
  // do not call write_static. Without a usable file (none, damaged, another scene, seed
  // or disc set) it starts a new one, calls write_static(m) and says why in *note.
  static std::unique_ptr<ResultsWriter> resume(const std::string& path,
                                               const nlohmann::json& provenance,
                                               const std::string& scene_toml, uint64_t seed,
                                               const Model& m, std::string* note = nullptr);
  // Without close(): PATH.partial stays for --resume (as a killed run leaves it); PATH
  // does not appear.
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  // Discs present now (ids, radii, materials) and the bond table. Once, before any frame.
  void write_static(const Model& m);
  // One frame: positions, velocities, fragment ids (empty: unknown), walls; also
  // updates the bond states and appends the cracks not yet written. Discs are matched
  // by ParticleState::id, so removed discs keep their slot (NaN, kFragmentRemoved).
  void append_frame(const Model& m, const std::vector<int32_t>& fragment_id);
  // Appends the cracks beyond those already written (pass the whole log).
  void write_cracks(const std::vector<CrackEvent>& cracks);
  // Named double columns of equal length; rows beyond those already written are appended.
  void write_history(const std::vector<std::string>& names,
                     const std::vector<std::vector<double>>& columns);
  // Closes the HDF5 file, writes the XDMF, renames both into place.
  void close();
  int64_t frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  void write_bond_state(const BondState& b);
  void write_walls(const Model& m);
  std::string xdmf_text() const;
  struct Reopen {};
  ResultsWriter(Reopen, const std::string& path);
  void reopen(const std::string& scene_toml, uint64_t seed, const Model& m);

  std::string path_;
  AtomicFile h5tmp_;
  std::unique_ptr<h5::File> file_;
  bool static_done_ = false;
  size_t n_ = 0;               // disc slots in the file
  std::vector<uint32_t> ids_;  // slot -> disc id
  std::unordered_map<uint32_t, size_t> slot_;
  size_t walls_ = 0, cracks_written_ = 0;
  std::vector<std::string> history_names_;
  size_t history_rows_ = 0;
  int64_t frames_ = 0;
  std::vector<double> times_;
  std::vector<size_t> frame_cracks_;  // cracks logged by each frame, for the XDMF
  struct OutlineShape {
    size_t cells = 0, nodes = 0;  // the walls as line cells
  } outline_;
  std::vector<double> buf_;  // scratch for frame assembly
};

// One frame read back.
struct ResultsFrame {
  int64_t step = 0;
  double time = 0;
  std::vector<uint32_t> id;
  std::vector<double> x, y, vx, vy, w, r;
  std::vector<int32_t> fragment_id;
  std::vector<Wall> walls;           // geometry and group only (no stiffness, motion)
  std::vector<CrackEvent> cracks;    // those with step <= this frame's step
  std::vector<uint8_t> bond_intact;  // state of each bond at this frame
};

// Opens and validates a results file (io/results_reader.cpp): a clear error (file and
// what is wrong) for a non-HDF5, truncated or foreign file, inconsistent shapes, or
// values that are not what the writer writes: radii not positive, repeated disc ids,
// bond or crack discs out of range, unknown types, steps that go back, values not
// finite. frame(k) also checks that frame's discs and walls.
class ResultsReader {
 public:
  explicit ResultsReader(const std::string& path);
  ~ResultsReader();
  size_t frames() const { return steps_.size(); }
  size_t discs() const { return n_; }
  const std::vector<int64_t>& steps() const { return steps_; }
  const std::vector<double>& times() const { return times_; }
  ResultsFrame frame(size_t k) const;
  std::vector<CrackEvent> cracks() const;
  BondState bonds() const;  // final bond table (i, j, tn, ts, intact, break_step, model)
  std::vector<uint8_t> fixity() const;              // per slot; all 0 in files without it
  std::vector<int32_t> material() const;            // per slot: index into material_names
  std::vector<std::string> material_names() const;  // empty in files without them
  std::vector<std::string> history_names() const;
  std::vector<double> history(const std::string& name) const;
  std::string scene_toml() const;
  uint64_t seed() const;
  std::string creator_attr(const std::string& name) const;  // version, git_hash, ...
  std::vector<std::string> wall_group_names() const;

 private:
  void validate();
  void validate_values() const;
  void check_frame(const ResultsFrame& fr, size_t k) const;
  [[noreturn]] void frame_bad(size_t k, const std::string& what) const;
  std::unique_ptr<h5::File> file_;
  size_t n_ = 0;
  std::vector<int64_t> steps_;
  std::vector<double> times_;
};

// Human-readable summary for `rockcut info FILE`.
std::string describe(const std::string& path);

// The sidecar's path: the results path with its extension replaced by .xdmf.
std::string xdmf_path_for(const std::string& h5_path);

}  // namespace rockcut
