// rockcut: the specimen of a scene, from its cache file when one is named.
#pragma once
#include <string>

#include "io/config.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

// The scene's specimen: refused (a ConfigError on max_discs) if its estimate is above the
// scene's max_discs; loaded from the file named by cache_key if that holds this seed's
// and recipe's specimen, else generated (with a progress line if `progress`) and saved
// there; a generated one is also saved as out_dir/specimen.txt.
Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const std::string& out_dir, bool progress = false);
// Throws a ConfigError on the key max_discs if spec's estimate exceeds it.
void check_scene_size(const Config& cfg, const SpecimenSpec& spec);

}  // namespace rockcut
