// The layers of the seq2seq model, each a forward and a hand-written backward
// pass over Eigen matrices, templated on the scalar so training runs in float
// and the gradient checks in double. Internal header (tests include it).
//
// Layout convention: column-major matrices, one column per (time step, batch
// item), time-major: column t * batch + b. A whole sequence batch is therefore
// one matrix, and the per-step slice of a batch is a contiguous column block.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "packed_matrix.hpp"

namespace nlbtc::nn::detail {

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using MatMap = Eigen::Map<Mat<T>>;
template <class T>
using ConstMatMap = Eigen::Map<const Mat<T>>;
// One batch item's columns of a time-major matrix: every `batch`-th column.
template <class T>
using StridedMap = Eigen::Map<Mat<T>, 0, Eigen::OuterStride<>>;
template <class T>
using ConstStridedMap = Eigen::Map<const Mat<T>, 0, Eigen::OuterStride<>>;

// Grows a workspace matrix only when it is too small, so steady-state training
// allocates nothing; callers use leftCols(cols).
template <class T>
void reserve(Mat<T>& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() < cols) m.resize(rows, cols);
}

template <class T>
StridedMap<T> batch_item(Mat<T>& m, Eigen::Index steps, Eigen::Index batch, Eigen::Index b) {
  return StridedMap<T>(m.data() + b * m.rows(), m.rows(), steps, Eigen::OuterStride<>(batch * m.rows()));
}
template <class T>
ConstStridedMap<T> batch_item(const Mat<T>& m, Eigen::Index steps, Eigen::Index batch, Eigen::Index b) {
  return ConstStridedMap<T>(m.data() + b * m.rows(), m.rows(), steps, Eigen::OuterStride<>(batch * m.rows()));
}

// ---------------------------------------------------------------- embedding

// out.col(i) = table.col(ids[i]).
template <class T>
void embedding_forward(const ConstMatMap<T>& table, const std::vector<int>& ids, Mat<T>& out) {
  reserve(out, table.rows(), static_cast<Eigen::Index>(ids.size()));
  for (std::size_t i = 0; i < ids.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = table.col(ids[i]);
}

template <class T>
void embedding_backward(const std::vector<int>& ids, const Mat<T>& d_out, MatMap<T>& d_table) {
  for (std::size_t i = 0; i < ids.size(); ++i) d_table.col(ids[i]) += d_out.col(static_cast<Eigen::Index>(i));
}

// ---------------------------------------------------------------- dropout

// Inverted dropout: kept units are scaled by 1/(1-p) so inference needs no
// rescaling. The mask is data (0 or 1/(1-p)) so tests can fix it.
template <class T>
void dropout_apply(Mat<T>& x, Eigen::Index cols, const Mat<T>& mask) {
  x.leftCols(cols).array() *= mask.leftCols(cols).array();
}

// ---------------------------------------------------------------- recurrent layers (GRU, LSTM)

// A GRU's or an LSTM's weights: G gate blocks of H rows each, G = 3 for a GRU
// (gate order r, z, n) and 4 for an LSTM (i, f, g, o), as PyTorch stores them.
template <class T>
struct RecurrentWeights {
  ConstMatMap<T> wx{nullptr, 0, 0};  // GH x D
  ConstMatMap<T> wh{nullptr, 0, 0};  // GH x H
  ConstMatMap<T> bx{nullptr, 0, 0};  // GH x 1
  ConstMatMap<T> bh{nullptr, 0, 0};  // GH x 1
  Eigen::Index hidden() const { return wh.cols(); }
};

template <class T>
struct RecurrentGrads {
  MatMap<T> wx{nullptr, 0, 0}, wh{nullptr, 0, 0}, bx{nullptr, 0, 0}, bh{nullptr, 0, 0};
};

// Everything the backward pass needs, kept from the forward pass.
template <class T>
struct RecurrentCache {
  Mat<T> xproj;    // GH x TB: wx x + bx, all steps in one GEMM
  Mat<T> hproj;    // 3H x TB: wh h_prev + bh (GRU only)
  Mat<T> gates;    // GH x TB: the gates after their nonlinearities
  Mat<T> h_prev;   // H x TB: state each step started from
  Mat<T> out;      // H x TB: state after each step (carried through padding)
  Mat<T> d_xproj;  // GH x TB
  Mat<T> d_hproj;  // 3H x TB (GRU only)
  Mat<T> d_carry;  // H x B
  Mat<T> d_h0;     // H x B
  // LSTM only: its memory cell, carried like the state.
  Mat<T> c_prev;        // H x TB: memory cell each step started from
  Mat<T> cell;          // H x TB: memory cell after each step (carried through padding)
  Mat<T> cell_tanh;     // H x TB: tanh(cell)
  Mat<T> d_cell;        // H x B: scratch, gradient of this step's cell
  Mat<T> d_cell_carry;  // H x B
  Mat<T> d_c0;          // H x B
  // wh and its transpose packed once per batch for the per-step products
  // (a few columns each; see packed_matrix.hpp).
  BasicPackedMatrix<T> wh, wh_t;
  Eigen::Index steps = 0, batch = 0;
  bool reverse = false;
};

// Where step s (in running order) of a recurrence over `steps` steps of
// `batch` columns sits: time step t, its first column, and the first column of
// the step run before it (meaningless for s == 0).
struct RecurrenceStep {
  Eigen::Index t, col, prev;
};
inline RecurrenceStep recurrence_step(Eigen::Index s, Eigen::Index steps, Eigen::Index batch, bool reverse) {
  const Eigen::Index t = reverse ? steps - 1 - s : s;
  return {t, t * batch, reverse ? (t + 1) * batch : (t - 1) * batch};
}

template <class T>
inline T sigmoid(T x) {
  return T(1) / (T(1) + std::exp(-x));
}

// Input projections of all steps at once: one GEMM, xproj = wx x + bx.
template <class T>
void recurrent_project(const RecurrentWeights<T>& w, const Mat<T>& x, Eigen::Index n, RecurrentCache<T>& c) {
  reserve(c.xproj, w.wx.rows(), n);
  c.xproj.leftCols(n).noalias() = w.wx * x.leftCols(n);
  c.xproj.leftCols(n).colwise() += w.bx.col(0);
}

// Embedding lookup fused with the input projection, for inputs without
// dropout: project the whole vocabulary once (GH x V, V is small), then every
// step's projection is a column copy instead of a GH x D GEMV.
template <class T>
void recurrent_project_vocabulary(const RecurrentWeights<T>& w, const ConstMatMap<T>& embedding, const std::vector<int>& ids,
                            Mat<T>& table, RecurrentCache<T>& c) {
  table.noalias() = w.wx * embedding;
  table.colwise() += w.bx.col(0);
  const Eigen::Index n = static_cast<Eigen::Index>(ids.size());
  reserve(c.xproj, w.wx.rows(), n);
  for (Eigen::Index j = 0; j < n; ++j) c.xproj.col(j) = table.col(ids[static_cast<std::size_t>(j)]);
}

// gru_recur in parts, for a caller that interleaves other work between the
// steps (input feeding): begin, then steps s = 0, 1, ... in running order.
template <class T>
void gru_recur_begin(const RecurrentWeights<T>& w, Eigen::Index steps, Eigen::Index batch, bool reverse,
                     RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden();
  const Eigen::Index n = steps * batch;
  c.steps = steps;
  c.batch = batch;
  c.reverse = reverse;
  reserve(c.hproj, 3 * H, n);
  reserve(c.gates, 3 * H, n);
  reserve(c.h_prev, H, n);
  reserve(c.out, H, n);
  c.wh.pack(w.wh);
}

template <class T>
void gru_recur_step(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& h0, Eigen::Index s,
                    RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden(), batch = c.batch;
  const auto [t, col, prev] = recurrence_step(s, c.steps, batch, c.reverse);
  auto h_prev = c.h_prev.middleCols(col, batch);
  if (s == 0) {
    h_prev = h0.leftCols(batch);
  } else {
    h_prev = c.out.middleCols(prev, batch);
  }
  auto hp = c.hproj.middleCols(col, batch);
  c.wh.multiply(h_prev, static_cast<int>(batch), hp);
  hp.colwise() += w.bh.col(0);
  auto xp = c.xproj.middleCols(col, batch);
  auto g = c.gates.middleCols(col, batch);
  // Vectorized over the whole H x batch block.
  g.topRows(2 * H) = (xp.topRows(2 * H) + hp.topRows(2 * H)).array().logistic().matrix();
  g.bottomRows(H) = (xp.bottomRows(H).array() + g.topRows(H).array() * hp.bottomRows(H).array()).tanh().matrix();
  auto out = c.out.middleCols(col, batch);
  out = ((T(1) - g.middleRows(H, H).array()) * g.bottomRows(H).array() + g.middleRows(H, H).array() * h_prev.array())
            .matrix();
  for (Eigen::Index b = 0; b < batch; ++b)
    if (mask(t, b) == T(0)) out.col(b) = h_prev.col(b);
}

// Runs a GRU over `steps` time steps of `batch` columns (PyTorch's formulation:
// n = tanh(Wxn x + bxn + r * (Whn h + bhn))), from projections in c.xproj.
// Where mask(t, b) is 0 the state is carried through unchanged, so padding
// neither changes nor receives anything. `reverse` runs from the last step to
// the first (the backward direction of a bidirectional encoder). The final
// state is out's block of the last step run.
template <class T>
void gru_recur(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& h0, Eigen::Index steps, Eigen::Index batch,
               bool reverse, RecurrentCache<T>& c) {
  gru_recur_begin(w, steps, batch, reverse, c);
  for (Eigen::Index s = 0; s < steps; ++s) gru_recur_step(w, mask, h0, s, c);
}

template <class T>
void gru_forward(const RecurrentWeights<T>& w, const Mat<T>& x, const Mat<T>& mask, const Mat<T>& h0,
                 Eigen::Index steps, Eigen::Index batch, bool reverse, RecurrentCache<T>& c) {
  recurrent_project(w, x, steps * batch, c);
  gru_recur(w, mask, h0, steps, batch, reverse, c);
}

// Backward through the recurrence. d_out: gradient of the loss w.r.t. every
// output column (H x TB), including whatever flows into the final state.
// Accumulates wh/bh gradients into `g`; leaves d xproj in c.d_xproj and the
// initial state's gradient in c.d_h0 (H x B). In parts as gru_recur: begin,
// steps s = steps - 1, ..., 0 (each reads only its own columns of d_out), end.
template <class T>
void gru_backward_begin(const RecurrentWeights<T>& w, RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden();
  const Eigen::Index batch = c.batch, n = c.steps * batch;
  reserve(c.d_xproj, 3 * H, n);
  reserve(c.d_hproj, 3 * H, n);
  reserve(c.d_carry, H, batch);
  reserve(c.d_h0, H, batch);
  c.d_carry.leftCols(batch).setZero();
  c.wh_t.pack(w.wh.transpose());
}

template <class T>
void gru_backward_step(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& d_out, Eigen::Index s,
                       RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden(), batch = c.batch;
  const auto [t, col, prev] = recurrence_step(s, c.steps, batch, c.reverse);
  auto carry = c.d_carry.leftCols(batch);
  carry += d_out.middleCols(col, batch);  // dh: total gradient of this step's output
  const auto gates = c.gates.middleCols(col, batch);
  const auto r = gates.topRows(H).array();
  const auto z = gates.middleRows(H, H).array();
  const auto nn = gates.bottomRows(H).array();
  const auto h_prev = c.h_prev.middleCols(col, batch).array();
  auto dx = c.d_xproj.middleCols(col, batch);
  auto dhp = c.d_hproj.middleCols(col, batch);
  // dn, then d pre-activation of n.
  dx.bottomRows(H) = (carry.array() * (T(1) - z) * (T(1) - nn.square())).matrix();
  dx.middleRows(H, H) = (carry.array() * (h_prev - nn) * z * (T(1) - z)).matrix();
  dx.topRows(H) =
      (dx.bottomRows(H).array() * c.hproj.middleCols(col, batch).bottomRows(H).array() * r * (T(1) - r)).matrix();
  dhp.topRows(2 * H) = dx.topRows(2 * H);
  dhp.bottomRows(H) = (dx.bottomRows(H).array() * r).matrix();
  for (Eigen::Index b = 0; b < batch; ++b) {
    if (mask(t, b) == T(0)) {
      dx.col(b).setZero();
      dhp.col(b).setZero();
    } else {
      carry.col(b).array() *= z.col(b);  // the z * h_prev path
    }
  }
  c.wh_t.multiply(dhp, static_cast<int>(batch), carry, true);
}

template <class T>
void gru_backward_end(RecurrentCache<T>& c, RecurrentGrads<T>& g) {
  const Eigen::Index batch = c.batch, n = c.steps * batch;
  c.d_h0.leftCols(batch) = c.d_carry.leftCols(batch);
  // Weight gradients for all steps at once: one big GEMM instead of T small ones.
  g.wh.noalias() += c.d_hproj.leftCols(n) * c.h_prev.leftCols(n).transpose();
  g.bh += c.d_hproj.leftCols(n).rowwise().sum();
}

template <class T>
void gru_backward_recur(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& d_out, RecurrentCache<T>& c,
                        RecurrentGrads<T>& g) {
  gru_backward_begin(w, c);
  for (Eigen::Index s = c.steps - 1; s >= 0; --s) gru_backward_step(w, mask, d_out, s, c);
  gru_backward_end(c, g);
}

// Backward through recurrent_project: accumulates wx/bx gradients, writes d_x (D x TB).
template <class T>
void recurrent_backward_project(const RecurrentWeights<T>& w, const Mat<T>& x, RecurrentCache<T>& c, RecurrentGrads<T>& g, Mat<T>& d_x) {
  const Eigen::Index n = c.steps * c.batch;
  g.wx.noalias() += c.d_xproj.leftCols(n) * x.leftCols(n).transpose();
  g.bx += c.d_xproj.leftCols(n).rowwise().sum();
  reserve(d_x, x.rows(), n);
  d_x.leftCols(n).noalias() = w.wx.transpose() * c.d_xproj.leftCols(n);
}

// Backward through recurrent_project_vocabulary: gradients are summed per token id
// first (GH x V), so the GEMMs are vocabulary-sized, not sequence-sized.
template <class T>
void recurrent_backward_vocabulary(const RecurrentWeights<T>& w, const ConstMatMap<T>& embedding, const std::vector<int>& ids,
                             RecurrentCache<T>& c, Mat<T>& d_table, RecurrentGrads<T>& g, MatMap<T>& d_embedding) {
  d_table.setZero(w.wx.rows(), embedding.cols());
  for (std::size_t j = 0; j < ids.size(); ++j) d_table.col(ids[j]) += c.d_xproj.col(static_cast<Eigen::Index>(j));
  g.wx.noalias() += d_table * embedding.transpose();
  g.bx += d_table.rowwise().sum();
  d_embedding.noalias() += w.wx.transpose() * d_table;
}

template <class T>
void gru_backward(const RecurrentWeights<T>& w, const Mat<T>& x, const Mat<T>& mask, const Mat<T>& d_out,
                  RecurrentCache<T>& c, RecurrentGrads<T>& g, Mat<T>& d_x) {
  gru_backward_recur(w, mask, d_out, c, g);
  recurrent_backward_project(w, x, c, g, d_x);
}

// ---------------------------------------------------------------- LSTM

// Runs an LSTM over `steps` time steps of `batch` columns (PyTorch's
// formulation: i, f, o = sigmoid, g = tanh of wx x + bx + wh h + bh;
// c = f * c_prev + i * g; h = o * tanh(c)), from projections in c.xproj,
// starting from state h0 and memory cell c0. Padding carries both h and c
// through unchanged, as gru_recur does h. The final state and cell are out's
// and cell's blocks of the last step run. In parts as gru_recur.
template <class T>
void lstm_recur_begin(const RecurrentWeights<T>& w, Eigen::Index steps, Eigen::Index batch, bool reverse,
                      RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden();
  const Eigen::Index n = steps * batch;
  c.steps = steps;
  c.batch = batch;
  c.reverse = reverse;
  reserve(c.gates, 4 * H, n);
  reserve(c.h_prev, H, n);
  reserve(c.c_prev, H, n);
  reserve(c.cell, H, n);
  reserve(c.cell_tanh, H, n);
  reserve(c.out, H, n);
  c.wh.pack(w.wh);
}

template <class T>
void lstm_recur_step(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& h0, const Mat<T>& c0,
                     Eigen::Index s, RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden(), batch = c.batch;
  const auto [t, col, prev] = recurrence_step(s, c.steps, batch, c.reverse);
  auto h_prev = c.h_prev.middleCols(col, batch);
  auto c_prev = c.c_prev.middleCols(col, batch);
  if (s == 0) {
    h_prev = h0.leftCols(batch);
    c_prev = c0.leftCols(batch);
  } else {
    h_prev = c.out.middleCols(prev, batch);
    c_prev = c.cell.middleCols(prev, batch);
  }
  auto g = c.gates.middleCols(col, batch);
  c.wh.multiply(h_prev, static_cast<int>(batch), g);
  g += c.xproj.middleCols(col, batch);
  g.colwise() += w.bh.col(0);
  g.topRows(2 * H) = g.topRows(2 * H).array().logistic().matrix();  // i, f
  g.middleRows(2 * H, H) = g.middleRows(2 * H, H).array().tanh().matrix();
  g.bottomRows(H) = g.bottomRows(H).array().logistic().matrix();  // o
  auto cell = c.cell.middleCols(col, batch);
  cell = (g.middleRows(H, H).array() * c_prev.array() + g.topRows(H).array() * g.middleRows(2 * H, H).array()).matrix();
  auto cell_tanh = c.cell_tanh.middleCols(col, batch);
  cell_tanh = cell.array().tanh().matrix();
  auto out = c.out.middleCols(col, batch);
  out = (g.bottomRows(H).array() * cell_tanh.array()).matrix();
  for (Eigen::Index b = 0; b < batch; ++b) {
    if (mask(t, b) == T(0)) {
      out.col(b) = h_prev.col(b);
      cell.col(b) = c_prev.col(b);
    }
  }
}

template <class T>
void lstm_recur(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& h0, const Mat<T>& c0,
                Eigen::Index steps, Eigen::Index batch, bool reverse, RecurrentCache<T>& c) {
  lstm_recur_begin(w, steps, batch, reverse, c);
  for (Eigen::Index s = 0; s < steps; ++s) lstm_recur_step(w, mask, h0, c0, s, c);
}

// Backward through lstm_recur, as gru_backward_recur (and in the same parts);
// d_cell_final (H x B, or null for none) is the gradient that flows into the
// final memory cell (a decoder's initial cell is the encoder's final one).
// Leaves the initial state's and cell's gradients in c.d_h0 and c.d_c0.
template <class T>
void lstm_backward_begin(const RecurrentWeights<T>& w, const Mat<T>* d_cell_final, RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden();
  const Eigen::Index batch = c.batch, n = c.steps * batch;
  reserve(c.d_xproj, 4 * H, n);
  reserve(c.d_carry, H, batch);
  reserve(c.d_cell, H, batch);
  reserve(c.d_cell_carry, H, batch);
  reserve(c.d_h0, H, batch);
  reserve(c.d_c0, H, batch);
  c.d_carry.leftCols(batch).setZero();
  if (d_cell_final) {
    c.d_cell_carry.leftCols(batch) = d_cell_final->leftCols(batch);
  } else {
    c.d_cell_carry.leftCols(batch).setZero();
  }
  c.wh_t.pack(w.wh.transpose());
}

template <class T>
void lstm_backward_step(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& d_out, Eigen::Index s,
                        RecurrentCache<T>& c) {
  const Eigen::Index H = w.hidden(), batch = c.batch;
  const auto [t, col, prev] = recurrence_step(s, c.steps, batch, c.reverse);
  auto carry = c.d_carry.leftCols(batch);
  auto cell_carry = c.d_cell_carry.leftCols(batch);
  carry += d_out.middleCols(col, batch);  // dh: total gradient of this step's output
  const auto gates = c.gates.middleCols(col, batch);
  const auto i = gates.topRows(H).array();
  const auto f = gates.middleRows(H, H).array();
  const auto gg = gates.middleRows(2 * H, H).array();
  const auto o = gates.bottomRows(H).array();
  const auto cell_tanh = c.cell_tanh.middleCols(col, batch).array();
  auto d_cell = c.d_cell.leftCols(batch);
  d_cell = (cell_carry.array() + carry.array() * o * (T(1) - cell_tanh.square())).matrix();
  // Gradients of the pre-activations.
  auto dx = c.d_xproj.middleCols(col, batch);
  dx.topRows(H) = (d_cell.array() * gg * i * (T(1) - i)).matrix();
  dx.middleRows(H, H) = (d_cell.array() * c.c_prev.middleCols(col, batch).array() * f * (T(1) - f)).matrix();
  dx.middleRows(2 * H, H) = (d_cell.array() * i * (T(1) - gg.square())).matrix();
  dx.bottomRows(H) = (carry.array() * cell_tanh * o * (T(1) - o)).matrix();
  for (Eigen::Index b = 0; b < batch; ++b) {
    if (mask(t, b) == T(0)) {
      dx.col(b).setZero();  // padding: h and c pass through untouched
    } else {
      cell_carry.col(b) = (d_cell.col(b).array() * f.col(b)).matrix();
      carry.col(b).setZero();  // h_prev reaches h only through wh
    }
  }
  c.wh_t.multiply(dx, static_cast<int>(batch), carry, true);
}

template <class T>
void lstm_backward_end(RecurrentCache<T>& c, RecurrentGrads<T>& g) {
  const Eigen::Index batch = c.batch, n = c.steps * batch;
  c.d_h0.leftCols(batch) = c.d_carry.leftCols(batch);
  c.d_c0.leftCols(batch) = c.d_cell_carry.leftCols(batch);
  g.wh.noalias() += c.d_xproj.leftCols(n) * c.h_prev.leftCols(n).transpose();
  g.bh += c.d_xproj.leftCols(n).rowwise().sum();
}

template <class T>
void lstm_backward_recur(const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& d_out,
                         const Mat<T>* d_cell_final, RecurrentCache<T>& c, RecurrentGrads<T>& g) {
  lstm_backward_begin(w, d_cell_final, c);
  for (Eigen::Index s = c.steps - 1; s >= 0; --s) lstm_backward_step(w, mask, d_out, s, c);
  lstm_backward_end(c, g);
}

// ---------------------------------------------------------------- attention

// Dot-product (Luong) attention of each decoder state over the encoder states
// of its own batch item: a = softmax(enc^T dec) over unmasked source steps,
// context = enc a.
template <class T>
struct AttentionCache {
  std::vector<Mat<T>> weights;  // per batch item: Tx x Ty
  Mat<T> d_weights;             // scratch Tx x Ty
  Mat<T> d_scores;
};

// Column j of a: scores in, the softmax over batch item b's unmasked source
// positions out (masked ones get 0).
template <class T>
void masked_softmax_column(Mat<T>& a, Eigen::Index j, const Mat<T>& src_mask, Eigen::Index b, Eigen::Index src_steps) {
  T best = -std::numeric_limits<T>::infinity();
  for (Eigen::Index i = 0; i < src_steps; ++i)
    if (src_mask(i, b) != T(0)) best = std::max(best, a(i, j));
  T sum = 0;
  for (Eigen::Index i = 0; i < src_steps; ++i) {
    const T v = src_mask(i, b) != T(0) ? std::exp(a(i, j) - best) : T(0);
    a(i, j) = v;
    sum += v;
  }
  a.col(j) /= sum;
}

template <class T>
void attention_forward(const Mat<T>& enc, const Mat<T>& src_mask, Eigen::Index src_steps, const Mat<T>& dec,
                       Eigen::Index tgt_steps, Eigen::Index batch, AttentionCache<T>& c, Mat<T>& context) {
  const Eigen::Index H = enc.rows();
  reserve(context, H, tgt_steps * batch);
  if (static_cast<Eigen::Index>(c.weights.size()) < batch) c.weights.resize(static_cast<std::size_t>(batch));
  for (Eigen::Index b = 0; b < batch; ++b) {
    Mat<T>& a = c.weights[static_cast<std::size_t>(b)];
    a.resize(src_steps, tgt_steps);
    auto e = batch_item(enc, src_steps, batch, b);
    auto d = batch_item(dec, tgt_steps, batch, b);
    a.noalias() = e.transpose() * d;
    for (Eigen::Index j = 0; j < tgt_steps; ++j) masked_softmax_column(a, j, src_mask, b, src_steps);
    auto ctx = batch_item(context, tgt_steps, batch, b);
    ctx.noalias() = e * a;
  }
}

// Accumulates into d_enc (H x TxB) and d_dec (H x TyB). d_weights_extra (Tx x
// TyB, time-major like d_context): a gradient on the attention weights
// themselves (the copy mechanism's), added before the softmax backward.
template <class T>
void attention_backward(const Mat<T>& enc, Eigen::Index src_steps, const Mat<T>& dec, Eigen::Index tgt_steps,
                        Eigen::Index batch, const Mat<T>& d_context, AttentionCache<T>& c, Mat<T>& d_enc,
                        Mat<T>& d_dec, const Mat<T>* d_weights_extra = nullptr) {
  for (Eigen::Index b = 0; b < batch; ++b) {
    const Mat<T>& a = c.weights[static_cast<std::size_t>(b)];
    auto e = batch_item(enc, src_steps, batch, b);
    auto d = batch_item(dec, tgt_steps, batch, b);
    auto dc = batch_item(d_context, tgt_steps, batch, b);
    auto de = batch_item(d_enc, src_steps, batch, b);
    auto dd = batch_item(d_dec, tgt_steps, batch, b);
    c.d_weights.resize(src_steps, tgt_steps);
    c.d_weights.noalias() = e.transpose() * dc;
    if (d_weights_extra) c.d_weights += batch_item(*d_weights_extra, tgt_steps, batch, b);
    de.noalias() += dc * a.transpose();
    // Softmax backward: ds = a * (da - sum(a * da)); masked entries have a = 0.
    c.d_scores.resize(src_steps, tgt_steps);
    for (Eigen::Index j = 0; j < tgt_steps; ++j) {
      const T dot = a.col(j).dot(c.d_weights.col(j));
      c.d_scores.col(j) = a.col(j).array() * (c.d_weights.col(j).array() - dot);
    }
    de.noalias() += d * c.d_scores.transpose();
    dd.noalias() += e * c.d_scores;
  }
}

// attention_forward and attention_backward for target step t alone, for a
// decoder that needs each step's context before it runs the next (input
// feeding). The forward pass at t == 0 sizes the cache and context for all
// tgt_steps; the backward pass runs t = tgt_steps - 1, ..., 0.
template <class T>
void attention_step_forward(const Mat<T>& enc, const Mat<T>& src_mask, Eigen::Index src_steps, const Mat<T>& dec,
                            Eigen::Index t, Eigen::Index tgt_steps, Eigen::Index batch, AttentionCache<T>& c,
                            Mat<T>& context) {
  if (t == 0) {
    reserve(context, enc.rows(), tgt_steps * batch);
    if (static_cast<Eigen::Index>(c.weights.size()) < batch) c.weights.resize(static_cast<std::size_t>(batch));
    for (Eigen::Index b = 0; b < batch; ++b) c.weights[static_cast<std::size_t>(b)].resize(src_steps, tgt_steps);
  }
  for (Eigen::Index b = 0; b < batch; ++b) {
    Mat<T>& a = c.weights[static_cast<std::size_t>(b)];
    auto e = batch_item(enc, src_steps, batch, b);
    a.col(t).noalias() = e.transpose() * dec.col(t * batch + b);
    masked_softmax_column(a, t, src_mask, b, src_steps);
    context.col(t * batch + b).noalias() = e * a.col(t);
  }
}

template <class T>
void attention_step_backward(const Mat<T>& enc, Eigen::Index src_steps, const Mat<T>& dec, Eigen::Index t,
                             Eigen::Index batch, const Mat<T>& d_context, AttentionCache<T>& c, Mat<T>& d_enc,
                             Mat<T>& d_dec, const Mat<T>* d_weights_extra = nullptr) {
  for (Eigen::Index b = 0; b < batch; ++b) {
    const Mat<T>& a = c.weights[static_cast<std::size_t>(b)];
    const Eigen::Index j = t * batch + b;
    auto e = batch_item(enc, src_steps, batch, b);
    auto de = batch_item(d_enc, src_steps, batch, b);
    c.d_weights.resize(src_steps, 1);
    c.d_weights.noalias() = e.transpose() * d_context.col(j);
    if (d_weights_extra) c.d_weights.col(0) += d_weights_extra->col(j);
    de.noalias() += d_context.col(j) * a.col(t).transpose();
    const T dot = a.col(t).dot(c.d_weights.col(0));  // softmax backward, as attention_backward
    c.d_scores = (a.col(t).array() * (c.d_weights.col(0).array() - dot)).matrix();
    de.noalias() += dec.col(j) * c.d_scores.transpose();
    d_dec.col(j).noalias() += e * c.d_scores;
  }
}

// ---------------------------------------------------------------- attentional hidden layer

// h_att = tanh(ws s + wc c + b): combines the decoder state with its context.
// The _columns forms work on columns [first, first + n) of matrices already
// large enough (input feeding combines one step at a time).
template <class T>
void combine_forward_columns(const ConstMatMap<T>& ws, const ConstMatMap<T>& wc, const ConstMatMap<T>& bias,
                             const Mat<T>& s, const Mat<T>& ctx, Eigen::Index first, Eigen::Index n, Mat<T>& out) {
  auto o = out.middleCols(first, n);
  o.noalias() = ws * s.middleCols(first, n);
  o.noalias() += wc * ctx.middleCols(first, n);
  o.colwise() += bias.col(0);
  o = o.array().tanh().matrix();
}

template <class T>
void combine_forward(const ConstMatMap<T>& ws, const ConstMatMap<T>& wc, const ConstMatMap<T>& bias,
                     const Mat<T>& s, const Mat<T>& ctx, Eigen::Index n, Mat<T>& out) {
  reserve(out, ws.rows(), n);
  combine_forward_columns(ws, wc, bias, s, ctx, 0, n, out);
}

// d_out is overwritten with the pre-activation gradient. Writes d_s and d_ctx.
template <class T>
void combine_backward_columns(const ConstMatMap<T>& ws, const ConstMatMap<T>& wc, const Mat<T>& s, const Mat<T>& ctx,
                              const Mat<T>& out, Eigen::Index first, Eigen::Index n, Mat<T>& d_out, MatMap<T>& g_ws,
                              MatMap<T>& g_wc, MatMap<T>& g_b, Mat<T>& d_s, Mat<T>& d_ctx) {
  auto d = d_out.middleCols(first, n);
  d.array() *= T(1) - out.middleCols(first, n).array().square();
  g_ws.noalias() += d * s.middleCols(first, n).transpose();
  g_wc.noalias() += d * ctx.middleCols(first, n).transpose();
  g_b += d.rowwise().sum();
  d_s.middleCols(first, n).noalias() = ws.transpose() * d;
  d_ctx.middleCols(first, n).noalias() = wc.transpose() * d;
}

template <class T>
void combine_backward(const ConstMatMap<T>& ws, const ConstMatMap<T>& wc, const Mat<T>& s, const Mat<T>& ctx,
                      const Mat<T>& out, Eigen::Index n, Mat<T>& d_out, MatMap<T>& g_ws, MatMap<T>& g_wc,
                      MatMap<T>& g_b, Mat<T>& d_s, Mat<T>& d_ctx) {
  reserve(d_s, s.rows(), n);
  reserve(d_ctx, ctx.rows(), n);
  combine_backward_columns(ws, wc, s, ctx, out, 0, n, d_out, g_ws, g_wc, g_b, d_s, d_ctx);
}

// ---------------------------------------------------------------- output softmax + cross-entropy

// logits = w h + b; loss = sum over columns with weight(j) > 0 of
// -weight(j) * log softmax(logits)[target(j)]. Returns the loss; d_h gets its
// gradient, g_w / g_b accumulate. With label smoothing e > 0 the target is
// (1 - e) on target(j) plus e spread evenly over the whole vocabulary, so the
// column's loss is -weight(j) * ((1 - e) log p(target) + e * mean log p)
// (Szegedy et al. 2016): a model is never rewarded for being certain.
template <class T>
struct OutputCache {
  Mat<T> probs;  // V x n
};

// With the copy mechanism (see copy_gate_forward below) the loss is that of
// the mixture g * softmax + (1 - g) * copied attention instead: `copy` holds
// the gate logits (1 x n), batch item b's attention weights attention[b]
// (src_steps x tgt_steps) and the copy targets src_copy (src_steps * batch,
// time-major); column j = t * batch + b. It also gets the gradients of the
// gate logits (1 x n) and of the attention weights (src_steps x n).
template <class T>
struct CopyLoss {
  const Mat<T>& gate_logit;
  const std::vector<Mat<T>>& attention;
  const std::vector<int>& src_copy;
  Eigen::Index src_steps, batch;
  Mat<T>& d_gate_logit;
  Mat<T>& d_attention;
};

// One column of the copy mixture's loss: p.col(j) arrives as the softmax and
// leaves as the logit gradient.
template <class T, class Probs>
void copy_mixture_column(CopyLoss<T>& copy, Eigen::Index j, int y, T wj, Probs& p, T& loss) {
  const Eigen::Index t = j / copy.batch, b = j % copy.batch;
  const Mat<T>& a = copy.attention[static_cast<std::size_t>(b)];
  auto copies_y = [&](Eigen::Index i) { return copy.src_copy[static_cast<std::size_t>(i * copy.batch + b)] == y; };
  T copied = 0;
  for (Eigen::Index i = 0; i < copy.src_steps; ++i)
    if (copies_y(i)) copied += a(i, t);
  const T g = T(1) / (T(1) + std::exp(-copy.gate_logit(0, j)));
  const T generated = p(y, j);
  const T mixed = std::max(g * generated + (T(1) - g) * copied, std::numeric_limits<T>::min());
  loss -= wj * std::log(mixed);
  // d loss / d logits = w * r * (p - onehot), r = g p(y) / mixed: the share of y's mass that was generated.
  const T r = g * generated / mixed;
  p.col(j) *= wj * r;
  p(y, j) -= wj * r;
  copy.d_gate_logit(0, j) = -wj * (generated - copied) / mixed * g * (T(1) - g);
  const T d_copied = -wj * (T(1) - g) / mixed;
  for (Eigen::Index i = 0; i < copy.src_steps; ++i)
    if (copies_y(i)) copy.d_attention(i, j) = d_copied;
}

template <class T>
T softmax_xent_forward_backward(const ConstMatMap<T>& w, const ConstMatMap<T>& bias, const Mat<T>& h,
                                Eigen::Index n, const std::vector<int>& targets, const std::vector<T>& weight,
                                OutputCache<T>& c, MatMap<T>& g_w, MatMap<T>& g_b, Mat<T>& d_h,
                                std::type_identity_t<CopyLoss<T>>* copy = nullptr,
                                std::type_identity_t<T> label_smoothing = 0) {
  reserve(c.probs, w.rows(), n);
  if (copy) {
    reserve(copy->d_gate_logit, 1, n);
    reserve(copy->d_attention, copy->src_steps, n);
    copy->d_gate_logit.leftCols(n).setZero();
    copy->d_attention.leftCols(n).setZero();
  }
  auto p = c.probs.leftCols(n);
  p.noalias() = w * h.leftCols(n);
  p.colwise() += bias.col(0);
  T loss = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const T wj = weight[static_cast<std::size_t>(j)];
    if (wj == T(0)) {
      p.col(j).setZero();
      continue;
    }
    const T best = p.col(j).maxCoeff();
    const T logit_sum = label_smoothing > 0 ? p.col(j).sum() : T(0);
    p.col(j).array() = (p.col(j).array() - best).exp();
    const T sum = p.col(j).sum();
    p.col(j) /= sum;
    const int y = targets[static_cast<std::size_t>(j)];
    if (copy) {
      copy_mixture_column(*copy, j, y, wj, p, loss);
      continue;
    }
    if (label_smoothing > 0) {
      const T vocabulary = static_cast<T>(p.rows());
      const T mean_log_p = logit_sum / vocabulary - best - std::log(sum);
      loss -= wj * ((T(1) - label_smoothing) * std::log(std::max(p(y, j), std::numeric_limits<T>::min())) +
                    label_smoothing * mean_log_p);
      p.col(j) *= wj;  // w * (p - target distribution)
      p(y, j) -= wj * (T(1) - label_smoothing);
      p.col(j).array() -= wj * label_smoothing / vocabulary;
      continue;
    }
    loss -= wj * std::log(std::max(p(y, j), std::numeric_limits<T>::min()));
    p.col(j) *= wj;  // becomes the logit gradient: w * (p - onehot)
    p(y, j) -= wj;
  }
  g_w.noalias() += p * h.leftCols(n).transpose();
  g_b += p.rowwise().sum();
  reserve(d_h, h.rows(), n);
  d_h.leftCols(n).noalias() = w.transpose() * p;
  return loss;
}

// ---------------------------------------------------------------- copy mechanism (pointer-generator)

// See et al. 2017: the output distribution mixes generation and copying,
//   p(y) = g * softmax(w h + b)[y] + (1 - g) * sum of a_i over source positions i with copy(i) = y,
// g = sigmoid(z) a gate per target step, a the step's attention weights and
// copy(i) the target id that source token i copies to (-1: none). The gate's
// logit z = ws s + wc ctx + we emb(y_prev) + b reads the decoder's top state,
// its context and its input token's embedding (copy_gate_forward).
template <class T>
void copy_gate_forward(const ConstMatMap<T>& ws, const ConstMatMap<T>& wc, const ConstMatMap<T>& we,
                       const ConstMatMap<T>& bias, const Mat<T>& s, const Mat<T>& ctx, const ConstMatMap<T>& embedding,
                       const std::vector<int>& ids, Eigen::Index n, Mat<T>& z) {
  reserve(z, 1, n);
  z.leftCols(n).noalias() = ws * s.leftCols(n);
  z.leftCols(n).noalias() += wc * ctx.leftCols(n);
  for (Eigen::Index j = 0; j < n; ++j)
    z(0, j) += we.row(0).dot(embedding.col(ids[static_cast<std::size_t>(j)])) + bias(0, 0);
}

// Accumulates the gate's parameter and embedding gradients from dz (1 x n).
template <class T>
void copy_gate_backward_parameters(const ConstMatMap<T>& we, const Mat<T>& s, const Mat<T>& ctx,
                                   const ConstMatMap<T>& embedding, const std::vector<int>& ids, Eigen::Index n,
                                   const Mat<T>& dz, MatMap<T>& g_ws, MatMap<T>& g_wc, MatMap<T>& g_we, MatMap<T>& g_b,
                                   MatMap<T>& g_embedding) {
  g_ws.noalias() += dz.leftCols(n) * s.leftCols(n).transpose();
  g_wc.noalias() += dz.leftCols(n) * ctx.leftCols(n).transpose();
  g_b(0, 0) += dz.leftCols(n).sum();
  for (Eigen::Index j = 0; j < n; ++j) {
    const T d = dz(0, j);
    if (d == T(0)) continue;
    const int id = ids[static_cast<std::size_t>(j)];
    g_we.row(0) += d * embedding.col(id).transpose();
    g_embedding.col(id) += d * we.row(0).transpose();
  }
}

// Adds the gate's gradient to its state and context inputs, columns [first, first + n).
template <class T>
void copy_gate_backward_inputs(const ConstMatMap<T>& ws, const ConstMatMap<T>& wc, const Mat<T>& dz,
                               Eigen::Index first, Eigen::Index n, Mat<T>& d_s, Mat<T>& d_ctx) {
  d_s.middleCols(first, n).noalias() += ws.transpose() * dz.middleCols(first, n);
  d_ctx.middleCols(first, n).noalias() += wc.transpose() * dz.middleCols(first, n);
}


}  // namespace nlbtc::nn::detail
