// Matrix times a few vectors, for decoding. A beam has 1-10 hypotheses:
// Eigen's GEMM spends more time packing the weight matrix than multiplying,
// and one GEMV per hypothesis streams the weights once per hypothesis. Here
// the weights are packed once, at load time, in panels of 16 rows (each
// column's 16 entries contiguous), and every panel is multiplied with up to 5
// vectors in registers, so the weights are read once per step. Internal header.
#pragma once

#include <algorithm>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

namespace nlbtc::nn::detail {

template <class T>
class BasicPackedMatrix {
 public:
  static constexpr int kPanel = 16;
  static constexpr int kMaxColumns = 5;  // vectors per pass (register budget)

  BasicPackedMatrix() = default;
  template <class Source>
  explicit BasicPackedMatrix(const Source& w) {
    pack(w);
  }
  // Repacks in place (no allocation once the size is known): the trainer
  // repacks its recurrent weights after every update.
  template <class Source>
  void pack(const Source& w) {
    rows_ = static_cast<int>(w.rows());
    cols_ = static_cast<int>(w.cols());
    const int panels = (rows_ + kPanel - 1) / kPanel;
    data_.resize(static_cast<std::size_t>(panels) * kPanel * cols_);
    for (int p = 0; p < panels; ++p) {
      T* panel = data_.data() + static_cast<std::size_t>(p) * cols_ * kPanel;
      const int valid = std::min(kPanel, rows_ - p * kPanel);
      for (int j = 0; j < cols_; ++j) {
        for (int r = 0; r < valid; ++r) panel[j * kPanel + r] = w(p * kPanel + r, j);
        for (int r = valid; r < kPanel; ++r) panel[j * kPanel + r] = T(0);
      }
    }
  }

  int rows() const { return rows_; }
  int cols() const { return cols_; }

  // out.leftCols(n) = W * in.leftCols(n), or += with accumulate. `in` and
  // `out` are column blocks (contiguous columns, any outer stride).
  template <class In, class Out>
  void multiply(const In& in, int n, Out&& out, bool accumulate = false) const {
    for (int first = 0; first < n; first += kMaxColumns) {
      const int k = std::min(kMaxColumns, n - first);
      switch (k) {
        case 1: run<1>(in, first, out, accumulate); break;
        case 2: run<2>(in, first, out, accumulate); break;
        case 3: run<3>(in, first, out, accumulate); break;
        case 4: run<4>(in, first, out, accumulate); break;
        default: run<5>(in, first, out, accumulate); break;
      }
    }
  }

 private:
  template <int K, class In, class Out>
  void run(const In& in, int first, Out& out, bool accumulate) const {
    const int panels = (rows_ + kPanel - 1) / kPanel;
    const T* x[K];
    T* y[K];
    for (int k = 0; k < K; ++k) {
      x[k] = in.col(first + k).data();
      y[k] = out.col(first + k).data();
    }
    alignas(64) T acc[K][kPanel];
    for (int p = 0; p < panels; ++p) {
      const T* panel = data_.data() + static_cast<std::size_t>(p) * cols_ * kPanel;
      panel_kernel<K>(panel, x, acc);
      const int valid = std::min(kPanel, rows_ - p * kPanel);
      for (int k = 0; k < K; ++k) {
        T* dst = y[k] + p * kPanel;
        if (accumulate) {
          for (int r = 0; r < valid; ++r) dst[r] += acc[k][r];
        } else {
          std::copy(acc[k], acc[k] + valid, dst);
        }
      }
    }
  }

  template <int K>
  void panel_kernel(const T* panel, const T* const* x, T (&acc)[K][kPanel]) const {
#if defined(__AVX2__) && defined(__FMA__)
    if constexpr (std::is_same_v<T, float>) {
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
    return;
    }
#endif
    // Element-wise across the panel's rows: compilers vectorize this as is.
    for (int k = 0; k < K; ++k) std::fill(acc[k], acc[k] + kPanel, T(0));
    for (int j = 0; j < cols_; ++j) {
      const T* w = panel + j * kPanel;
      for (int k = 0; k < K; ++k) {
        const T b = x[k][j];
        for (int r = 0; r < kPanel; ++r) acc[k][r] += w[r] * b;
      }
    }
  }

  int rows_ = 0, cols_ = 0;
  std::vector<T> data_;
};

using PackedMatrix = BasicPackedMatrix<float>;

}  // namespace nlbtc::nn::detail
