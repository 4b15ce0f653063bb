// rockcut: the specimen of a scene, from its cache file when one is named.
#pragma once
#include <string>

#include "io/config.hpp"
#include "setup/specimen.hpp"

namespace rockcut {

// The scene's specimen: loaded from the file named by cache_key if it exists (and
// was made with the same seed and recipe), else generated and saved there; always
// saved as out_dir/specimen.txt.
Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const std::string& out_dir);

}  // namespace rockcut
