// The decoder's packed few-vector product against Eigen's, on shapes that
// exercise partial panels and every column-group size.
#include <gtest/gtest.h>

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
