// The decoder's packed few-vector product against Eigen's, on shapes that
// exercise partial panels and every column-group size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "layers.hpp"

namespace nlbtc::nn::detail {
namespace {

TEST(PackedMatrix, MatchesEigenProduct) {
  for (int rows : {1, 15, 16, 17, 41, 600}) {
    for (int cols : {1, 7, 200}) {
      const Mat<float> w = Mat<float>::Random(rows, cols);
      const PackedMatrix packed(ConstMatMap<float>(w.data(), rows, cols));
      for (int n : {1, 2, 3, 4, 5, 6, 11}) {
        const Mat<float> x = Mat<float>::Random(cols, n + 2);
        Mat<float> out = Mat<float>::Constant(rows, n + 2, 42.0f);
        packed.multiply(x, n, out);
        const Mat<float> expected = w * x.leftCols(n);
        EXPECT_LT((out.leftCols(n) - expected).cwiseAbs().maxCoeff(), 1e-4f * static_cast<float>(cols))
            << rows << "x" << cols << " times " << n;
        EXPECT_EQ(out.col(n).maxCoeff(), 42.0f) << "wrote past column " << n;  // untouched beyond n
      }
    }
  }
}

// The kernels differ only in vector width and how many panels they run at
// once; each output entry is the same chain of fused multiply-adds, so every
// kernel this machine has must agree to the bit (decoding is then the same on
// every CPU). The expected values come from std::fma in column order.
TEST(PackedMatrix, EveryKernelComputesTheSameBits) {
  std::vector<PackedKernel> kernels;
  for (PackedKernel k : {PackedKernel::portable, PackedKernel::avx2, PackedKernel::avx512})
    if (packed_kernel_available(k)) kernels.push_back(k);
  ASSERT_FALSE(kernels.empty());
  for (int rows : {1, 16, 17, 75, 600}) {
    for (int cols : {1, 9, 200}) {
      const Mat<float> w = Mat<float>::Random(rows, cols);
      for (int n : {1, 2, 3, 4, 5, 7, 12}) {
        const Mat<float> x = Mat<float>::Random(cols, n);
        Mat<float> expected(rows, n);
        for (int c = 0; c < n; ++c)
          for (int r = 0; r < rows; ++r) {
            float sum = 0.0f;
            for (int j = 0; j < cols; ++j) sum = std::fma(w(r, j), x(j, c), sum);
            expected(r, c) = sum;
          }
        for (PackedKernel kernel : kernels) {
          const PackedMatrix packed(w, kernel);
          Mat<float> out = Mat<float>::Zero(rows, n);
          packed.multiply(x, n, out);
          EXPECT_EQ(std::memcmp(out.data(), expected.data(), sizeof(float) * static_cast<std::size_t>(rows * n)), 0)
              << "kernel " << static_cast<int>(kernel) << ", " << rows << "x" << cols << " times " << n
              << ": largest difference " << (out - expected).cwiseAbs().maxCoeff();
        }
      }
    }
  }
}

TEST(PackedMatrix, BestKernelIsAvailable) {
  EXPECT_TRUE(packed_kernel_available(best_packed_kernel()));
  EXPECT_EQ(PackedMatrix(Mat<float>::Ones(3, 3)).kernel(), best_packed_kernel());
}

TEST(PackedMatrix, AccumulatesAndPacksTransposesInDouble) {
  const Mat<double> w = Mat<double>::Random(23, 9);
  BasicPackedMatrix<double> packed;
  packed.pack(w.transpose());
  const Mat<double> x = Mat<double>::Random(23, 3);
  Mat<double> out = Mat<double>::Ones(9, 3);
  packed.multiply(x, 3, out, true);
  const Mat<double> expected = Mat<double>::Ones(9, 3) + w.transpose() * x;
  EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace nlbtc::nn::detail
