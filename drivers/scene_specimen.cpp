// rockcut: the specimen of a scene, from its cache file when one is named.
#include "drivers/scene_specimen.hpp"

#include <cmath>
#include <filesystem>

#include "drivers/scene.hpp"

namespace rockcut {

Specimen scene_specimen(const Config& cfg, const std::string& cache_key, const SpecimenSpec& spec,
                        const std::string& out_dir) {
  const std::string& cache = cfg.str(cache_key);
  const uint64_t seed = static_cast<uint64_t>(cfg.integer("seed"));
  auto same = [](double a, double b) {
    return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(a));
  };
  if (!cache.empty() && std::filesystem::exists(cache)) {
    Specimen sp = load_specimen(cache);
    if (sp.seed != seed || sp.spec.shape != spec.shape || !same(sp.spec.width, spec.width) ||
        !same(sp.spec.height, spec.height) || !same(sp.spec.diameter, spec.diameter) ||
        !same(sp.spec.rmin, spec.rmin) || !same(sp.spec.rmax, spec.rmax) ||
        !same(sp.spec.porosity, spec.porosity) || !same(sp.spec.kn, spec.kn))
      cfg.fail(cache_key,
               "the cached specimen was made with another seed, size, radii, porosity or "
               "generation stiffness");
    return sp;
  }
  Specimen sp = make_specimen(spec, seed);
  if (!cache.empty()) {
    const std::filesystem::path dir = std::filesystem::path(cache).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    save_specimen(sp, cache);
  }
  save_specimen(sp, out_dir + "/specimen.txt");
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
