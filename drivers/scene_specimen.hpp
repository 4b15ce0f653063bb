// rockcut: the specimen of a scene, from its cache file when one is named.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "drivers/scene.hpp"
#include "io/config.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

// The scene's specimen: refused (a ConfigError) if its estimate is above opt.max_discs;
// loaded from the file named by cache_key if that holds this seed's and recipe's
// specimen, else generated (with a progress line unless opt.quiet) and saved there; also
// saved as opt.out_dir/specimen.txt.
Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const RunOptions& opt);
// Throws a ConfigError naming the scene file if spec's estimate exceeds max_discs.
void check_scene_size(const Config& cfg, const SpecimenSpec& spec, double max_discs);
// The same for a count the caller estimated (what = "the box", say).
void check_scene_size(const Config& cfg, const std::string& what, double discs, double max_discs);

// The specimen's equilibrium for a summary: target and final unbalanced-force ratios,
// the ratio when the cycling stopped, reached or not, and why not in words.
nlohmann::json specimen_equilibrium_json(const Specimen& s);

}  // namespace rockcut
