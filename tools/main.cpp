// rockcut: command-line entry point. Each subcommand is a thin wrapper over core/
// and render/, in its own tools/cmd_*.cpp.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <new>
#include <stdexcept>
#include <string>

#include "drivers/scene.hpp"
#include "engine/engine.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/provenance.hpp"
#include "io/read_file.hpp"
#include "tools/commands.hpp"

namespace rockcut::tools {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> r;
  return r;
}
}  // namespace rockcut::tools

int main(int argc, char** argv) {
  rockcut::register_builtin_scenes();
  CLI::App app{"rockcut: 2D bonded-particle DEM of rock cutting by a roadheader pick"};
  app.require_subcommand(1);
  const nlohmann::json prov = rockcut::provenance();
  app.set_version_flag("--version", prov["version"].get<std::string>() + " (" +
                                        prov["git_hash"].get<std::string>() + ")");
  std::map<CLI::App*, std::function<int()>> actions;
  for (auto& c : rockcut::tools::command_registry()) {
    CLI::App* sub = app.add_subcommand(c.name, "");
    actions[sub] = c.setup(*sub);
  }
  CLI11_PARSE(app, argc, argv);
  try {
    for (auto& [sub, act] : actions)
      if (*sub) return act();
  } catch (const rockcut::ConfigError& e) {
    std::fprintf(stderr, "rockcut: error: %s\n", e.what());
    return 2;
  } catch (const rockcut::OutputError& e) {
    // A full disk, an I/O error, a refused target or a busy folder: nothing claims success
    // (no summary.json), and the last checkpoint, if any, is intact.
    std::fprintf(stderr, "rockcut: error: %s\n", e.what());
    return 4;
  } catch (const rockcut::Unstable& e) {
    std::fprintf(stderr, "rockcut: the run went unstable and was stopped: %s\n", e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    // The library's own words ("std::bad_alloc") say nothing to a user.
    std::fprintf(stderr,
                 "rockcut: error: out of memory: the run needed more memory than the machine "
                 "gave (a scene too large for it? --max-discs bounds a specimen)\n");
    return 1;
  } catch (const std::length_error& e) {
    std::fprintf(stderr,
                 "rockcut: error: a size beyond what this machine can allocate was asked for "
                 "(damaged input?; %s)\n",
                 e.what());
    return 1;
  } catch (const nlohmann::json::exception& e) {
    std::fprintf(stderr, "rockcut: error: malformed JSON data: %s\n",
                 rockcut::json_error_text(e).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rockcut: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
