// Matrix times a few vectors, for decoding. A beam has 1-10 hypotheses:
// Eigen's GEMM spends more time packing the weight matrix than multiplying,
// and one GEMV per hypothesis streams the weights once per hypothesis. Here
// the weights are packed once, at load time, in panels of 16 rows (each
// column's 16 entries contiguous), and every panel is multiplied with up to 5
// vectors in registers, so the weights are read once per step. Internal header.
#pragma once

#include <algorithm>
#include <vector>

#include "layers.hpp"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace nlbtc::nn::detail {

class PackedMatrix {
 public:
  static constexpr int kPanel = 16;
  static constexpr int kMaxColumns = 5;  // vectors per pass (register budget)

  PackedMatrix() = default;
  explicit PackedMatrix(const ConstMatMap<float>& w)
      : rows_(static_cast<int>(w.rows())), cols_(static_cast<int>(w.cols())) {
    const int panels = (rows_ + kPanel - 1) / kPanel;
    data_.assign(static_cast<std::size_t>(panels) * kPanel * cols_, 0.0f);
    for (int p = 0; p < panels; ++p)
      for (int j = 0; j < cols_; ++j)
        for (int r = 0; r < kPanel && p * kPanel + r < rows_; ++r)
          data_[(static_cast<std::size_t>(p) * cols_ + j) * kPanel + r] = w(p * kPanel + r, j);
  }

  int rows() const { return rows_; }
  int cols() const { return cols_; }

  // out.leftCols(n) = W * in.leftCols(n).
  void multiply(const Mat<float>& in, int n, Mat<float>& out) const {
    for (int first = 0; first < n; first += kMaxColumns) {
      const int k = std::min(kMaxColumns, n - first);
      switch (k) {
        case 1: run<1>(in, first, out); break;
        case 2: run<2>(in, first, out); break;
        case 3: run<3>(in, first, out); break;
        case 4: run<4>(in, first, out); break;
        default: run<5>(in, first, out); break;
      }
    }
  }

 private:
  template <int K>
  void run(const Mat<float>& in, int first, Mat<float>& out) const {
    const int panels = (rows_ + kPanel - 1) / kPanel;
    const float* x[K];
    for (int k = 0; k < K; ++k) x[k] = in.col(first + k).data();
    alignas(32) float acc[K][kPanel];
    for (int p = 0; p < panels; ++p) {
      const float* panel = data_.data() + static_cast<std::size_t>(p) * cols_ * kPanel;
      panel_kernel<K>(panel, x, acc);
      const int valid = std::min(kPanel, rows_ - p * kPanel);
      for (int k = 0; k < K; ++k) std::copy(acc[k], acc[k] + valid, out.col(first + k).data() + p * kPanel);
    }
  }

  template <int K>
  void panel_kernel(const float* panel, const float* const* x, float (&acc)[K][kPanel]) const {
#if defined(__AVX2__) && defined(__FMA__)
    __m256 lo[K], hi[K];
    for (int k = 0; k < K; ++k) lo[k] = hi[k] = _mm256_setzero_ps();
    for (int j = 0; j < cols_; ++j) {
      const __m256 w0 = _mm256_loadu_ps(panel + j * kPanel);
      const __m256 w1 = _mm256_loadu_ps(panel + j * kPanel + 8);
      for (int k = 0; k < K; ++k) {
        const __m256 b = _mm256_broadcast_ss(x[k] + j);
        lo[k] = _mm256_fmadd_ps(w0, b, lo[k]);
        hi[k] = _mm256_fmadd_ps(w1, b, hi[k]);
      }
    }
    for (int k = 0; k < K; ++k) {
      _mm256_store_ps(acc[k], lo[k]);
      _mm256_store_ps(acc[k] + 8, hi[k]);
    }
#else
    // Element-wise across the panel's rows: compilers vectorize this as is.
    for (int k = 0; k < K; ++k) std::fill(acc[k], acc[k] + kPanel, 0.0f);
    for (int j = 0; j < cols_; ++j) {
      const float* w = panel + j * kPanel;
      for (int k = 0; k < K; ++k) {
        const float b = x[k][j];
        for (int r = 0; r < kPanel; ++r) acc[k][r] += w[r] * b;
      }
    }
#endif
  }

  int rows_ = 0, cols_ = 0;
  std::vector<float> data_;
};

}  // namespace nlbtc::nn::detail
