// rockcut kernels: the arithmetic the laws use, for one value (double) or four SIMD
// lanes (Vec4, GCC/Clang vector extensions: AVX2 registers where the target has them,
// two SSE2 registers where it does not). The laws in contact_laws.hpp are written once
// against these helpers, so the scalar path, the vector path and the tests evaluate the
// same expressions: every operation is the IEEE one, lane by lane, so both give the
// same bits.
//
// Functions here and in the other kernels/ headers are `static inline`: the engine
// compiles its hot loops once per instruction set (engine/step_kernels.cpp), and an
// inline function with external linkage emitted out of line in the AVX2 copy could be
// the one the linker keeps for every caller, on a CPU without AVX2.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

// Vec4 functions are only called where the ISA has 32-byte registers or splits them; the
// ABI note GCC gives for their declarations elsewhere does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace rockcut::kernels {

using Vec4 = double __attribute__((vector_size(32)));
using Mask4 = int64_t __attribute__((vector_size(32)));  // lanes all ones or all zeros

// The comparison result type of a number type.
template <class T>
struct MaskOf {
  using type = bool;
};
template <>
struct MaskOf<Vec4> {
  using type = Mask4;
};
template <class T>
using Mask = typename MaskOf<T>::type;

static inline __attribute__((always_inline)) double select(bool m, double a, double b) {
  return m ? a : b;
}
static inline __attribute__((always_inline)) Vec4 select(Mask4 m, Vec4 a, Vec4 b) {
  return m ? a : b;
}

// |x| as std::fabs: the sign bit cleared (so -0.0 gives +0.0).
static inline __attribute__((always_inline)) double abs_of(double x) { return std::fabs(x); }
static inline __attribute__((always_inline)) Vec4 abs_of(Vec4 x) {
  Mask4 bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits &= Mask4{} + INT64_MAX;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

static inline __attribute__((always_inline)) double sqrt_of(double x) { return std::sqrt(x); }
static inline __attribute__((always_inline)) Vec4 sqrt_of(Vec4 x) {
  for (int l = 0; l < 4; ++l) x[l] = std::sqrt(x[l]);
  return x;
}

// Logical operations on masks: && and || on bool, bitwise on lane masks (which also
// evaluates both sides, as SIMD lanes do).
static inline __attribute__((always_inline)) bool both(bool a, bool b) { return a & b; }
static inline __attribute__((always_inline)) Mask4 both(Mask4 a, Mask4 b) { return a & b; }
static inline __attribute__((always_inline)) bool either(bool a, bool b) { return a | b; }
static inline __attribute__((always_inline)) Mask4 either(Mask4 a, Mask4 b) { return a | b; }
static inline __attribute__((always_inline)) bool negate(bool a) { return !a; }
static inline __attribute__((always_inline)) Mask4 negate(Mask4 a) { return ~a; }

static inline __attribute__((always_inline)) Vec4 broadcast(double v) { return Vec4{} + v; }

}  // namespace rockcut::kernels
