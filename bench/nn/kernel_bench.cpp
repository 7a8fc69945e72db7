// The decoder's few-vector product (src/nn/packed_matrix.hpp) per kernel and
// number of vectors, on the shipped model's largest step matrix (the decoder
// GRU's recurrent weights, 600 x 200). Arguments: kernel (0 portable, 1 AVX2,
// 2 AVX-512), vectors.
#include <benchmark/benchmark.h>

#include "packed_matrix.hpp"

namespace {

using nlbtc::nn::detail::PackedKernel;
using nlbtc::nn::detail::PackedMatrix;
using Mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;

void BM_PackedMultiply(benchmark::State& state) {
  const auto kernel = static_cast<PackedKernel>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  if (!nlbtc::nn::detail::packed_kernel_available(kernel)) {
    state.SkipWithError("kernel not available on this CPU or build");
    return;
  }
  const Mat w = Mat::Random(600, 200);
  const PackedMatrix packed(w, kernel);
  const Mat x = Mat::Random(200, n);
  Mat out(600, n);
  for (auto _ : state) {
    packed.multiply(x, n, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * 600 * 200 * n, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_PackedMultiply)->ArgsProduct({{0, 1, 2}, {1, 2, 3, 4, 5}})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
