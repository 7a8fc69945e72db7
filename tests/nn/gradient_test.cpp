// Numeric gradient checks (central differences, double precision) for every
// layer on its own and for the whole model: these prove the backward passes.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "network.hpp"

namespace nlbtc::nn::detail {
namespace {

using M = Mat<double>;
constexpr double kStep = 1e-5;
constexpr double kTolerance = 1e-6;

struct Rng {
  std::mt19937_64 engine{12345};
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine() >> 11) * 0x1.0p-53;
  }
  M matrix(Eigen::Index rows, Eigen::Index cols, double scale = 0.5) {
    M m(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = uniform(-scale, scale);
    return m;
  }
  std::vector<double> vector(std::size_t n, double scale = 0.5) {
    std::vector<double> v(n);
    for (double& x : v) x = uniform(-scale, scale);
    return v;
  }
};

// Relative error |a - n| / max(|a|, |n|), with a floor so that entries whose
// gradient is ~0 are compared absolutely.
double relative_error(double analytic, double numeric) {
  return std::abs(analytic - numeric) / std::max({std::abs(analytic), std::abs(numeric), 1e-3});
}

// Perturbs each entry of `values` and compares the central difference of
// `loss` with `analytic`. Reports the worst entry.
void expect_gradient(const char* what, double* values, std::size_t n, const std::vector<double>& analytic,
                     const std::function<double()>& loss) {
  ASSERT_EQ(analytic.size(), n) << what;
  double worst = 0;
  std::size_t worst_at = 0;
  bool any_nonzero = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double saved = values[i];
    values[i] = saved + kStep;
    const double up = loss();
    values[i] = saved - kStep;
    const double down = loss();
    values[i] = saved;
    const double numeric = (up - down) / (2 * kStep);
    const double err = relative_error(analytic[i], numeric);
    if (std::abs(numeric) > 1e-6) any_nonzero = true;
    if (err > worst) {
      worst = err;
      worst_at = i;
    }
  }
  EXPECT_LT(worst, kTolerance) << what << ": worst relative error at entry " << worst_at << " of " << n;
  EXPECT_TRUE(any_nonzero) << what << ": the gradient is identically zero, the check proves nothing";
}

std::vector<double> as_vector(const M& m, Eigen::Index cols) {
  const M block = m.leftCols(cols);
  return std::vector<double>(block.data(), block.data() + block.size());
}

double weighted_sum(const M& out, Eigen::Index cols, const M& weights) {
  return (out.leftCols(cols).array() * weights.array()).sum();
}

TEST(GradientCheck, Embedding) {
  Rng rng;
  M table = rng.matrix(4, 6);
  const std::vector<int> ids = {0, 3, 3, 5, 1};
  const M upstream = rng.matrix(4, 5);
  auto loss = [&] {
    M out;
    embedding_forward(ConstMatMap<double>(table.data(), 4, 6), ids, out);
    return weighted_sum(out, 5, upstream);
  };
  M grad = M::Zero(4, 6);
  MatMap<double> grad_map(grad.data(), 4, 6);
  embedding_backward(ids, upstream, grad_map);
  expect_gradient("embedding table", table.data(), table.size(), as_vector(grad, 6), loss);
}

TEST(GradientCheck, DropoutWithFixedMask) {
  Rng rng;
  M x = rng.matrix(5, 4);
  M mask(5, 4);
  for (Eigen::Index j = 0; j < 4; ++j)
    for (Eigen::Index i = 0; i < 5; ++i) mask(i, j) = (i + 2 * j) % 3 == 0 ? 0.0 : 2.0;
  const M upstream = rng.matrix(5, 4);
  auto loss = [&] {
    M y = x;
    dropout_apply(y, 4, mask);
    return weighted_sum(y, 4, upstream);
  };
  M dx = upstream;
  dropout_apply(dx, 4, mask);
  expect_gradient("dropout input", x.data(), x.size(), as_vector(dx, 4), loss);
}

// A GRU over a padded batch: 3 items of lengths 4, 2 and 3 (mask zeros).
struct GruSetup {
  Eigen::Index D = 3, H = 4, T = 4, B = 3;
  M wx, wh, bx, bh, x, h0, mask, upstream;
  explicit GruSetup(Rng& rng) {
    wx = rng.matrix(3 * H, D);
    wh = rng.matrix(3 * H, H);
    bx = rng.matrix(3 * H, 1);
    bh = rng.matrix(3 * H, 1);
    x = rng.matrix(D, T * B, 1.0);
    h0 = rng.matrix(H, B);
    mask = M::Ones(T, B);
    mask(2, 1) = mask(3, 1) = 0;
    mask(3, 2) = 0;
    upstream = rng.matrix(H, T * B);
  }
  RecurrentWeights<double> weights() const {
    return {ConstMatMap<double>(wx.data(), wx.rows(), wx.cols()), ConstMatMap<double>(wh.data(), wh.rows(), wh.cols()),
            ConstMatMap<double>(bx.data(), bx.rows(), 1), ConstMatMap<double>(bh.data(), bh.rows(), 1)};
  }
};

void check_gru(bool reverse) {
  Rng rng;
  GruSetup s(rng);
  auto loss = [&] {
    RecurrentCache<double> cache;
    gru_forward(s.weights(), s.x, s.mask, s.h0, s.T, s.B, reverse, cache);
    return weighted_sum(cache.out, s.T * s.B, s.upstream);
  };
  RecurrentCache<double> cache;
  gru_forward(s.weights(), s.x, s.mask, s.h0, s.T, s.B, reverse, cache);
  M gwx = M::Zero(s.wx.rows(), s.wx.cols()), gwh = M::Zero(s.wh.rows(), s.wh.cols());
  M gbx = M::Zero(s.bx.rows(), 1), gbh = M::Zero(s.bh.rows(), 1), dx;
  RecurrentGrads<double> g{MatMap<double>(gwx.data(), gwx.rows(), gwx.cols()),
                     MatMap<double>(gwh.data(), gwh.rows(), gwh.cols()), MatMap<double>(gbx.data(), gbx.rows(), 1),
                     MatMap<double>(gbh.data(), gbh.rows(), 1)};
  gru_backward(s.weights(), s.x, s.mask, s.upstream, cache, g, dx);
  expect_gradient("gru wx", s.wx.data(), s.wx.size(), as_vector(gwx, gwx.cols()), loss);
  expect_gradient("gru wh", s.wh.data(), s.wh.size(), as_vector(gwh, gwh.cols()), loss);
  expect_gradient("gru bx", s.bx.data(), s.bx.size(), as_vector(gbx, 1), loss);
  expect_gradient("gru bh", s.bh.data(), s.bh.size(), as_vector(gbh, 1), loss);
  expect_gradient("gru input", s.x.data(), s.x.size(), as_vector(dx, s.T * s.B), loss);
  expect_gradient("gru initial state", s.h0.data(), s.h0.size(), as_vector(cache.d_h0, s.B), loss);
}

TEST(GradientCheck, GruForwardDirectionWithPadding) { check_gru(false); }
TEST(GradientCheck, GruReverseDirectionWithPadding) { check_gru(true); }

// An LSTM over the same padded batch (4 gate blocks): every weight, the
// inputs, the initial state and memory cell, with gradient flowing into the
// final memory cell too (as it does from the decoder into the encoder).
struct LstmSetup : GruSetup {
  M c0, upstream_cell;
  explicit LstmSetup(Rng& rng) : GruSetup(rng) {
    wx = rng.matrix(4 * H, D);
    wh = rng.matrix(4 * H, H);
    bx = rng.matrix(4 * H, 1);
    bh = rng.matrix(4 * H, 1);
    c0 = rng.matrix(H, B);
    upstream_cell = rng.matrix(H, B);
  }
};

void check_lstm(bool reverse) {
  Rng rng;
  LstmSetup s(rng);
  // The final memory cell: the last step run's block (padding carries it).
  const Eigen::Index final_col = reverse ? 0 : (s.T - 1) * s.B;
  auto loss = [&] {
    RecurrentCache<double> cache;
    recurrent_project(s.weights(), s.x, s.T * s.B, cache);
    lstm_recur(s.weights(), s.mask, s.h0, s.c0, s.T, s.B, reverse, cache);
    const M final_cell = cache.cell.middleCols(final_col, s.B);
    return weighted_sum(cache.out, s.T * s.B, s.upstream) + weighted_sum(final_cell, s.B, s.upstream_cell);
  };
  RecurrentCache<double> cache;
  recurrent_project(s.weights(), s.x, s.T * s.B, cache);
  lstm_recur(s.weights(), s.mask, s.h0, s.c0, s.T, s.B, reverse, cache);
  M gwx = M::Zero(s.wx.rows(), s.wx.cols()), gwh = M::Zero(s.wh.rows(), s.wh.cols());
  M gbx = M::Zero(s.bx.rows(), 1), gbh = M::Zero(s.bh.rows(), 1), dx;
  RecurrentGrads<double> g{MatMap<double>(gwx.data(), gwx.rows(), gwx.cols()),
                           MatMap<double>(gwh.data(), gwh.rows(), gwh.cols()),
                           MatMap<double>(gbx.data(), gbx.rows(), 1), MatMap<double>(gbh.data(), gbh.rows(), 1)};
  lstm_backward_recur(s.weights(), s.mask, s.upstream, &s.upstream_cell, cache, g);
  recurrent_backward_project(s.weights(), s.x, cache, g, dx);
  expect_gradient("lstm wx", s.wx.data(), s.wx.size(), as_vector(gwx, gwx.cols()), loss);
  expect_gradient("lstm wh", s.wh.data(), s.wh.size(), as_vector(gwh, gwh.cols()), loss);
  expect_gradient("lstm bx", s.bx.data(), s.bx.size(), as_vector(gbx, 1), loss);
  expect_gradient("lstm bh", s.bh.data(), s.bh.size(), as_vector(gbh, 1), loss);
  expect_gradient("lstm input", s.x.data(), s.x.size(), as_vector(dx, s.T * s.B), loss);
  expect_gradient("lstm initial state", s.h0.data(), s.h0.size(), as_vector(cache.d_h0, s.B), loss);
  expect_gradient("lstm initial memory cell", s.c0.data(), s.c0.size(), as_vector(cache.d_c0, s.B), loss);
}

TEST(GradientCheck, LstmForwardDirectionWithPadding) { check_lstm(false); }
TEST(GradientCheck, LstmReverseDirectionWithPadding) { check_lstm(true); }

TEST(GradientCheck, LstmPaddingCarriesStateAndMemoryCell) {
  Rng rng;
  LstmSetup s(rng);
  RecurrentCache<double> cache;
  recurrent_project(s.weights(), s.x, s.T * s.B, cache);
  lstm_recur(s.weights(), s.mask, s.h0, s.c0, s.T, s.B, false, cache);
  // Item 1 has length 2: its state and cell after step 1 are carried to steps 2 and 3.
  for (Eigen::Index i = 0; i < s.H; ++i) {
    EXPECT_EQ(cache.out(i, 3 * s.B + 1), cache.out(i, 1 * s.B + 1));
    EXPECT_EQ(cache.cell(i, 3 * s.B + 1), cache.cell(i, 1 * s.B + 1));
  }
}

TEST(GradientCheck, GruVocabularyProjection) {
  Rng rng;
  GruSetup s(rng);
  M embedding = rng.matrix(s.D, 5, 1.0);
  const std::vector<int> ids = {0, 4, 2, 2, 1, 3, 4, 0, 0, 1, 1, 2};  // T * B
  auto emap = [&] { return ConstMatMap<double>(embedding.data(), s.D, 5); };
  auto loss = [&] {
    RecurrentCache<double> cache;
    M table;
    recurrent_project_vocabulary(s.weights(), emap(), ids, table, cache);
    gru_recur(s.weights(), s.mask, s.h0, s.T, s.B, false, cache);
    return weighted_sum(cache.out, s.T * s.B, s.upstream);
  };
  RecurrentCache<double> cache;
  M table, d_table;
  recurrent_project_vocabulary(s.weights(), emap(), ids, table, cache);
  gru_recur(s.weights(), s.mask, s.h0, s.T, s.B, false, cache);
  M gwx = M::Zero(s.wx.rows(), s.wx.cols()), gwh = M::Zero(s.wh.rows(), s.wh.cols());
  M gbx = M::Zero(s.bx.rows(), 1), gbh = M::Zero(s.bh.rows(), 1), ge = M::Zero(s.D, 5);
  RecurrentGrads<double> g{MatMap<double>(gwx.data(), gwx.rows(), gwx.cols()),
                     MatMap<double>(gwh.data(), gwh.rows(), gwh.cols()), MatMap<double>(gbx.data(), gbx.rows(), 1),
                     MatMap<double>(gbh.data(), gbh.rows(), 1)};
  MatMap<double> ge_map(ge.data(), s.D, 5);
  gru_backward_recur(s.weights(), s.mask, s.upstream, cache, g);
  recurrent_backward_vocabulary(s.weights(), emap(), ids, cache, d_table, g, ge_map);
  expect_gradient("vocabulary projection wx", s.wx.data(), s.wx.size(), as_vector(gwx, gwx.cols()), loss);
  expect_gradient("vocabulary projection bx", s.bx.data(), s.bx.size(), as_vector(gbx, 1), loss);
  expect_gradient("vocabulary projection embedding", embedding.data(), embedding.size(), as_vector(ge, 5), loss);
}

TEST(GradientCheck, PaddingNeitherChangesNorReceives) {
  Rng rng;
  GruSetup s(rng);
  RecurrentCache<double> cache;
  gru_forward(s.weights(), s.x, s.mask, s.h0, s.T, s.B, false, cache);
  // Item 1 has length 2: its state after step 1 is carried to steps 2 and 3.
  for (Eigen::Index i = 0; i < s.H; ++i) {
    EXPECT_EQ(cache.out(i, 3 * s.B + 1), cache.out(i, 1 * s.B + 1));
  }
}

TEST(GradientCheck, Attention) {
  Rng rng;
  const Eigen::Index H = 4, Tx = 3, Ty = 2, B = 2;
  M enc = rng.matrix(H, Tx * B, 1.0), dec = rng.matrix(H, Ty * B, 1.0);
  M src_mask = M::Ones(Tx, B);
  src_mask(2, 1) = 0;  // item 1 has a two-token source
  const M upstream = rng.matrix(H, Ty * B);
  auto loss = [&] {
    AttentionCache<double> cache;
    M ctx;
    attention_forward(enc, src_mask, Tx, dec, Ty, B, cache, ctx);
    return weighted_sum(ctx, Ty * B, upstream);
  };
  AttentionCache<double> cache;
  M ctx;
  attention_forward(enc, src_mask, Tx, dec, Ty, B, cache, ctx);
  M d_enc = M::Zero(H, Tx * B), d_dec = M::Zero(H, Ty * B);
  attention_backward(enc, Tx, dec, Ty, B, upstream, cache, d_enc, d_dec);
  expect_gradient("attention encoder states", enc.data(), enc.size(), as_vector(d_enc, Tx * B), loss);
  expect_gradient("attention decoder states", dec.data(), dec.size(), as_vector(d_dec, Ty * B), loss);
  // A masked source position gets no attention and no gradient.
  EXPECT_EQ(cache.weights[1](2, 0), 0.0);
  EXPECT_EQ(d_enc.col(2 * B + 1).norm(), 0.0);
}

TEST(GradientCheck, AttentionalHiddenLayer) {
  Rng rng;
  const Eigen::Index H = 4, n = 5;
  M ws = rng.matrix(H, H), wc = rng.matrix(H, H), b = rng.matrix(H, 1), s = rng.matrix(H, n), c = rng.matrix(H, n);
  const M upstream = rng.matrix(H, n);
  auto cmap = [](const M& m) { return ConstMatMap<double>(m.data(), m.rows(), m.cols()); };
  auto loss = [&] {
    M out;
    combine_forward(cmap(ws), cmap(wc), cmap(b), s, c, n, out);
    return weighted_sum(out, n, upstream);
  };
  M out;
  combine_forward(cmap(ws), cmap(wc), cmap(b), s, c, n, out);
  M gws = M::Zero(H, H), gwc = M::Zero(H, H), gb = M::Zero(H, 1), ds, dc, d_out = upstream;
  MatMap<double> mws(gws.data(), H, H), mwc(gwc.data(), H, H), mb(gb.data(), H, 1);
  combine_backward(cmap(ws), cmap(wc), s, c, out, n, d_out, mws, mwc, mb, ds, dc);
  expect_gradient("combine ws", ws.data(), ws.size(), as_vector(gws, H), loss);
  expect_gradient("combine wc", wc.data(), wc.size(), as_vector(gwc, H), loss);
  expect_gradient("combine b", b.data(), b.size(), as_vector(gb, 1), loss);
  expect_gradient("combine state", s.data(), s.size(), as_vector(ds, n), loss);
  expect_gradient("combine context", c.data(), c.size(), as_vector(dc, n), loss);
}

// The output layer's loss is checked against its definition, the cross-entropy
// against (1 - e) on the target plus e spread over the vocabulary (e = 0:
// plain cross-entropy), and its gradients against that loss.
void check_output_softmax(double smoothing) {
  Rng rng;
  const Eigen::Index V = 6, H = 4, n = 5;
  M w = rng.matrix(V, H), b = rng.matrix(V, 1), h = rng.matrix(H, n, 1.0);
  const std::vector<int> targets = {0, 5, 2, 2, 4};
  const std::vector<double> weight = {0.5, 0.5, 0.0, 0.5, 0.5};  // column 2 is padding
  auto cmap = [](const M& m) { return ConstMatMap<double>(m.data(), m.rows(), m.cols()); };
  OutputCache<double> cache;
  M gw = M::Zero(V, H), gb = M::Zero(V, 1), dh;
  auto run = [&] {
    gw.setZero();
    gb.setZero();
    MatMap<double> mw(gw.data(), V, H), mb(gb.data(), V, 1);
    return softmax_xent_forward_backward(cmap(w), cmap(b), h, n, targets, weight, cache, mw, mb, dh, nullptr,
                                         smoothing);
  };
  double expected = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::VectorXd logits = w * h.col(j) + b.col(0);
    const Eigen::VectorXd log_p = logits.array() - std::log(logits.array().exp().sum());
    for (Eigen::Index k = 0; k < V; ++k) {
      const double target = (k == targets[static_cast<std::size_t>(j)] ? 1 - smoothing : 0.0) + smoothing / V;
      expected -= weight[static_cast<std::size_t>(j)] * target * log_p(k);
    }
  }
  EXPECT_NEAR(run(), expected, 1e-12);
  const M grad_w = gw, grad_b = gb, grad_h = dh;
  expect_gradient("output w", w.data(), w.size(), as_vector(grad_w, H), run);
  expect_gradient("output b", b.data(), b.size(), as_vector(grad_b, 1), run);
  expect_gradient("output input", h.data(), h.size(), as_vector(grad_h, n), run);
  EXPECT_EQ(grad_h.col(2).norm(), 0.0);
}

TEST(GradientCheck, OutputSoftmaxCrossEntropy) { check_output_softmax(0.0); }
TEST(GradientCheck, OutputSoftmaxCrossEntropyWithLabelSmoothing) { check_output_softmax(0.1); }

// The copy mechanism's gate: its logit is linear in the decoder state, the
// context and the input token's embedding.
TEST(GradientCheck, CopyGate) {
  Rng rng;
  const Eigen::Index H = 4, E = 3, V = 5, n = 4;
  M ws = rng.matrix(1, H), wc = rng.matrix(1, H), we = rng.matrix(1, E), b = rng.matrix(1, 1);
  M s = rng.matrix(H, n, 1.0), c = rng.matrix(H, n, 1.0), embedding = rng.matrix(E, V);
  const std::vector<int> ids = {2, 4, 4, 1};  // a repeated token sums its columns' gradients
  const M upstream = rng.matrix(1, n, 1.0);
  auto cmap = [](const M& m) { return ConstMatMap<double>(m.data(), m.rows(), m.cols()); };
  auto loss = [&] {
    M z;
    copy_gate_forward(cmap(ws), cmap(wc), cmap(we), cmap(b), s, c, cmap(embedding), ids, n, z);
    return weighted_sum(z, n, upstream);
  };
  M gws = M::Zero(1, H), gwc = M::Zero(1, H), gwe = M::Zero(1, E), gb = M::Zero(1, 1), gemb = M::Zero(E, V);
  MatMap<double> mws(gws.data(), 1, H), mwc(gwc.data(), 1, H), mwe(gwe.data(), 1, E), mb(gb.data(), 1, 1),
      memb(gemb.data(), E, V);
  copy_gate_backward_parameters(cmap(we), s, c, cmap(embedding), ids, n, upstream, mws, mwc, mwe, mb, memb);
  M ds = M::Zero(H, n), dc = M::Zero(H, n);
  copy_gate_backward_inputs(cmap(ws), cmap(wc), upstream, 0, n, ds, dc);
  expect_gradient("copy gate ws", ws.data(), ws.size(), as_vector(gws, H), loss);
  expect_gradient("copy gate wc", wc.data(), wc.size(), as_vector(gwc, H), loss);
  expect_gradient("copy gate we", we.data(), we.size(), as_vector(gwe, E), loss);
  expect_gradient("copy gate b", b.data(), b.size(), as_vector(gb, 1), loss);
  expect_gradient("copy gate state", s.data(), s.size(), as_vector(ds, n), loss);
  expect_gradient("copy gate context", c.data(), c.size(), as_vector(dc, n), loss);
  expect_gradient("copy gate embedding", embedding.data(), embedding.size(), as_vector(gemb, V), loss);
  EXPECT_EQ(gemb.col(0).norm(), 0.0);  // a token no step reads gets nothing
}

// The mixed distribution g * softmax + (1 - g) * copied attention: targets
// copied from one position, from two, not at all, and a padding column.
TEST(GradientCheck, CopyMixedDistribution) {
  Rng rng;
  const Eigen::Index V = 6, H = 4, Tx = 3, Ty = 3, B = 2, n = Ty * B;
  M w = rng.matrix(V, H), b = rng.matrix(V, 1), h = rng.matrix(H, n, 1.0), z = rng.matrix(1, n, 2.0);
  // Attention weights as the loss sees them: any positive numbers will do.
  std::vector<M> attention = {M(Tx, Ty), M(Tx, Ty)};
  for (M& a : attention)
    for (Eigen::Index j = 0; j < Ty; ++j)
      for (Eigen::Index i = 0; i < Tx; ++i) a(i, j) = rng.uniform(0.05, 1.0);
  // Column t * B + b. Item 0's source copies to 4, 5, 4; item 1's to 5 and nothing (its third step is padding).
  const std::vector<int> src_copy = {4, 5, 5, -1, 4, -1};
  const std::vector<int> targets = {4, 5, 2, 5, 4, 3};
  const std::vector<double> weight = {0.5, 0.5, 0.5, 0.5, 0.5, 0.0};
  auto cmap = [](const M& m) { return ConstMatMap<double>(m.data(), m.rows(), m.cols()); };
  auto run = [&](M& gw, M& gb, M& dh, M& dz, M& da) {
    OutputCache<double> cache;
    MatMap<double> mw(gw.data(), V, H), mb(gb.data(), V, 1);
    CopyLoss<double> copy{z, attention, src_copy, Tx, B, dz, da};
    return softmax_xent_forward_backward(cmap(w), cmap(b), h, n, targets, weight, cache, mw, mb, dh, &copy);
  };
  auto loss = [&] {
    M gw = M::Zero(V, H), gb = M::Zero(V, 1), dh, dz, da;
    return run(gw, gb, dh, dz, da);
  };
  M gw = M::Zero(V, H), gb = M::Zero(V, 1), dh, dz, da;
  run(gw, gb, dh, dz, da);
  expect_gradient("copy output w", w.data(), w.size(), as_vector(gw, H), loss);
  expect_gradient("copy output b", b.data(), b.size(), as_vector(gb, 1), loss);
  expect_gradient("copy output input", h.data(), h.size(), as_vector(dh, n), loss);
  expect_gradient("copy gate logit", z.data(), z.size(), as_vector(dz, n), loss);
  for (Eigen::Index item = 0; item < B; ++item) {
    M per_item(Tx, Ty);  // d_attention is time-major like the loss's columns
    for (Eigen::Index t = 0; t < Ty; ++t) per_item.col(t) = da.col(t * B + item);
    M& a = attention[static_cast<std::size_t>(item)];
    expect_gradient(item == 0 ? "copy attention, item 0" : "copy attention, item 1", a.data(), a.size(),
                    as_vector(per_item, Ty), loss);
  }
  EXPECT_EQ(dh.col(5).norm(), 0.0);
  EXPECT_EQ(dz(0, 5), 0.0);
  EXPECT_EQ(da.col(2).norm(), 0.0);  // target 2 is no source token's copy
}

// The whole model on a tiny padded batch, dropout masks fixed.
void check_whole_model(bool bidirectional, bool embedding_dropout, int layers = 1, Cell cell = Cell::gru,
                       bool input_feeding = false, bool copy = false, double label_smoothing = 0) {
  Rng rng;
  const Shapes shapes{7, 8, 3, 4, bidirectional, layers, cell, input_feeding, copy};
  std::vector<double> params = rng.vector(parameter_count(shapes), 0.4);
  Batch<double> batch;
  batch.size = 2;
  batch.src_steps = 3;
  batch.tgt_steps = 4;
  batch.src = {4, 5, 6, 6, 5, 0};  // item 1: two tokens
  batch.src_mask = M::Ones(3, 2);
  batch.src_mask(2, 1) = 0;
  batch.tgt_in = {2, 2, 4, 7, 5, 3, 6, 0};
  batch.tgt_out = {4, 7, 5, 3, 6, 0, 3, 0};
  batch.tgt_mask = M::Ones(4, 2);
  batch.tgt_mask(3, 1) = 0;
  batch.tgt_weight = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.0};
  batch.label_smoothing = label_smoothing;
  // Source 4 copies to target 5, source 5 to target 7: item 1's first target
  // (7) and item 0's second (5) can be copied, the others only generated.
  if (copy) batch.src_copy = {5, -1, 7, 7, -1, -1};
  DropoutMasks<double> drop;
  auto fixed_mask = [&](Eigen::Index rows, Eigen::Index cols) {
    M m(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = rng.uniform(0, 1) < 0.25 ? 0.0 : 1.0 / 0.75;
    return m;
  };
  if (embedding_dropout) {
    drop.src = fixed_mask(3, 6);
    drop.tgt = fixed_mask(3, 8);
  }
  drop.combined = fixed_mask(4, 8);

  auto run = [&](std::vector<double>& grad) {
    Workspace<double> ws;
    auto w = bind_views<double, ConstMatMap<double>>(params.data(), shapes);
    auto g = bind_views<double, MatMap<double>>(grad.data(), shapes);
    return forward_backward(w, shapes, batch, drop, ws, g);
  };
  std::vector<double> grad(params.size(), 0.0);
  run(grad);
  auto loss = [&] {
    std::vector<double> scratch(params.size(), 0.0);
    return run(scratch);
  };
  const std::string what = std::string(bidirectional ? "bidirectional" : "unidirectional") + " model, " +
                           std::to_string(layers) + " layers" + (cell == Cell::lstm ? ", LSTM" : ", GRU") +
                           (input_feeding ? ", input feeding" : "") + (copy ? ", copy" : "") +
                           (label_smoothing > 0 ? ", label smoothing" : "");
  expect_gradient(what.c_str(), params.data(), params.size(), grad, loss);
}

// Without embedding dropout the inputs go through the vocabulary projection
// path, with it through per-step embedding + projection: both are checked.
TEST(GradientCheck, WholeModelUnidirectional) { check_whole_model(false, false); }
TEST(GradientCheck, WholeModelBidirectional) { check_whole_model(true, false); }
TEST(GradientCheck, WholeModelUnidirectionalEmbeddingDropout) { check_whole_model(false, true); }
TEST(GradientCheck, WholeModelBidirectionalEmbeddingDropout) { check_whole_model(true, true); }
// Stacked layers: every parameter of every layer, including the third's.
TEST(GradientCheck, WholeModelUnidirectionalThreeLayers) { check_whole_model(false, false, 3); }
TEST(GradientCheck, WholeModelBidirectionalThreeLayers) { check_whole_model(true, false, 3); }
TEST(GradientCheck, WholeModelBidirectionalTwoLayersEmbeddingDropout) { check_whole_model(true, true, 2); }
// The same with LSTM cells: every parameter group, the memory cell's path
// from each encoder layer into its decoder layer included.
TEST(GradientCheck, WholeModelLstmUnidirectional) { check_whole_model(false, false, 1, Cell::lstm); }
TEST(GradientCheck, WholeModelLstmBidirectional) { check_whole_model(true, false, 1, Cell::lstm); }
TEST(GradientCheck, WholeModelLstmBidirectionalEmbeddingDropout) { check_whole_model(true, true, 1, Cell::lstm); }
TEST(GradientCheck, WholeModelLstmUnidirectionalThreeLayers) { check_whole_model(false, false, 3, Cell::lstm); }
TEST(GradientCheck, WholeModelLstmBidirectionalTwoLayersEmbeddingDropout) {
  check_whole_model(true, true, 2, Cell::lstm);
}
// Input feeding: the attentional vector's path into the next decoder step
// (through dropout, which the whole-model check always applies there).
TEST(GradientCheck, WholeModelInputFeedingGru) { check_whole_model(true, false, 1, Cell::gru, true); }
TEST(GradientCheck, WholeModelInputFeedingLstmEmbeddingDropout) { check_whole_model(true, true, 1, Cell::lstm, true); }
TEST(GradientCheck, WholeModelInputFeedingGruUnidirectionalTwoLayers) {
  check_whole_model(false, false, 2, Cell::gru, true);
}
TEST(GradientCheck, WholeModelInputFeedingLstmThreeLayers) { check_whole_model(true, false, 3, Cell::lstm, true); }
// Label smoothing reaches every parameter through the output layer's gradient.
TEST(GradientCheck, WholeModelLstmLabelSmoothing) { check_whole_model(true, true, 1, Cell::lstm, false, false, 0.1); }
TEST(GradientCheck, WholeModelGruTwoLayersLabelSmoothing) {
  check_whole_model(true, false, 2, Cell::gru, false, false, 0.2);
}

// The copy mechanism: the gate's and the mixture's paths through the whole
// model (attention, decoder state, context, target embeddings), with every
// decoder variant.
TEST(GradientCheck, WholeModelCopyGru) { check_whole_model(true, false, 1, Cell::gru, false, true); }
TEST(GradientCheck, WholeModelCopyLstmEmbeddingDropout) { check_whole_model(true, true, 1, Cell::lstm, false, true); }
TEST(GradientCheck, WholeModelCopyGruUnidirectionalTwoLayers) {
  check_whole_model(false, false, 2, Cell::gru, false, true);
}
TEST(GradientCheck, WholeModelCopyInputFeedingLstm) { check_whole_model(true, false, 1, Cell::lstm, true, true); }
TEST(GradientCheck, WholeModelCopyInputFeedingGruTwoLayersEmbeddingDropout) {
  check_whole_model(true, true, 2, Cell::gru, true, true);
}

}  // namespace
}  // namespace nlbtc::nn::detail
