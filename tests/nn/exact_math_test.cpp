// The decoder's elementwise math (src/nn/exact_math.hpp): accurate, the same
// bits vectorized and not, and the same bits on every architecture (the
// fingerprints below are the x86-64 results; CI runs this under qemu-aarch64
// and on an emulated CPU without AVX2).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "exact_math.hpp"

namespace nlbtc::nn::detail {
namespace {

std::vector<float> inputs(float low, float high, int n) {
  std::vector<float> x;
  for (int i = 0; i < n; ++i) x.push_back(low + (high - low) * static_cast<float>(i) / static_cast<float>(n - 1));
  return x;
}

template <class T>
std::uint64_t fingerprint(const std::vector<T>& values) {
  using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a over the bit patterns
  for (T v : values) {
    h ^= std::bit_cast<Bits>(v);
    h *= 1099511628211ULL;
  }
  return h;
}

TEST(ExactMath, CloseToTheLibraryFunctions) {
  for (float x : inputs(-87.0f, 88.0f, 20001)) {
    const double e = std::exp(static_cast<double>(x));
    EXPECT_NEAR(exact::exp(x), e, 4e-7 * e) << x;
  }
  for (float x : inputs(-12.0f, 12.0f, 20001)) {
    EXPECT_NEAR(exact::tanh(x), std::tanh(static_cast<double>(x)), 3e-7) << x;
    EXPECT_NEAR(exact::logistic(x), 1.0 / (1.0 + std::exp(-static_cast<double>(x))), 3e-7) << x;
  }
  for (double x = 1e-300; x < 1e300; x *= 1.37) EXPECT_NEAR(exact::log(x), std::log(x), 2e-15 * std::fabs(std::log(x)) + 1e-15) << x;
}

TEST(ExactMath, SaturatesAndKeepsNaN) {
  EXPECT_EQ(exact::tanh(50.0f), 1.0f);
  EXPECT_EQ(exact::tanh(-50.0f), -1.0f);
  EXPECT_EQ(exact::logistic(-200.0f), 1.0f / (1.0f + exact::exp(88.0f)));
  EXPECT_EQ(exact::logistic(200.0f), 1.0f);
  EXPECT_TRUE(std::isnan(exact::exp(std::nanf(""))));
  EXPECT_EQ(exact::log(1.0), 0.0);
}

TEST(ExactMath, VectorizedLoopsGiveTheScalarBits) {
  const std::vector<float> x = inputs(-20.0f, 20.0f, 1003);  // not a multiple of the vector width
  std::vector<float> logistic = x, tanh = x, exp(x.size());
  exact::logistic_n(logistic.data(), static_cast<long>(x.size()));
  exact::tanh_n(tanh.data(), static_cast<long>(x.size()));
  exact::exp_n(x.data(), 3.0f, exp.data(), static_cast<long>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(logistic[i]), std::bit_cast<std::uint32_t>(exact::logistic(x[i]))) << x[i];
    EXPECT_EQ(std::bit_cast<std::uint32_t>(tanh[i]), std::bit_cast<std::uint32_t>(exact::tanh(x[i]))) << x[i];
    EXPECT_EQ(std::bit_cast<std::uint32_t>(exp[i]), std::bit_cast<std::uint32_t>(exact::exp(x[i] - 3.0f))) << x[i];
  }
}

// Measured on x86-64; any other architecture or CPU must give the same bits.
TEST(ExactMath, SameBitsOnEveryArchitecture) {
  std::vector<float> x = inputs(-30.0f, 30.0f, 100001);
  std::vector<float> logistic = x, tanh = x, exp(x.size());
  exact::logistic_n(logistic.data(), static_cast<long>(x.size()));
  exact::tanh_n(tanh.data(), static_cast<long>(x.size()));
  exact::exp_n(x.data(), 30.0f, exp.data(), static_cast<long>(x.size()));
  std::vector<double> log;
  for (float v : inputs(1.0f, 500.0f, 10001)) log.push_back(exact::log(static_cast<double>(v) * 1.0001));
  EXPECT_EQ(fingerprint(logistic), 0x594665a4ace4c1aaULL);
  EXPECT_EQ(fingerprint(tanh), 0x825eb402e44f8f2ULL);
  EXPECT_EQ(fingerprint(exp), 0xe0223de41eee5129ULL);
  EXPECT_EQ(fingerprint(log), 0xf663e68ca13a51e2ULL);
}

}  // namespace
}  // namespace nlbtc::nn::detail
