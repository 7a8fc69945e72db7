// The whole encoder-decoder for training: parameters as one flat array (so the
// optimizer, clipping, checkpoints and the file format treat them uniformly),
// and a batched forward + backward pass built from layers.hpp. Internal header.
#pragma once

#include <algorithm>
#include <cstdint>
#include <new>
#include <string>
#include <vector>

#include "layers.hpp"
#include "nlbtc/nn.hpp"

namespace nlbtc::nn::detail {

// Buffers that Eigen reads through maps (parameters, gradients, optimizer
// state) start on a 64-byte boundary. Eigen's vectorized loops peel to an
// aligned address, so a buffer at another alignment is summed in another
// order: without this, training results depended on where the allocator put
// them (seen: two trainings in one process with different weights).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kAlignment); }
  friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
};
using FloatBuffer = std::vector<float, CacheLineAllocator<float>>;

struct Shapes {
  int src_vocab = 0;
  int tgt_vocab = 0;
  int embedding = 200;
  int hidden = 200;
  bool bidirectional = false;
  int layers = 1;  // stacked recurrent layers, in the encoder and in the decoder
  Cell cell = Cell::gru;
  bool input_feeding = false;  // decoder layer 0 also reads the previous attentional vector
  bool copy = false;           // the output mixes the softmax with copying through attention
  int gates() const { return cell == Cell::lstm ? 4 : 3; }  // gate blocks per recurrent weight matrix
  int encoder_hidden() const { return bidirectional ? hidden / 2 : hidden; }
  int encoder_output() const { return bidirectional ? 2 * encoder_hidden() : encoder_hidden(); }
};

// The tensor shapes of a model with these hyperparameters and vocabulary sizes.
inline Shapes shapes_of(const Hyperparameters& h, int src_vocab, int tgt_vocab) {
  return Shapes{src_vocab, tgt_vocab, h.embedding, h.hidden, h.bidirectional, h.layers, h.cell, h.input_feeding,
                h.copy};
}

struct TensorShape {
  std::string name;
  int rows = 0;
  int cols = 0;
};

// The target id a source word copies to (the copy mechanism): the target
// token spelled the same, -1 when there is none or it is a special token.
inline int copy_target(const Vocabulary& target, std::string_view word) {
  const int id = target.id(word);
  return id > Vocabulary::kEnd ? id : -1;
}

// Every parameter tensor, in storage order. The file format stores the same list.
inline std::vector<TensorShape> parameter_shapes(const Shapes& s) {
  const int he = s.encoder_hidden(), h = s.hidden, e = s.embedding;
  const int ge = s.gates() * he, gd = s.gates() * h;  // rows of an encoder's, a decoder's gate matrices
  std::vector<TensorShape> t = {
      {"src_embedding", e, s.src_vocab},
      {"enc_fwd.wx", ge, e}, {"enc_fwd.wh", ge, he}, {"enc_fwd.bx", ge, 1}, {"enc_fwd.bh", ge, 1}};
  if (s.bidirectional) {
    t.insert(t.end(), {{"enc_bwd.wx", ge, e}, {"enc_bwd.wh", ge, he},
                       {"enc_bwd.bx", ge, 1}, {"enc_bwd.bh", ge, 1}});
  }
  t.insert(t.end(), {{"tgt_embedding", e, s.tgt_vocab},
                     {"dec.wx", gd, e}, {"dec.wh", gd, h}, {"dec.bx", gd, 1}, {"dec.bh", gd, 1},
                     {"combine.ws", h, h}, {"combine.wc", h, h}, {"combine.b", h, 1},
                     {"out.w", s.tgt_vocab, h}, {"out.b", s.tgt_vocab, 1}});
  // Layers above the first come last, so a one-layer model's layout is that
  // of the format's first version. Layer l reads layer l-1's outputs.
  for (int l = 1; l < s.layers; ++l) {
    const std::string n = std::to_string(l);
    t.insert(t.end(), {{"enc_fwd." + n + ".wx", ge, s.encoder_output()}, {"enc_fwd." + n + ".wh", ge, he},
                       {"enc_fwd." + n + ".bx", ge, 1}, {"enc_fwd." + n + ".bh", ge, 1}});
    if (s.bidirectional) {
      t.insert(t.end(), {{"enc_bwd." + n + ".wx", ge, s.encoder_output()}, {"enc_bwd." + n + ".wh", ge, he},
                         {"enc_bwd." + n + ".bx", ge, 1}, {"enc_bwd." + n + ".bh", ge, 1}});
    }
    t.insert(t.end(), {{"dec." + n + ".wx", gd, h}, {"dec." + n + ".wh", gd, h}, {"dec." + n + ".bx", gd, 1},
                       {"dec." + n + ".bh", gd, 1}});
  }
  // Input feeding's weights on the previous attentional vector, after everything else.
  if (s.input_feeding) t.push_back({"dec.wf", gd, h});
  // The copy gate's weights on the decoder state, context and input embedding, and its bias: last.
  if (s.copy) t.insert(t.end(), {{"copy.ws", 1, h}, {"copy.wc", 1, h}, {"copy.we", 1, e}, {"copy.b", 1, 1}});
  return t;
}

inline std::size_t parameter_count(const Shapes& s) {
  std::size_t n = 0;
  for (const TensorShape& t : parameter_shapes(s)) n += static_cast<std::size_t>(t.rows) * t.cols;
  return n;
}

// Named views into a flat parameter (or gradient) array. Ptr is `const T*`
// for weights and `T*` for gradients.
template <class T, class MapType>
struct Views {
  MapType src_embedding{nullptr, 0, 0};
  MapType enc_fwd[4] = {{nullptr, 0, 0}, {nullptr, 0, 0}, {nullptr, 0, 0}, {nullptr, 0, 0}};
  MapType enc_bwd[4] = {{nullptr, 0, 0}, {nullptr, 0, 0}, {nullptr, 0, 0}, {nullptr, 0, 0}};
  MapType tgt_embedding{nullptr, 0, 0};
  MapType dec[4] = {{nullptr, 0, 0}, {nullptr, 0, 0}, {nullptr, 0, 0}, {nullptr, 0, 0}};
  MapType combine_ws{nullptr, 0, 0}, combine_wc{nullptr, 0, 0}, combine_b{nullptr, 0, 0};
  MapType out_w{nullptr, 0, 0}, out_b{nullptr, 0, 0};
  // Layers 1.. (4 tensors each, as enc_fwd): layer l at index 4 * (l - 1).
  std::vector<MapType> enc_fwd_up, enc_bwd_up, dec_up;
  MapType dec_feed{nullptr, 0, 0};  // with input feeding only
  // The copy gate (with copy only): weights on the state, context and input embedding; bias.
  MapType copy_ws{nullptr, 0, 0}, copy_wc{nullptr, 0, 0}, copy_we{nullptr, 0, 0}, copy_b{nullptr, 0, 0};
};

template <class T, class MapType, class Ptr>
Views<T, MapType> bind_views(Ptr data, const Shapes& s) {
  Views<T, MapType> v;
  std::vector<MapType*> slots = {&v.src_embedding, &v.enc_fwd[0], &v.enc_fwd[1], &v.enc_fwd[2], &v.enc_fwd[3]};
  if (s.bidirectional) slots.insert(slots.end(), {&v.enc_bwd[0], &v.enc_bwd[1], &v.enc_bwd[2], &v.enc_bwd[3]});
  slots.insert(slots.end(), {&v.tgt_embedding, &v.dec[0], &v.dec[1], &v.dec[2], &v.dec[3], &v.combine_ws,
                             &v.combine_wc, &v.combine_b, &v.out_w, &v.out_b});
  const std::vector<TensorShape> shapes = parameter_shapes(s);
  std::size_t i = 0;
  for (; i < slots.size(); ++i) {
    new (slots[i]) MapType(data, shapes[i].rows, shapes[i].cols);
    data += static_cast<std::size_t>(shapes[i].rows) * shapes[i].cols;
  }
  auto next = [&](std::vector<MapType>& into) {
    for (int k = 0; k < 4; ++k, ++i) {
      into.emplace_back(data, shapes[i].rows, shapes[i].cols);
      data += static_cast<std::size_t>(shapes[i].rows) * shapes[i].cols;
    }
  };
  for (int l = 1; l < s.layers; ++l) {
    next(v.enc_fwd_up);
    if (s.bidirectional) next(v.enc_bwd_up);
    next(v.dec_up);
  }
  auto single = [&](MapType& into) {
    new (&into) MapType(data, shapes[i].rows, shapes[i].cols);
    data += static_cast<std::size_t>(shapes[i].rows) * shapes[i].cols;
    ++i;
  };
  if (s.input_feeding) single(v.dec_feed);
  if (s.copy) {
    for (MapType* m : {&v.copy_ws, &v.copy_wc, &v.copy_we, &v.copy_b}) single(*m);
  }
  return v;
}

template <class T>
using WeightViews = Views<T, ConstMatMap<T>>;
template <class T>
using GradViews = Views<T, MatMap<T>>;

template <class T>
RecurrentWeights<T> recurrent_weights(const ConstMatMap<T> (&m)[4]) {
  return RecurrentWeights<T>{m[0], m[1], m[2], m[3]};
}
template <class T>
RecurrentGrads<T> recurrent_grads(MatMap<T> (&m)[4]) {
  return RecurrentGrads<T>{m[0], m[1], m[2], m[3]};
}
// Layer l >= 1 of a stack stored as in Views::enc_fwd_up.
template <class T>
RecurrentWeights<T> recurrent_weights(const std::vector<ConstMatMap<T>>& up, int l) {
  const std::size_t i = 4 * static_cast<std::size_t>(l - 1);
  return RecurrentWeights<T>{up[i], up[i + 1], up[i + 2], up[i + 3]};
}
template <class T>
RecurrentGrads<T> recurrent_grads(std::vector<MatMap<T>>& up, int l) {
  const std::size_t i = 4 * static_cast<std::size_t>(l - 1);
  return RecurrentGrads<T>{up[i], up[i + 1], up[i + 2], up[i + 3]};
}

// A padded, time-major batch. Target step t predicts tgt_out from tgt_in
// (<s> y1 ... yn  ->  y1 ... yn </s>).
template <class T>
struct Batch {
  Eigen::Index size = 0, src_steps = 0, tgt_steps = 0;
  std::vector<int> src;      // src_steps * size, column t * size + b
  Mat<T> src_mask;           // src_steps x size
  std::vector<int> tgt_in;   // tgt_steps * size
  std::vector<int> tgt_out;  // tgt_steps * size
  Mat<T> tgt_mask;           // tgt_steps x size
  std::vector<T> tgt_weight; // per column: mask * loss scale
  T label_smoothing = 0;     // the loss's target puts this much of its mass evenly on every token
  // With copy: src_steps * size, the target id each source token copies to (-1: none).
  std::vector<int> src_copy;
};

template <class T>
struct DropoutMasks {
  Mat<T> src, tgt, combined;  // same shapes as what they multiply; empty = no dropout
};

template <class T>
struct Workspace {
  Mat<T> src_x, tgt_x, d_src_x, d_tgt_x, d_src_x_bwd;
  RecurrentCache<T> enc_fwd, enc_bwd, dec;
  Mat<T> enc_out, dec_h0, dec_c0, d_enc_out, d_enc_half, d_enc_cell, d_dec_out;
  AttentionCache<T> attention;
  Mat<T> context, combined, d_combined, d_context, d_dec_from_combine;
  OutputCache<T> output;
  Mat<T> zero_state, combined_dropped;
  Mat<T> enc_fwd_table, enc_bwd_table, dec_table, d_table;
  // Layers 1..: their caches (index l - 1), every encoder layer's output and
  // the decoder's initial state for it (index l), and gradient buffers.
  std::vector<RecurrentCache<T>> enc_fwd_up, enc_bwd_up, dec_up;
  std::vector<Mat<T>> enc_layer_out, dec_layer_h0, dec_layer_c0, d_enc_layer, d_dec_layer;
  Mat<T> d_x_fwd, d_x_bwd;
  Mat<T> copy_gate, d_copy_gate, d_copy_attention;  // copy only
};

// One recurrent layer's recurrence and its backward pass, for either cell.
// The GRU has no memory cell: c0 and d_cell_final are ignored.
template <class T>
void recur(Cell cell, const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& h0, const Mat<T>& c0,
           Eigen::Index steps, Eigen::Index batch, bool reverse, RecurrentCache<T>& c) {
  if (cell == Cell::lstm) {
    lstm_recur(w, mask, h0, c0, steps, batch, reverse, c);
  } else {
    gru_recur(w, mask, h0, steps, batch, reverse, c);
  }
}

template <class T>
void backward_recur(Cell cell, const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& d_out,
                    const Mat<T>* d_cell_final, RecurrentCache<T>& c, RecurrentGrads<T>& g) {
  if (cell == Cell::lstm) {
    lstm_backward_recur(w, mask, d_out, d_cell_final, c, g);
  } else {
    gru_backward_recur(w, mask, d_out, c, g);
  }
}

// The same in parts (see gru_recur_begin), for the step-by-step decoder of
// input feeding.
template <class T>
void recur_begin(Cell cell, const RecurrentWeights<T>& w, Eigen::Index steps, Eigen::Index batch, bool reverse,
                 RecurrentCache<T>& c) {
  if (cell == Cell::lstm) {
    lstm_recur_begin(w, steps, batch, reverse, c);
  } else {
    gru_recur_begin(w, steps, batch, reverse, c);
  }
}

template <class T>
void recur_step(Cell cell, const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& h0, const Mat<T>& c0,
                Eigen::Index s, RecurrentCache<T>& c) {
  if (cell == Cell::lstm) {
    lstm_recur_step(w, mask, h0, c0, s, c);
  } else {
    gru_recur_step(w, mask, h0, s, c);
  }
}

template <class T>
void backward_begin(Cell cell, const RecurrentWeights<T>& w, const Mat<T>* d_cell_final, RecurrentCache<T>& c) {
  if (cell == Cell::lstm) {
    lstm_backward_begin(w, d_cell_final, c);
  } else {
    gru_backward_begin(w, c);
  }
}

template <class T>
void backward_step(Cell cell, const RecurrentWeights<T>& w, const Mat<T>& mask, const Mat<T>& d_out, Eigen::Index s,
                   RecurrentCache<T>& c) {
  if (cell == Cell::lstm) {
    lstm_backward_step(w, mask, d_out, s, c);
  } else {
    gru_backward_step(w, mask, d_out, s, c);
  }
}

template <class T>
void backward_end(Cell cell, RecurrentCache<T>& c, RecurrentGrads<T>& g) {
  if (cell == Cell::lstm) {
    lstm_backward_end(c, g);
  } else {
    gru_backward_end(c, g);
  }
}

// The encoder or decoder input: with dropout on the embeddings, embed, drop
// and project per step; without, project the vocabulary once (see
// recurrent_project_vocabulary).
template <class T>
void project_inputs(const RecurrentWeights<T>& w, const ConstMatMap<T>& embedding, const std::vector<int>& ids,
                    const Mat<T>& drop, Mat<T>& x, Mat<T>& table, RecurrentCache<T>& c) {
  const Eigen::Index n = static_cast<Eigen::Index>(ids.size());
  if (drop.size() == 0) {
    recurrent_project_vocabulary(w, embedding, ids, table, c);
    return;
  }
  embedding_forward(embedding, ids, x);
  dropout_apply(x, n, drop);
  recurrent_project(w, x, n, c);
}

template <class T>
void project_inputs_backward(const RecurrentWeights<T>& w, const ConstMatMap<T>& embedding, const std::vector<int>& ids,
                             const Mat<T>& drop, const Mat<T>& x, Mat<T>& d_x, Mat<T>& d_table, RecurrentCache<T>& c,
                             RecurrentGrads<T>& g, MatMap<T>& d_embedding) {
  if (drop.size() == 0) {
    recurrent_backward_vocabulary(w, embedding, ids, c, d_table, g, d_embedding);
    return;
  }
  recurrent_backward_project(w, x, c, g, d_x);
  dropout_apply(d_x, static_cast<Eigen::Index>(ids.size()), drop);
  embedding_backward(ids, d_x, d_embedding);
}

// Loss (sum of token cross-entropies, each weighted by tgt_weight) of one batch;
// accumulates d loss / d params into `g`. With several layers, layer l of the
// encoder reads layer l-1's outputs (both directions), decoder layer l starts
// from encoder layer l's final state and reads decoder layer l-1's outputs,
// and attention works on the top layers.
template <class T>
T forward_backward(const WeightViews<T>& w, const Shapes& s, const Batch<T>& batch, const DropoutMasks<T>& drop,
                   Workspace<T>& ws, GradViews<T>& g) {
  const Eigen::Index B = batch.size, Tx = batch.src_steps, Ty = batch.tgt_steps;
  const Eigen::Index nx = Tx * B, ny = Ty * B;
  const Eigen::Index he = s.encoder_hidden(), H = s.hidden;
  const int L = std::max(1, s.layers);
  const auto up = static_cast<std::size_t>(L - 1);
  ws.enc_fwd_up.resize(up);
  ws.enc_bwd_up.resize(up);
  ws.dec_up.resize(up);
  ws.enc_layer_out.resize(static_cast<std::size_t>(L));
  ws.dec_layer_h0.resize(static_cast<std::size_t>(L));
  ws.dec_layer_c0.resize(static_cast<std::size_t>(L));
  ws.d_enc_layer.resize(static_cast<std::size_t>(L));
  ws.d_dec_layer.resize(static_cast<std::size_t>(L));
  auto layer = [](int l) { return static_cast<std::size_t>(l); };
  auto enc_fwd_w = [&](int l) { return l == 0 ? recurrent_weights(w.enc_fwd) : recurrent_weights(w.enc_fwd_up, l); };
  auto enc_bwd_w = [&](int l) { return l == 0 ? recurrent_weights(w.enc_bwd) : recurrent_weights(w.enc_bwd_up, l); };
  auto dec_w = [&](int l) { return l == 0 ? recurrent_weights(w.dec) : recurrent_weights(w.dec_up, l); };
  auto enc_fwd_c = [&](int l) -> RecurrentCache<T>& { return l == 0 ? ws.enc_fwd : ws.enc_fwd_up[layer(l - 1)]; };
  auto enc_bwd_c = [&](int l) -> RecurrentCache<T>& { return l == 0 ? ws.enc_bwd : ws.enc_bwd_up[layer(l - 1)]; };
  auto dec_c = [&](int l) -> RecurrentCache<T>& { return l == 0 ? ws.dec : ws.dec_up[layer(l - 1)]; };
  auto enc_out = [&](int l) -> Mat<T>& { return l == L - 1 ? ws.enc_out : ws.enc_layer_out[layer(l)]; };
  auto dec_h0 = [&](int l) -> Mat<T>& { return l == 0 ? ws.dec_h0 : ws.dec_layer_h0[layer(l)]; };
  auto dec_c0 = [&](int l) -> Mat<T>& { return l == 0 ? ws.dec_c0 : ws.dec_layer_c0[layer(l)]; };
  const bool lstm = s.cell == Cell::lstm;

  // Encoder.
  reserve(ws.zero_state, he, B);
  ws.zero_state.setZero();
  for (int l = 0; l < L; ++l) {
    const RecurrentWeights<T> fwd = enc_fwd_w(l);
    if (l == 0) {
      project_inputs(fwd, w.src_embedding, batch.src, drop.src, ws.src_x, ws.enc_fwd_table, ws.enc_fwd);
    } else {
      recurrent_project(fwd, enc_out(l - 1), nx, enc_fwd_c(l));
    }
    recur(s.cell, fwd, batch.src_mask, ws.zero_state, ws.zero_state, Tx, B, false, enc_fwd_c(l));
    Mat<T>& out = enc_out(l);
    Mat<T>& h0 = dec_h0(l);
    Mat<T>& c0 = dec_c0(l);
    reserve(out, H, nx);
    reserve(h0, H, B);
    if (lstm) reserve(c0, H, B);
    const Mat<T>& fwd_out = enc_fwd_c(l).out;
    if (s.bidirectional) {
      const RecurrentWeights<T> bwd = enc_bwd_w(l);
      if (l > 0) {
        recurrent_project(bwd, enc_out(l - 1), nx, enc_bwd_c(l));
      } else if (drop.src.size() == 0) {
        recurrent_project_vocabulary(bwd, w.src_embedding, batch.src, ws.enc_bwd_table, ws.enc_bwd);
      } else {
        recurrent_project(bwd, ws.src_x, nx, ws.enc_bwd);  // same dropped embeddings as the forward direction
      }
      recur(s.cell, bwd, batch.src_mask, ws.zero_state, ws.zero_state, Tx, B, true, enc_bwd_c(l));
      const Mat<T>& bwd_out = enc_bwd_c(l).out;
      out.topRows(he).leftCols(nx) = fwd_out.leftCols(nx);
      out.bottomRows(he).leftCols(nx) = bwd_out.leftCols(nx);
      h0.topRows(he).leftCols(B) = fwd_out.middleCols((Tx - 1) * B, B);
      h0.bottomRows(he).leftCols(B) = bwd_out.leftCols(B);
      if (lstm) {  // the memory cell goes the same way as the state
        c0.topRows(he).leftCols(B) = enc_fwd_c(l).cell.middleCols((Tx - 1) * B, B);
        c0.bottomRows(he).leftCols(B) = enc_bwd_c(l).cell.leftCols(B);
      }
    } else {
      out.leftCols(nx) = fwd_out.leftCols(nx);
      h0.leftCols(B) = fwd_out.middleCols((Tx - 1) * B, B);
      if (lstm) c0.leftCols(B) = enc_fwd_c(l).cell.middleCols((Tx - 1) * B, B);
    }
  }

  // Decoder, attention, combination, output.
  const bool dropped = drop.combined.size() > 0;
  if (!s.input_feeding) {
    for (int l = 0; l < L; ++l) {
      const RecurrentWeights<T> dec = dec_w(l);
      if (l == 0) {
        project_inputs(dec, w.tgt_embedding, batch.tgt_in, drop.tgt, ws.tgt_x, ws.dec_table, ws.dec);
      } else {
        recurrent_project(dec, dec_c(l - 1).out, ny, dec_c(l));
      }
      recur(s.cell, dec, batch.tgt_mask, dec_h0(l), dec_c0(l), Ty, B, false, dec_c(l));
    }
    const Mat<T>& dec_top = dec_c(L - 1).out;
    attention_forward(ws.enc_out, batch.src_mask, Tx, dec_top, Ty, B, ws.attention, ws.context);
    combine_forward(w.combine_ws, w.combine_wc, w.combine_b, dec_top, ws.context, ny, ws.combined);
    if (dropped) {
      reserve(ws.combined_dropped, H, ny);
      ws.combined_dropped.leftCols(ny) = ws.combined.leftCols(ny);
      dropout_apply(ws.combined_dropped, ny, drop.combined);
    }
  } else {
    // Input feeding (Luong et al. 2015): decoder layer 0 also reads the
    // previous step's attentional vector (after dropout, as the output layer
    // sees it; zero before the first step), so the decoder layers, attention
    // and combination run one step at a time.
    project_inputs(dec_w(0), w.tgt_embedding, batch.tgt_in, drop.tgt, ws.tgt_x, ws.dec_table, ws.dec);
    for (int l = 0; l < L; ++l) {
      recur_begin(s.cell, dec_w(l), Ty, B, false, dec_c(l));
      if (l > 0) reserve(dec_c(l).xproj, dec_w(l).wx.rows(), ny);
    }
    reserve(ws.combined, H, ny);
    if (dropped) reserve(ws.combined_dropped, H, ny);
    const Mat<T>& fed = dropped ? ws.combined_dropped : ws.combined;
    const Mat<T>& dec_top = dec_c(L - 1).out;
    for (Eigen::Index t = 0; t < Ty; ++t) {
      const Eigen::Index col = t * B;
      if (t > 0) ws.dec.xproj.middleCols(col, B).noalias() += w.dec_feed * fed.middleCols(col - B, B);
      recur_step(s.cell, dec_w(0), batch.tgt_mask, dec_h0(0), dec_c0(0), t, ws.dec);
      for (int l = 1; l < L; ++l) {
        const RecurrentWeights<T> dec = dec_w(l);
        auto xp = dec_c(l).xproj.middleCols(col, B);
        xp.noalias() = dec.wx * dec_c(l - 1).out.middleCols(col, B);
        xp.colwise() += dec.bx.col(0);
        recur_step(s.cell, dec, batch.tgt_mask, dec_h0(l), dec_c0(l), t, dec_c(l));
      }
      attention_step_forward(ws.enc_out, batch.src_mask, Tx, dec_top, t, Ty, B, ws.attention, ws.context);
      combine_forward_columns(w.combine_ws, w.combine_wc, w.combine_b, dec_top, ws.context, col, B, ws.combined);
      if (dropped)
        ws.combined_dropped.middleCols(col, B) =
            (ws.combined.middleCols(col, B).array() * drop.combined.middleCols(col, B).array()).matrix();
    }
  }
  const Mat<T>& dec_top = dec_c(L - 1).out;
  const Mat<T>& output_input = dropped ? ws.combined_dropped : ws.combined;
  T loss = 0;
  const Mat<T>* d_copy_attention = nullptr;
  if (s.copy) {
    copy_gate_forward(w.copy_ws, w.copy_wc, w.copy_we, w.copy_b, dec_top, ws.context, w.tgt_embedding, batch.tgt_in, ny,
                      ws.copy_gate);
    CopyLoss<T> copy{ws.copy_gate, ws.attention.weights, batch.src_copy, Tx, B, ws.d_copy_gate, ws.d_copy_attention};
    loss = softmax_xent_forward_backward(w.out_w, w.out_b, output_input, ny, batch.tgt_out, batch.tgt_weight,
                                         ws.output, g.out_w, g.out_b, ws.d_combined, &copy);
    copy_gate_backward_parameters(w.copy_we, dec_top, ws.context, w.tgt_embedding, batch.tgt_in, ny, ws.d_copy_gate,
                                  g.copy_ws, g.copy_wc, g.copy_we, g.copy_b, g.tgt_embedding);
    d_copy_attention = &ws.d_copy_attention;
  } else {
    loss = softmax_xent_forward_backward(w.out_w, w.out_b, output_input, ny, batch.tgt_out, batch.tgt_weight,
                                         ws.output, g.out_w, g.out_b, ws.d_combined, nullptr, batch.label_smoothing);
  }

  // Backward.
  reserve(ws.d_enc_out, H, nx);
  ws.d_enc_out.leftCols(nx).setZero();
  if (s.input_feeding) {
    // Step by step, last to first: step t's attentional vector also gets the
    // gradient of step t + 1's decoder input; each layer's output that of the
    // layer above at the same step.
    reserve(ws.d_dec_out, H, ny);
    reserve(ws.d_context, H, ny);
    ws.d_dec_out.leftCols(ny).setZero();
    for (int l = 0; l < L; ++l) {
      backward_begin<T>(s.cell, dec_w(l), nullptr, dec_c(l));
      if (l < L - 1) reserve(ws.d_dec_layer[layer(l)], H, ny);
    }
    for (Eigen::Index t = Ty - 1; t >= 0; --t) {
      const Eigen::Index col = t * B;
      auto d_attentional = ws.d_combined.middleCols(col, B);
      if (t < Ty - 1) d_attentional.noalias() += w.dec_feed.transpose() * ws.dec.d_xproj.middleCols(col + B, B);
      if (dropped) d_attentional.array() *= drop.combined.middleCols(col, B).array();
      combine_backward_columns(w.combine_ws, w.combine_wc, dec_top, ws.context, ws.combined, col, B, ws.d_combined,
                               g.combine_ws, g.combine_wc, g.combine_b, ws.d_dec_out, ws.d_context);
      if (s.copy) copy_gate_backward_inputs(w.copy_ws, w.copy_wc, ws.d_copy_gate, col, B, ws.d_dec_out, ws.d_context);
      attention_step_backward(ws.enc_out, Tx, dec_top, t, B, ws.d_context, ws.attention, ws.d_enc_out, ws.d_dec_out,
                              d_copy_attention);
      for (int l = L - 1; l >= 0; --l) {
        const RecurrentWeights<T> dec = dec_w(l);
        backward_step(s.cell, dec, batch.tgt_mask, l == L - 1 ? ws.d_dec_out : ws.d_dec_layer[layer(l)], t, dec_c(l));
        if (l > 0)
          ws.d_dec_layer[layer(l - 1)].middleCols(col, B).noalias() =
              dec.wx.transpose() * dec_c(l).d_xproj.middleCols(col, B);
      }
    }
    const Mat<T>& fed = dropped ? ws.combined_dropped : ws.combined;
    if (Ty > 1) g.dec_feed.noalias() += ws.dec.d_xproj.middleCols(B, ny - B) * fed.leftCols(ny - B).transpose();
    for (int l = L - 1; l >= 0; --l) {
      const RecurrentWeights<T> dec = dec_w(l);
      RecurrentGrads<T> g_dec = l == 0 ? recurrent_grads(g.dec) : recurrent_grads(g.dec_up, l);
      backward_end(s.cell, dec_c(l), g_dec);
      if (l == 0) {
        project_inputs_backward(dec, w.tgt_embedding, batch.tgt_in, drop.tgt, ws.tgt_x, ws.d_tgt_x, ws.d_table, ws.dec,
                                g_dec, g.tgt_embedding);
      } else {
        g_dec.wx.noalias() += dec_c(l).d_xproj.leftCols(ny) * dec_c(l - 1).out.leftCols(ny).transpose();
        g_dec.bx += dec_c(l).d_xproj.leftCols(ny).rowwise().sum();
      }
    }
  } else {
    if (dropped) dropout_apply(ws.d_combined, ny, drop.combined);
    combine_backward(w.combine_ws, w.combine_wc, dec_top, ws.context, ws.combined, ny, ws.d_combined,
                     g.combine_ws, g.combine_wc, g.combine_b, ws.d_dec_out, ws.d_context);
    if (s.copy) copy_gate_backward_inputs(w.copy_ws, w.copy_wc, ws.d_copy_gate, 0, ny, ws.d_dec_out, ws.d_context);
    attention_backward(ws.enc_out, Tx, dec_top, Ty, B, ws.d_context, ws.attention, ws.d_enc_out, ws.d_dec_out,
                       d_copy_attention);
    const Mat<T>* d_dec = &ws.d_dec_out;
    for (int l = L - 1; l >= 0; --l) {
      const RecurrentWeights<T> dec = dec_w(l);
      RecurrentGrads<T> g_dec = l == 0 ? recurrent_grads(g.dec) : recurrent_grads(g.dec_up, l);
      backward_recur<T>(s.cell, dec, batch.tgt_mask, *d_dec, nullptr, dec_c(l), g_dec);
      if (l == 0) {
        project_inputs_backward(dec, w.tgt_embedding, batch.tgt_in, drop.tgt, ws.tgt_x, ws.d_tgt_x, ws.d_table, ws.dec,
                                g_dec, g.tgt_embedding);
      } else {
        recurrent_backward_project(dec, dec_c(l - 1).out, dec_c(l), g_dec, ws.d_dec_layer[layer(l - 1)]);
        d_dec = &ws.d_dec_layer[layer(l - 1)];
      }
    }
  }

  // Each decoder layer's initial state (and an LSTM's memory cell) is its
  // encoder layer's final one.
  for (int l = L - 1; l >= 0; --l) {
    Mat<T>& d_out = l == L - 1 ? ws.d_enc_out : ws.d_enc_layer[layer(l)];
    const Mat<T>& d_h0 = dec_c(l).d_h0;
    const Mat<T>& d_c0 = dec_c(l).d_c0;
    const RecurrentWeights<T> enc_fwd = enc_fwd_w(l);
    RecurrentGrads<T> g_fwd = l == 0 ? recurrent_grads(g.enc_fwd) : recurrent_grads(g.enc_fwd_up, l);
    if (s.bidirectional) {
      d_out.topRows(he).middleCols((Tx - 1) * B, B) += d_h0.topRows(he).leftCols(B);
      d_out.bottomRows(he).leftCols(B) += d_h0.bottomRows(he).leftCols(B);
      reserve(ws.d_enc_half, he, nx);
      ws.d_enc_half.leftCols(nx) = d_out.topRows(he).leftCols(nx);
      if (lstm) {
        reserve(ws.d_enc_cell, he, B);
        ws.d_enc_cell.leftCols(B) = d_c0.topRows(he).leftCols(B);
      }
      backward_recur(s.cell, enc_fwd, batch.src_mask, ws.d_enc_half, &ws.d_enc_cell, enc_fwd_c(l), g_fwd);
      ws.d_enc_half.leftCols(nx) = d_out.bottomRows(he).leftCols(nx);
      if (lstm) ws.d_enc_cell.leftCols(B) = d_c0.bottomRows(he).leftCols(B);
      const RecurrentWeights<T> enc_bwd = enc_bwd_w(l);
      RecurrentGrads<T> g_bwd = l == 0 ? recurrent_grads(g.enc_bwd) : recurrent_grads(g.enc_bwd_up, l);
      backward_recur(s.cell, enc_bwd, batch.src_mask, ws.d_enc_half, &ws.d_enc_cell, enc_bwd_c(l), g_bwd);
      if (l > 0) {
        recurrent_backward_project(enc_fwd, enc_out(l - 1), enc_fwd_c(l), g_fwd, ws.d_x_fwd);
        recurrent_backward_project(enc_bwd, enc_out(l - 1), enc_bwd_c(l), g_bwd, ws.d_x_bwd);
        Mat<T>& d_below = ws.d_enc_layer[layer(l - 1)];
        reserve(d_below, H, nx);
        d_below.leftCols(nx) = ws.d_x_fwd.leftCols(nx) + ws.d_x_bwd.leftCols(nx);
      } else if (drop.src.size() == 0) {
        recurrent_backward_vocabulary(enc_fwd, w.src_embedding, batch.src, ws.enc_fwd, ws.d_table, g_fwd, g.src_embedding);
        recurrent_backward_vocabulary(enc_bwd, w.src_embedding, batch.src, ws.enc_bwd, ws.d_table, g_bwd, g.src_embedding);
      } else {
        recurrent_backward_project(enc_fwd, ws.src_x, ws.enc_fwd, g_fwd, ws.d_src_x);
        recurrent_backward_project(enc_bwd, ws.src_x, ws.enc_bwd, g_bwd, ws.d_src_x_bwd);
        ws.d_src_x.leftCols(nx) += ws.d_src_x_bwd.leftCols(nx);
        dropout_apply(ws.d_src_x, nx, drop.src);
        embedding_backward(batch.src, ws.d_src_x, g.src_embedding);
      }
    } else {
      d_out.middleCols((Tx - 1) * B, B) += d_h0.leftCols(B);
      backward_recur(s.cell, enc_fwd, batch.src_mask, d_out, &d_c0, enc_fwd_c(l), g_fwd);
      if (l > 0) {
        recurrent_backward_project(enc_fwd, enc_out(l - 1), enc_fwd_c(l), g_fwd, ws.d_enc_layer[layer(l - 1)]);
      } else {
        project_inputs_backward(enc_fwd, w.src_embedding, batch.src, drop.src, ws.src_x, ws.d_src_x, ws.d_table,
                                ws.enc_fwd, g_fwd, g.src_embedding);
      }
    }
  }
  return loss;
}

}  // namespace nlbtc::nn::detail
