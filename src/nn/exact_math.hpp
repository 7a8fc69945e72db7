// The elementwise functions and reductions of decoding, computed with the
// same IEEE operations in the same order on every CPU and architecture, so the
// shipped model decodes to the same bits everywhere. Eigen's exp/tanh/logistic
// evaluate their polynomials with fused multiply-adds where the target has
// FMA and plain ones where not, and its sums are reordered by the vector
// width (4 lanes with SSE2 and NEON, 8 with AVX); libm's exp and log have
// per-CPU variants (glibc picks an FMA one at run time). Here: only +, -, *, /
// on floats (nlbtc_nn is compiled with -ffp-contract=off, so none is fused),
// comparisons and exact conversions; sums run from the first element to the
// last. Accuracy is a few ulp, far below what the model can tell apart.
// Internal header.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

namespace nlbtc::nn::detail::exact {

// Each function is written once for a float and for a vector of floats
// (GCC/Clang vector extensions: SSE2 on x86-64, NEON on aarch64): every lane
// does the operations the scalar version does, so the loops below give the
// same bits vectorized or not, and branch-free selects stand in for branches.
using FloatVec = float __attribute__((vector_size(16)));
using IntVec = std::int32_t __attribute__((vector_size(16)));
inline constexpr int kLanes = sizeof(FloatVec) / sizeof(float);

inline std::int32_t truncate(float x) { return static_cast<std::int32_t>(x); }
inline IntVec truncate(FloatVec x) { return __builtin_convertvector(x, IntVec); }
inline float to_float(std::int32_t x) { return static_cast<float>(x); }
inline FloatVec to_float(IntVec x) { return __builtin_convertvector(x, FloatVec); }
inline float from_bits(std::int32_t x) { return std::bit_cast<float>(x); }
inline FloatVec from_bits(IntVec x) { return reinterpret_cast<FloatVec>(x); }

// e^x, Cephes' expf (range reduction by ln 2 in two parts, degree-5
// polynomial), saturating: x is clamped to [-87, 88] (decoding only takes
// e^x of x <= 0 and of logistic/tanh arguments, where the clamp changes
// nothing the model can tell).
template <class F>
F exp(F x) {
  const F zero{};
  F c = x != x ? zero : x;  // NaN: computed on 0, returned as NaN below
  c = c < zero - 87.0f ? zero - 87.0f : c;
  c = c > zero + 88.0f ? zero + 88.0f : c;
  const F scaled = c * 1.44269504088896341f + 0.5f;
  auto k = truncate(scaled);  // floor(scaled): truncation, then one down for negatives
  k = to_float(k) > scaled ? k - 1 : k;
  const F kf = to_float(k);
  F r = c - kf * 0.693359375f;  // ln 2 = 0.693359375 - 2.12194440e-4 (the first part has 9 bits: exact)
  r = r - kf * -2.12194440e-4f;
  const F z = r * r;
  F p = zero + 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  p = p * z + r + 1.0f;
  // k is in [-126, 127], so 2^k is a normal float built from its bits.
  const F result = p * from_bits((k + 127) << 23);
  return x != x ? x : result;
}

// tanh, Cephes' tanhf: an odd polynomial below 0.625, 1 - 2 / (e^2|x| + 1)
// above (both computed, one selected).
template <class F>
F tanh(F x) {
  const F zero{};
  const F ax = x < zero ? -x : x;
  F far = 1.0f - 2.0f / (exp(ax + ax) + 1.0f);  // exp saturates: 1 for large |x|
  far = x < zero ? -far : far;
  const F z = x * x;
  F p = zero - 5.70498872745e-3f;
  p = p * z + 2.06390887954e-2f;
  p = p * z - 5.37397155531e-2f;
  p = p * z + 1.33314422036e-1f;
  p = p * z - 3.33332819422e-1f;
  const F near = p * z * x + x;
  return ax >= zero + 0.625f ? far : near;
}

template <class F>
F logistic(F x) {
  return 1.0f / (1.0f + exp(-x));
}

// out[i] = f(in[i]) over n floats (in == out allowed): whole vectors, then the rest one by one.
template <class Function>
void map_n(const float* in, float* out, long n, Function f) {
  long i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    FloatVec v;
    __builtin_memcpy(&v, in + i, sizeof v);
    v = f(v);
    __builtin_memcpy(out + i, &v, sizeof v);
  }
  for (; i < n; ++i) out[i] = f(in[i]);
}

inline void logistic_n(float* x, long n) {
  map_n(x, x, n, [](auto v) { return logistic(v); });
}
inline void tanh_n(float* x, long n) {
  map_n(x, x, n, [](auto v) { return tanh(v); });
}
// out[i] = e^(in[i] - shift).
inline void exp_n(const float* in, float shift, float* out, long n) {
  map_n(in, out, n, [shift](auto v) { return exp(v - shift); });
}

// Natural logarithm of a positive normal double: x = 2^e m with m in
// [sqrt(1/2), sqrt(2)), log m = 2 atanh(s) with s = (m - 1) / (m + 1), |s| <
// 0.172, summed to s^21 (truncation error below 1e-17).
inline double log(double x) {
  if (!(x > 0.0) || x == std::numeric_limits<double>::infinity())
    return x == 0.0 ? -std::numeric_limits<double>::infinity() : x > 0.0 ? x : std::numeric_limits<double>::quiet_NaN();
  const auto bits = std::bit_cast<std::uint64_t>(x);
  int e = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1, 2)
  if (e == -1023) return log(x * 0x1p54) - 54.0 * 0.6931471805599453;  // subnormal: not reached by decoding
  if (m > 1.4142135623730951) {
    m *= 0.5;
    ++e;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 21.0;
  for (int n = 19; n >= 3; n -= 2) p = p * s2 + 1.0 / n;
  const double log_m = 2.0 * s + 2.0 * s * s2 * p;
  // ln 2 in two parts: e * the first (32 bits) is exact.
  const double ed = static_cast<double>(e);
  return ed * 0.6931471803691238 + (log_m + ed * 1.9082149292705877e-10);
}

}  // namespace nlbtc::nn::detail::exact
