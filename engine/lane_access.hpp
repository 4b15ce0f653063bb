// rockcut: what the per-ISA kernel files share (engine/step_kernels.cpp, the pair
// kernels; engine/disc_kernels.cpp, the disc pass): lane loads and stores, and the disc
// pass's entry points. Included only by those files, each compiled once per instruction
// set into namespace rockcut::simd::ROCKCUT_SIMD_NS.
#pragma once
#include <cstddef>
#include <cstring>

#include "engine/step_kernels.hpp"
#include "kernels/lanes.hpp"

#ifndef ROCKCUT_SIMD_NS
#error "compile with -DROCKCUT_SIMD_NS=<isa>"
#endif

namespace rockcut::simd::ROCKCUT_SIMD_NS {

// engine/disc_kernels.cpp: the disc pass and the packing of the records.
double discs_pass(const DiscUpdate& u, size_t begin, size_t end, DiscVariant v);
void pack(const DiscSource& s, DiscHot* out, size_t begin, size_t end);

namespace {

// The lane helpers must melt into the loops: a call passes Vec4 through memory.
#define ROCKCUT_LANE inline __attribute__((always_inline))

using kernels::Mask;
using kernels::Mask4;
using kernels::select;
using kernels::Vec4;

// Lane access: one value (double) or four (Vec4). (MEM: contiguous)
template <class T>
ROCKCUT_LANE T load(const double* p);
template <>
ROCKCUT_LANE double load<double>(const double* p) {
  return *p;
}
template <>
ROCKCUT_LANE Vec4 load<Vec4>(const double* p) {
  Vec4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
ROCKCUT_LANE void store(double* p, double v) { *p = v; }
ROCKCUT_LANE void store(double* p, Vec4 v) { std::memcpy(p, &v, sizeof v); }
}  // namespace
}  // namespace rockcut::simd::ROCKCUT_SIMD_NS
