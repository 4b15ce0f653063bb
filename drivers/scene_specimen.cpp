// rockcut: the specimen of a scene, from its cache file when one is named.
#include "drivers/scene_specimen.hpp"

#include <cstdio>

namespace rockcut {

namespace {

[[noreturn]] void too_large(const Config& cfg, const std::string& problem) {
  throw ConfigError(cfg.file + ": " + problem +
                    "; make the block smaller or its discs larger, or raise the limit with "
                    "--max-discs N if the machine can hold it");
}

}  // namespace

void check_scene_size(const Config& cfg, const SpecimenSpec& spec, double max_discs) {
  const std::string big = specimen_size_problem(spec, max_discs);
  if (!big.empty()) too_large(cfg, big);
}

void check_scene_size(const Config& cfg, const std::string& what, double discs, double max_discs) {
  if (discs <= max_discs) return;
  char lim[32];
  std::snprintf(lim, sizeof lim, "%.0f", max_discs);
  too_large(cfg, what + " needs " + describe_estimate(discs, discs * kBytesPerDisc) +
                     ", above the limit of " + lim + " discs");
}

Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const RunOptions& opt) {
  check_scene_size(cfg, spec, opt.max_discs);
  const uint64_t seed = static_cast<uint64_t>(cfg.integer("seed"));
  ProgressOptions po;
  Specimen sp = specimen_from_cache(cfg.str(cache_key), spec, seed, opt.quiet ? nullptr : &po);
  save_specimen(sp, opt.out_dir + "/specimen.txt");
  return sp;
}

nlohmann::json specimen_equilibrium_json(const Specimen& s) {
  const SpecimenReport& r = s.report;
  return {{"target_ubf_ratio", s.spec.ubf_ratio},
          {"ubf_ratio", r.ubf_ratio},
          {"ubf_ratio_when_cycling_stopped",
           r.ubf_cycled >= 0 ? nlohmann::json(r.ubf_cycled) : nlohmann::json()},
          {"reached", specimen_in_equilibrium(s)},
          {"note", specimen_equilibrium_note(s)}};
}

}  // namespace rockcut
