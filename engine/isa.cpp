// rockcut: which compiled copy of the step kernels runs (see step_kernels.hpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "engine/step_kernels.hpp"

namespace rockcut::simd {

namespace baseline {
extern const KernelSet kSet;
}
#if defined(ROCKCUT_HAVE_AVX2)
namespace avx2 {
extern const KernelSet kSet;
}
#endif
#if defined(ROCKCUT_HAVE_AVX512)
namespace avx512 {
extern const KernelSet kSet;
}
#endif

namespace {

bool cpu_has(const char* isa) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (std::strcmp(isa, "avx2") == 0) return __builtin_cpu_supports("avx2");
  if (std::strcmp(isa, "avx512") == 0)
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
#else
  (void)isa;
#endif
  return false;
}

const KernelSet& choose() {
  const char* want = std::getenv("ROCKCUT_ISA");
  if (want && *want) {
    if (const KernelSet* k = kernels_for(want)) return *k;
    std::fprintf(stderr,
                 "rockcut: ROCKCUT_ISA=%s is not available in this build or on this CPU; "
                 "using the best one\n",
                 want);
  }
  // AVX2 first: its 4-wide lanes were faster than AVX-512's registers on this code
  // (docs/dev/performance.md); AVX-512 runs when asked for.
  for (const char* isa : {"avx2", "avx512"})
    if (const KernelSet* k = kernels_for(isa)) return *k;
  return baseline::kSet;
}

}  // namespace

const KernelSet* kernels_for(const char* isa) {
  const std::string s = isa;
  if (s == "baseline") return &baseline::kSet;
#if defined(ROCKCUT_HAVE_AVX2)
  if (s == "avx2" && cpu_has("avx2")) return &avx2::kSet;
#endif
#if defined(ROCKCUT_HAVE_AVX512)
  if (s == "avx512" && cpu_has("avx512")) return &avx512::kSet;
#endif
  return nullptr;
}

const KernelSet& kernels() {
  static const KernelSet& k = choose();
  return k;
}

}  // namespace rockcut::simd
