// rockcut: the specimen of a scene, from its cache file when one is named.
#include "drivers/scene_specimen.hpp"

#include "drivers/scene.hpp"

namespace rockcut {

void check_scene_size(const Config& cfg, const SpecimenSpec& spec) {
  const std::string big = specimen_size_problem(spec, double(cfg.integer("max_discs")));
  if (!big.empty())
    cfg.fail("max_discs", big +
                              "; make the block smaller or its discs larger, or raise the "
                              "limit (--set max_discs=N) if the machine can hold it");
}

Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const std::string& out_dir, bool progress) {
  check_scene_size(cfg, spec);
  const std::string& cache = cfg.str(cache_key);
  const uint64_t seed = static_cast<uint64_t>(cfg.integer("seed"));
  ProgressOptions po;
  Specimen sp = specimen_from_cache(cache, spec, seed, progress ? &po : nullptr);
  save_specimen(sp, out_dir + "/specimen.txt");
  return sp;
}

}  // namespace rockcut
