// Matrix times a few vectors, for decoding. A beam has 1-10 hypotheses:
// Eigen's GEMM spends more time packing the weight matrix than multiplying,
// and one GEMV per hypothesis streams the weights once per hypothesis. Here
// the weights are packed once, at load time, in panels of 16 rows (each
// column's 16 entries contiguous), and every panel is multiplied with up to 5
// vectors in registers, so the weights are read once per step.
//
// Every kernel computes each output entry as the same chain of fused
// multiply-adds over the columns in order, so the portable, AVX2 and AVX-512
// kernels give bit-identical results: a build decodes the same on every CPU
// it runs on, whichever kernel that CPU supports, and the portable kernel
// (std::fma, which is exact everywhere) gives the same bits on aarch64. The
// AVX2 and AVX-512 kernels are compiled for their instruction sets whatever
// the build targets (target attributes) and only called on CPUs that have
// them, so the default build runs on any x86-64. Internal header.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define NLBTC_NN_X86_KERNELS 1
#endif

namespace nlbtc::nn::detail {

enum class PackedKernel { portable, avx2, avx512 };

inline const char* packed_kernel_name(PackedKernel kernel) {
  switch (kernel) {
    case PackedKernel::portable: return "portable";
    case PackedKernel::avx2: return "avx2";
    case PackedKernel::avx512: return "avx512";
  }
  return "?";
}

// Whether this CPU runs `kernel` (whatever the build targets).
inline bool packed_kernel_available(PackedKernel kernel) {
  switch (kernel) {
    case PackedKernel::portable: return true;
    case PackedKernel::avx2:
#if defined(NLBTC_NN_X86_KERNELS)
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
      return false;
#endif
    case PackedKernel::avx512:
#if defined(NLBTC_NN_X86_KERNELS)
      return __builtin_cpu_supports("avx512f");
#else
      return false;
#endif
  }
  return false;
}

// The fastest kernel this CPU runs, unless the build switched it off or the
// environment asks for another one the CPU runs (NLBTC_NN_KERNEL=portable,
// avx2 or avx512: to compare kernels in one binary; they give the same bits).
inline PackedKernel best_packed_kernel() {
  if (const char* requested = std::getenv("NLBTC_NN_KERNEL")) {
    const std::string_view name(requested);
    for (PackedKernel k : {PackedKernel::portable, PackedKernel::avx2, PackedKernel::avx512})
      if (name == packed_kernel_name(k) && packed_kernel_available(k)) return k;
  }
#if !defined(NLBTC_NN_NO_AVX512)
  if (packed_kernel_available(PackedKernel::avx512)) return PackedKernel::avx512;
#endif
#if !defined(NLBTC_NN_NO_AVX2)
  if (packed_kernel_available(PackedKernel::avx2)) return PackedKernel::avx2;
#endif
  return PackedKernel::portable;
}

template <class T>
class BasicPackedMatrix {
 public:
  static constexpr int kPanel = 16;
  static constexpr int kMaxColumns = 5;  // vectors per pass (register budget)

  BasicPackedMatrix() = default;
  template <class Source>
  explicit BasicPackedMatrix(const Source& w, PackedKernel kernel = best_packed_kernel()) : kernel_(kernel) {
    pack(w);
  }
  // Repacks in place (no allocation once the size is known): the trainer
  // repacks its recurrent weights after every update.
  template <class Source>
  void pack(const Source& source) {
    // A product expression is evaluated once here, not once per element read;
    // maps and transposes stay views.
    const typename Eigen::internal::nested_eval<Source, kPanel>::type w(source);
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
  PackedKernel kernel() const { return kernel_; }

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
  // With few vectors one panel gives too few independent accumulators to
  // hide the FMA latency (greedy decoding: one chain per 8 rows), so P panels
  // run side by side; the result does not depend on P. The AVX-512 kernel
  // has 32 registers and one per panel column: 4 panels measured best for
  // every K on the development machine (bench/nn/kernel_bench).
  static constexpr int avx2_panels(int k) { return k == 1 ? 4 : k == 2 ? 2 : 1; }
  static constexpr int avx512_panels(int) { return 4; }

  template <int K, class In, class Out>
  void run(const In& in, int first, Out& out, bool accumulate) const {
    const T* x[K];
    T* y[K];
    for (int k = 0; k < K; ++k) {
      x[k] = in.col(first + k).data();
      y[k] = out.col(first + k).data();
    }
    if constexpr (std::is_same_v<T, float>) {
#if defined(NLBTC_NN_X86_KERNELS)
      if (kernel_ == PackedKernel::avx512) return run_panels<PackedKernel::avx512, K, avx512_panels(K)>(x, y, accumulate);
      if (kernel_ == PackedKernel::avx2) return run_panels<PackedKernel::avx2, K, avx2_panels(K)>(x, y, accumulate);
#endif
    }
    run_panels<PackedKernel::portable, K, 1>(x, y, accumulate);
  }

  template <PackedKernel F, int K, int P>
  void run_panels(const T* const* x, T* const* y, bool accumulate) const {
    const int panels = (rows_ + kPanel - 1) / kPanel;
    int p = 0;
    for (; p + P <= panels; p += P) store<F, K, P>(p, x, y, accumulate);
    // The last panels together too: alone, each would be one latency-bound chain.
    static_assert(P <= 4, "the remainder switch below covers up to 3 panels");
    if constexpr (P > 1) {
      switch (panels - p) {
        case 0: break;
        case 1: store<F, K, 1>(p, x, y, accumulate); break;
        case 2: store<F, K, 2>(p, x, y, accumulate); break;
        default: store<F, K, 3>(p, x, y, accumulate); break;
      }
    }
  }

  // acc[q][k] = panel (first + q) times x[k], for P consecutive panels.
  template <PackedKernel F, int K, int P>
  void kernel(const T* panels, const T* const* x, T (&acc)[P][K][kPanel]) const {
#if defined(NLBTC_NN_X86_KERNELS)
    if constexpr (F == PackedKernel::avx512 && std::is_same_v<T, float>) return avx512_kernel<K, P>(panels, x, acc);
    if constexpr (F == PackedKernel::avx2 && std::is_same_v<T, float>) return avx2_kernel<K, P>(panels, x, acc);
#endif
    portable_kernel<K, P>(panels, x, acc);
  }

  template <PackedKernel F, int K, int P>
  void store(int first_panel, const T* const* x, T* const* y, bool accumulate) const {
    alignas(64) T acc[P][K][kPanel];
    kernel<F, K, P>(data_.data() + static_cast<std::size_t>(first_panel) * cols_ * kPanel, x, acc);
    for (int q = 0; q < P; ++q) {
      const int row = (first_panel + q) * kPanel;
      const int valid = std::min(kPanel, rows_ - row);
      for (int k = 0; k < K; ++k) {
        T* dst = y[k] + row;
        if (accumulate) {
          for (int r = 0; r < valid; ++r) dst[r] += acc[q][k][r];
        } else {
          std::copy(acc[q][k], acc[q][k] + valid, dst);
        }
      }
    }
  }

  template <int K, int P>
  void portable_kernel(const T* panels, const T* const* x, T (&acc)[P][K][kPanel]) const {
    const std::size_t stride = static_cast<std::size_t>(cols_) * kPanel;
    for (int q = 0; q < P; ++q)
      for (int k = 0; k < K; ++k) std::fill(acc[q][k], acc[q][k] + kPanel, T(0));
    for (int j = 0; j < cols_; ++j) {
      for (int q = 0; q < P; ++q) {
        const T* w = panels + q * stride + j * kPanel;
        for (int k = 0; k < K; ++k) {
          const T b = x[k][j];
          for (int r = 0; r < kPanel; ++r) acc[q][k][r] = std::fma(w[r], b, acc[q][k][r]);
        }
      }
    }
  }

#if defined(NLBTC_NN_X86_KERNELS)
  // Compiled for AVX2 + FMA whatever the build targets; only called when the
  // CPU has both (best_packed_kernel).
  template <int K, int P>
  __attribute__((target("avx2,fma"))) void avx2_kernel(const T* panels, const T* const* x,
                                                        T (&acc)[P][K][kPanel]) const {
    const std::size_t stride = static_cast<std::size_t>(cols_) * kPanel;
    const int cols = cols_;
    __m256 lo[P][K], hi[P][K];
    for (int q = 0; q < P; ++q)
      for (int k = 0; k < K; ++k) lo[q][k] = hi[q][k] = _mm256_setzero_ps();
    // Keep the live operands within the 16 ymm registers: hold whichever of
    // the broadcasts (K) or the weight rows (2P) are fewer.
    for (int j = 0; j < cols; ++j) {
      if constexpr (K <= 2 * P) {
        __m256 b[K];
        for (int k = 0; k < K; ++k) b[k] = _mm256_broadcast_ss(x[k] + j);
        for (int q = 0; q < P; ++q) {
          const T* w = panels + q * stride + j * kPanel;
          const __m256 w0 = _mm256_loadu_ps(w);
          const __m256 w1 = _mm256_loadu_ps(w + 8);
          for (int k = 0; k < K; ++k) {
            lo[q][k] = _mm256_fmadd_ps(w0, b[k], lo[q][k]);
            hi[q][k] = _mm256_fmadd_ps(w1, b[k], hi[q][k]);
          }
        }
      } else {
        __m256 w0[P], w1[P];
        for (int q = 0; q < P; ++q) {
          w0[q] = _mm256_loadu_ps(panels + q * stride + j * kPanel);
          w1[q] = _mm256_loadu_ps(panels + q * stride + j * kPanel + 8);
        }
        for (int k = 0; k < K; ++k) {
          const __m256 b = _mm256_broadcast_ss(x[k] + j);
          for (int q = 0; q < P; ++q) {
            lo[q][k] = _mm256_fmadd_ps(w0[q], b, lo[q][k]);
            hi[q][k] = _mm256_fmadd_ps(w1[q], b, hi[q][k]);
          }
        }
      }
    }
    for (int q = 0; q < P; ++q)
      for (int k = 0; k < K; ++k) {
        _mm256_store_ps(acc[q][k], lo[q][k]);
        _mm256_store_ps(acc[q][k] + 8, hi[q][k]);
      }
  }
#endif

#if defined(NLBTC_NN_X86_KERNELS)
  // Compiled for AVX-512 whatever the build targets; only called when the
  // CPU has it (best_packed_kernel). A panel column is one zmm register.
  template <int K, int P>
  __attribute__((target("avx512f"))) void avx512_kernel(const T* panels, const T* const* x,
                                                         T (&acc)[P][K][kPanel]) const {
    const std::size_t stride = static_cast<std::size_t>(cols_) * kPanel;
    const int cols = cols_;
    __m512 sum[P][K];
    for (int q = 0; q < P; ++q)
      for (int k = 0; k < K; ++k) sum[q][k] = _mm512_setzero_ps();
    for (int j = 0; j < cols; ++j) {
      __m512 w[P];
      for (int q = 0; q < P; ++q) {
        w[q] = _mm512_loadu_ps(panels + q * stride + j * kPanel);
        // Keeps the weights in a register: left alone, GCC folds the load
        // into each of the K multiply-adds and the loop becomes load-bound.
        asm("" : "+v"(w[q]));
      }
      for (int k = 0; k < K; ++k) {
        const __m512 b = _mm512_set1_ps(x[k][j]);
        for (int q = 0; q < P; ++q) sum[q][k] = _mm512_fmadd_ps(w[q], b, sum[q][k]);
      }
    }
    for (int q = 0; q < P; ++q)
      for (int k = 0; k < K; ++k) _mm512_store_ps(acc[q][k], sum[q][k]);
  }
#endif

  PackedKernel kernel_ = best_packed_kernel();
  int rows_ = 0, cols_ = 0;
  std::vector<T> data_;
};

using PackedMatrix = BasicPackedMatrix<float>;

}  // namespace nlbtc::nn::detail
