// rockcut info FILE|DIR: what a results file, a checkpoint or a run folder holds; exits 1
// when a folder holds a damaged checkpoint, results file or summary.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/checkpoint.hpp"
#include "io/h5file.hpp"
#include "io/read_file.hpp"
#include "io/results_h5.hpp"
#include "io/run_lock.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const std::string& path) {
  return read_input_file(path, std::numeric_limits<size_t>::max(), "file");
}

bool starts_with_magic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::string(magic, 8) == "ROCKCKPT";
}

// A checkpoint: parsed in full (checksum included), then summarised.
std::string describe_checkpoint(const std::string& path) {
  Model m;
  nlohmann::json driver;
  std::string toml;
  const std::string bytes = read_bytes(path);
  parse_checkpoint(bytes, path, m, driver, toml);
  size_t tensile = 0;
  for (const CrackEvent& c : m.cracks) tensile += c.type == CrackType::kTensile;
  std::ostringstream o;
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(model_hash(m)));
  o << path << ": rockcut checkpoint (" << bytes.size() << " bytes, checksum ok)\n"
    << "  step     " << m.step << ", t = " << m.time << " s, dt = " << m.dt << " s\n"
    << "  discs    " << m.p.size() << "\n"
    << "  bonds    " << m.bonds.size() << " (" << m.bonds.intact_count() << " intact)\n"
    << "  contacts " << m.contacts.size() << ", walls " << m.walls.walls.size() << "\n"
    << "  cracks   " << m.cracks.size() << " (" << tensile << " tensile, "
    << m.cracks.size() - tensile << " shear)\n"
    << "  last crack at penetration "
    << (m.cracks.empty() ? 0.0 : m.cracks.back().penetration * 1e3) << " mm\n"
    << "  scene    " << std::count(toml.begin(), toml.end(), '\n') << " lines of TOML\n"
    << "  driver  ";
  if (driver.is_object()) {
    for (auto it = driver.begin(); it != driver.end(); ++it)
      o << " " << it.key() << (it->is_array() ? "[" + std::to_string(it->size()) + "]" : "");
  }
  o << "\n  model_hash " << hash << "\n";
  return o.str();
}

// The summary.json line: scene type (the summary holds the resolved scene as an object),
// status, steps. Returns false when the summary does not parse.
bool describe_summary(const std::string& path, std::ostringstream& o) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_bytes(path));
  } catch (const std::exception& e) {
    o << "summary.json: DAMAGED: does not parse: " << e.what() << "\n";
    return false;
  }
  std::string scene = "?";
  if (j.contains("scene") && j["scene"].is_object())
    scene = j["scene"].value("scene", std::string("?"));
  else if (j.contains("scene") && j["scene"].is_string())
    scene = j["scene"].get<std::string>();
  const bool interrupted = j.value("interrupted", false);
  const std::string status = j.contains("status") && j["status"].is_string()
                                 ? j["status"].get<std::string>()
                                 : (interrupted ? "interrupted" : "complete");
  o << "summary.json: scene " << scene << ", status " << status << ", steps "
    << j.value("steps", int64_t{-1}) << ", interrupted " << interrupted << ", resumed "
    << j.value("resumed", false) << "\n";
  if (status == "unstable" && j.contains("unstable") && j["unstable"].is_string())
    o << "  stopped unstable: " << j["unstable"].get<std::string>() << "\n";
  return true;
}

// A run folder: its files, the lock, the summary, then each results file and checkpoint
// described. *damaged is set when something there is reported DAMAGED.
std::string describe_folder(const std::string& dir, bool* damaged) {
  std::ostringstream o;
  o << dir << ": run folder\n";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files) {
    const std::string n = p.filename().string();
    o << "  " << n << "  " << fs::file_size(p) << " bytes";
    if (n.find(".tmp") != std::string::npos || n.find(".partial") != std::string::npos)
      o << "  (unfinished: written by a run that did not close it)";
    o << "\n";
  }
  const RunLockState lock = run_lock_state(dir);
  if (lock.held) o << "in use: a run (pid " << lock.pid << ") is writing into this folder now\n";
  const fs::path summary = fs::path(dir) / "summary.json";
  if (fs::exists(summary))
    *damaged |= !describe_summary(summary.string(), o);
  else
    o << "summary.json: none (the run has not finished, or failed)\n";
  for (const char* name : {"results.h5", kCheckpointFile, kCheckpointPrev}) {
    const fs::path p = fs::path(dir) / name;
    if (!fs::exists(p)) continue;
    try {
      o << (std::string(name) == "results.h5" ? describe(p.string())
                                              : describe_checkpoint(p.string()));
    } catch (const std::exception& e) {
      o << p.string() << ": DAMAGED: " << e.what() << "\n";
      *damaged = true;
    }
  }
  return o.str();
}

int info(const std::string& path) {
  h5::silence_hdf5_errors();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error("'" + path + "': no such file or folder");
  std::string text;
  bool damaged = false;
  if (fs::is_directory(path))
    text = describe_folder(path, &damaged);
  else if (h5::is_hdf5(path))
    text = describe(path);
  else if (starts_with_magic(path))
    text = describe_checkpoint(path);
  else
    throw std::runtime_error("'" + path +
                             "': neither a rockcut results file (HDF5) nor a checkpoint "
                             "(no HDF5 signature, no ROCKCKPT magic)");
  std::fputs(text.c_str(), stdout);
  if (damaged) {
    std::fprintf(stderr, "rockcut: '%s' holds damaged files (marked DAMAGED above)\n",
                 path.c_str());
    return 1;
  }
  return 0;
}

const RegisterCommand reg("info", [](CLI::App& app) -> std::function<int()> {
  auto path = std::make_shared<std::string>();
  app.description("describe a results file (results.h5), a checkpoint or a run folder");
  app.add_option("path", *path, "results.h5, checkpoint.bin or an output folder")->required();
  return [path] { return info(*path); };
});

}  // namespace
}  // namespace rockcut::tools
