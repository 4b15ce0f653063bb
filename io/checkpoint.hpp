// rockcut: checkpoints that restore the whole Model bit for bit, plus the driver's own state.
// Format (docs/user/results-format.md): magic, version, byte-order mark, tagged sections with
// sizes, and a 64-bit checksum of everything before it.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/model.hpp"

namespace rockcut {

inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kCheckpointPrev = "checkpoint.prev.bin";

// Writes dir/checkpoint.bin.tmp.<pid>, syncs it, moves the old checkpoint.bin to
// checkpoint.prev.bin and renames the new one into place: at every instant one
// complete checkpoint exists, and a failed write (a full disk) leaves both as they
// were and removes its temp. dir is created if missing.
void save_checkpoint(const std::string& dir, const Model& m, const nlohmann::json& driver_state,
                     const std::string& scene_toml);

// Loads dir/checkpoint.bin, or checkpoint.prev.bin when the newest is missing or damaged
// (saying so on stderr and in *note). Returns false when dir holds no checkpoint at all;
// throws naming both files when every candidate is damaged. The Model is replaced only
// on success.
bool load_checkpoint(const std::string& dir, Model& m, nlohmann::json& driver_state,
                     std::string& scene_toml, std::string* note = nullptr);

// The serialized form, and its parser (throws naming `what` on damage); for tests and tools.
std::string checkpoint_bytes(const Model& m, const nlohmann::json& driver_state,
                             const std::string& scene_toml);
void parse_checkpoint(const std::string& bytes, const std::string& what, Model& m,
                      nlohmann::json& driver_state, std::string& scene_toml);

// Structural checks of a Model read back (io/checkpoint_check.cpp): arrays of equal
// length, every index in range (pairs and bonds below the disc count, bond and wall
// indices below theirs, materials, groups), pairs oriented by id and sorted, finite
// values, positive radii. Throws std::runtime_error naming `what`, the section and the
// field. parse_checkpoint calls it before it hands a Model out.
void check_model(const Model& m, const std::string& what);

// Hash of the entire persistent Model state (same bytes as a checkpoint's model sections,
// but for the energy switch and ledger, taken as off and zero: keeping the energy budget
// changes no bit of a run, nor its hash): equal hashes mean bit-identical runs. Cheap
// enough to compare after a resume.
uint64_t model_hash(const Model& m);

// The checksum used by the format: FNV-1a style over 64-bit words, then the tail bytes.
uint64_t checksum64(const void* data, size_t n);

}  // namespace rockcut
