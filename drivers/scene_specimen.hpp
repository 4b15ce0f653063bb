// rockcut: the specimen of a scene, from its cache file when one is named.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "io/config.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

// The scene's specimen: loaded from the file named by cache_key if it exists (and
// was made with the same seed and recipe), else generated and saved there; always
// saved as out_dir/specimen.txt.
Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const std::string& out_dir);

// The specimen's equilibrium for a summary: target and final unbalanced-force ratios,
// the ratio when the cycling stopped, reached or not, and why not in words.
nlohmann::json specimen_equilibrium_json(const Specimen& s);

}  // namespace rockcut
