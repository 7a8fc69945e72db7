#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "exact_math.hpp"
#include "nlbtc/lf_tokens.hpp"
#include "model_impl.hpp"

namespace nlbtc::nn {

using detail::Mat;

// Whitespace splitting is the LF's own (lf_tokens); source and target text split the same way.
std::vector<std::string> tokenize(std::string_view text) { return lf::split_lf_tokens(text); }

std::string spaced_parentheses(std::string_view form) {
  std::string spaced;
  const auto token_break = [&] {
    if (!spaced.empty() && spaced.back() != ' ') spaced += ' ';
  };
  for (const char c : form) {
    if (c == '(' || c == ')') {
      token_break();
      spaced += c;
      spaced += ' ';
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      token_break();
    } else {
      spaced += c;
    }
  }
  if (!spaced.empty() && spaced.back() == ' ') spaced.pop_back();
  return spaced;
}

std::string tidied_utterance(std::string_view utterance, bool lowercase) {
  const auto is_edge_punctuation = [](char c) { return std::string_view(".,;:!?\"").find(c) != std::string_view::npos; };
  std::vector<std::string> tokens;
  for (std::string word : tokenize(utterance)) {
    if (lowercase)
      for (char& c : word)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');  // ASCII only: the same on every locale
    std::size_t first = 0, last = word.size();
    while (first < last && is_edge_punctuation(word[first])) tokens.push_back(std::string(1, word[first++]));
    std::size_t trailing = last;
    while (trailing > first && is_edge_punctuation(word[trailing - 1])) --trailing;
    if (trailing > first) tokens.push_back(word.substr(first, trailing - first));
    for (std::size_t i = trailing; i < last; ++i) tokens.push_back(std::string(1, word[i]));
  }
  std::string out;
  for (const std::string& t : tokens) out += (out.empty() ? "" : " ") + t;
  return out;
}

// ---------------------------------------------------------------- Vocabulary

namespace {
const std::vector<std::string> kSpecials = {"<pad>", "<unk>", "<s>", "</s>"};
}

Vocabulary::Vocabulary() : tokens_(kSpecials) {
  for (std::size_t i = 0; i < tokens_.size(); ++i) ids_.emplace(tokens_[i], static_cast<int>(i));
}

Vocabulary Vocabulary::from_tokens(std::vector<std::string> tokens) {
  if (tokens.size() < kSpecials.size() || !std::equal(kSpecials.begin(), kSpecials.end(), tokens.begin()))
    throw std::invalid_argument("vocabulary does not start with <pad> <unk> <s> </s>");
  Vocabulary v;
  v.tokens_.clear();
  v.ids_.clear();
  v.tokens_.reserve(tokens.size());
  for (std::string& t : tokens) {
    if (!v.ids_.emplace(t, static_cast<int>(v.tokens_.size())).second)
      throw std::invalid_argument("duplicate vocabulary token '" + t + "'");
    v.tokens_.push_back(std::move(t));
  }
  return v;
}

Vocabulary Vocabulary::build(std::span<const std::vector<std::string>> sentences, int min_frequency) {
  std::map<std::string, int, std::less<>> counts;
  for (const auto& sentence : sentences)
    for (const std::string& token : sentence) ++counts[token];
  std::vector<std::pair<std::string, int>> ranked;
  for (const auto& [token, count] : counts) {
    if (count >= min_frequency && std::find(kSpecials.begin(), kSpecials.end(), token) == kSpecials.end())
      ranked.emplace_back(token, count);
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<std::string> tokens = kSpecials;
  for (auto& [token, count] : ranked) tokens.push_back(token);
  return from_tokens(std::move(tokens));
}

int Vocabulary::id(std::string_view token) const {
  const auto it = ids_.find(token);
  return it == ids_.end() ? kUnknown : it->second;
}

bool Vocabulary::contains(std::string_view token) const { return ids_.find(token) != ids_.end(); }

const std::string& Vocabulary::token(int id) const {
  if (id < 0 || id >= size()) return tokens_[kUnknown];
  return tokens_[static_cast<std::size_t>(id)];
}

// ---------------------------------------------------------------- Model

namespace {

// wx * inputs + bx for every column of `inputs`. Through the packed kernel,
// not Eigen's GEMM, so that the result is the same on every CPU (exact_math.hpp).
template <class Inputs>
Mat<float> input_projection(const detail::PackedMatrix& wx, const detail::ConstMatMap<float>& bx,
                            const Inputs& inputs) {
  Mat<float> out(wx.rows(), inputs.cols());
  wx.multiply(inputs, static_cast<int>(inputs.cols()), out);
  out.colwise() += bx.col(0);
  return out;
}

}  // namespace

void Model::Impl::prepare_inference() {
  const detail::Shapes s = shapes();
  const auto w = weights();
  enc_fwd_table = input_projection(detail::PackedMatrix(w.enc_fwd[0]), w.enc_fwd[2], w.src_embedding);
  if (s.bidirectional) {
    enc_bwd_table = input_projection(detail::PackedMatrix(w.enc_bwd[0]), w.enc_bwd[2], w.src_embedding);
  } else {
    enc_bwd_table.resize(0, 0);
  }
  dec_table = input_projection(detail::PackedMatrix(w.dec[0]), w.dec[2], w.tgt_embedding);
  enc_fwd_wh = detail::PackedMatrix(w.enc_fwd[1]);
  enc_bwd_wh = s.bidirectional ? detail::PackedMatrix(w.enc_bwd[1]) : detail::PackedMatrix();
  dec_wh = detail::PackedMatrix(w.dec[1]);
  combine_ws = detail::PackedMatrix(w.combine_ws);
  combine_wc = detail::PackedMatrix(w.combine_wc);
  out_w = detail::PackedMatrix(w.out_w);
  dec_feed = s.input_feeding ? detail::PackedMatrix(w.dec_feed) : detail::PackedMatrix();
  if (s.copy) {
    copy_ws = detail::PackedMatrix(w.copy_ws);
    copy_wc = detail::PackedMatrix(w.copy_wc);
    copy_embedding_gate.resize(1, s.tgt_vocab);
    detail::PackedMatrix(w.copy_we).multiply(w.tgt_embedding, s.tgt_vocab, copy_embedding_gate);
  } else {
    copy_ws = copy_wc = detail::PackedMatrix();
    copy_embedding_gate.resize(0, 0);
  }
  enc_fwd_up_wh.clear();
  enc_bwd_up_wh.clear();
  enc_fwd_up_wx.clear();
  enc_bwd_up_wx.clear();
  dec_up_wh.clear();
  dec_up_wx.clear();
  for (int l = 1; l < s.layers; ++l) {
    enc_fwd_up_wh.emplace_back(detail::recurrent_weights(w.enc_fwd_up, l).wh);
    enc_fwd_up_wx.emplace_back(detail::recurrent_weights(w.enc_fwd_up, l).wx);
    if (s.bidirectional) {
      enc_bwd_up_wh.emplace_back(detail::recurrent_weights(w.enc_bwd_up, l).wh);
      enc_bwd_up_wx.emplace_back(detail::recurrent_weights(w.enc_bwd_up, l).wx);
    }
    dec_up_wh.emplace_back(detail::recurrent_weights(w.dec_up, l).wh);
    dec_up_wx.emplace_back(detail::recurrent_weights(w.dec_up, l).wx);
  }
}

Model::Impl make_model_impl(Hyperparameters hyper, Vocabulary source, Vocabulary target, detail::FloatBuffer params) {
  Model::Impl impl;
  impl.hyper = hyper;
  impl.source = std::move(source);
  impl.target = std::move(target);
  impl.params = std::move(params);
  if (impl.params.size() != detail::parameter_count(impl.shapes()))
    throw std::logic_error("parameter count does not match the hyperparameters");
  impl.prepare_inference();
  return impl;
}

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

Model Model::from_bytes(std::string_view bytes, const std::string& name) {
  return Model(std::make_unique<Impl>(deserialize_model(bytes, name)));
}

std::string Model::to_bytes() const { return serialize_model(*impl_); }

const Vocabulary& Model::source_vocabulary() const { return impl_->source; }
const Vocabulary& Model::target_vocabulary() const { return impl_->target; }
const Hyperparameters& Model::hyperparameters() const { return impl_->hyper; }
const std::string& Model::metadata() const { return impl_->metadata; }
void Model::set_metadata(std::string metadata) { impl_->metadata = std::move(metadata); }
std::span<const float> Model::parameters() const { return impl_->params; }
int Model::member_count() const { return impl_->member_count(); }

Model Model::ensemble(std::vector<Model> members) {
  if (members.empty()) throw std::invalid_argument("an ensemble needs at least one model");
  Impl& first = *members.front().impl_;
  std::vector<Impl> others;
  for (std::size_t k = 1; k < members.size(); ++k) {
    Impl& m = *members[k].impl_;
    const Hyperparameters &a = first.hyper, &b = m.hyper;
    if (a.embedding != b.embedding || a.hidden != b.hidden || a.bidirectional != b.bidirectional ||
        a.layers != b.layers || a.cell != b.cell || a.input_feeding != b.input_feeding || a.copy != b.copy)
      throw std::invalid_argument("ensemble member " + std::to_string(k + 1) + " has other hyperparameters");
    if (m.source.tokens() != first.source.tokens() || m.target.tokens() != first.target.tokens())
      throw std::invalid_argument("ensemble member " + std::to_string(k + 1) + " has other vocabularies");
    std::vector<Impl> nested = std::move(m.more_members);
    m.more_members.clear();
    others.push_back(std::move(m));
    for (Impl& n : nested) others.push_back(std::move(n));
  }
  for (Impl& n : others) first.more_members.push_back(std::move(n));
  return std::move(members.front());
}

std::string Model::join(const Hypothesis& hypothesis) const {
  std::string out;
  for (int id : hypothesis.tokens) {
    if (!out.empty()) out += ' ';
    out += impl_->target.token(id);
  }
  return out;
}

std::string Model::translate(std::string_view source, const DecodeOptions& options) const {
  const std::vector<std::string> tokens = tokenize(source);
  const std::vector<Hypothesis> best = decode(tokens, options);
  return best.empty() ? std::string() : join(best.front());
}

// ---------------------------------------------------------------- decoding

namespace {

double normalized_score(double log_prob, std::size_t tokens, double exponent) {
  return exponent == 0 ? log_prob : log_prob / std::pow(static_cast<double>(tokens), exponent);
}

}  // namespace

int DecodeOptions::length_limit(std::size_t source_tokens) const {
  if (max_length > 0) return max_length;
  const std::size_t proportional = std::min<std::size_t>(source_tokens, kMaximumAutomaticLength) * kTokensPerSourceToken;
  return static_cast<int>(std::clamp<std::size_t>(proportional, kMinimumAutomaticLength, kMaximumAutomaticLength));
}

std::shared_ptr<const Constraint> prefix_constraint(ConstraintFn allow) {
  class PrefixConstraint final : public Constraint {
   public:
    struct Prefix final : State {
      std::vector<int> ids;
      std::unique_ptr<State> clone() const override { return std::make_unique<Prefix>(*this); }
    };
    explicit PrefixConstraint(ConstraintFn allow) : allow_(std::move(allow)) {}
    std::unique_ptr<State> start() const override { return std::make_unique<Prefix>(); }
    void allow(const State& state, std::vector<std::uint8_t>& allowed) const override {
      allow_(static_cast<const Prefix&>(state).ids, allowed);
    }
    void advance(State& state, int id) const override { static_cast<Prefix&>(state).ids.push_back(id); }

   private:
    ConstraintFn allow_;
  };
  return std::make_shared<PrefixConstraint>(std::move(allow));
}

namespace {

// In place, elementwise: the same bits on every CPU (exact_math.hpp). Blocks
// of column-major matrices: each column is contiguous.
template <class Block>
void apply_logistic(Block&& block) {
  for (Eigen::Index j = 0; j < block.cols(); ++j) detail::exact::logistic_n(&block(0, j), block.rows());
}
template <class Block>
void apply_tanh(Block&& block) {
  for (Eigen::Index j = 0; j < block.cols(); ++j) detail::exact::tanh_n(&block(0, j), block.rows());
}

// One GRU step for `cols` states given their input projections (looked up
// per token), vectorized over the whole block as in training. State k is
// h.col(parent_of[k]) (identity when parent_of is null): beam hypotheses
// extended from the same parent share its state, and its recurrent product
// is computed once for the `parents` distinct columns of h.
void gru_step(const detail::RecurrentWeights<float>& w, const detail::PackedMatrix& wh, const Mat<float>& xproj_table,
              const int* tokens, int cols, const Mat<float>& h, int parents, const int* parent_of,
              Mat<float>& xproj, Mat<float>& hproj_parents, Mat<float>& hproj, Mat<float>& h_next) {
  const Eigen::Index H = w.hidden();
  auto parent = [&](int k) { return parent_of ? parent_of[k] : k; };
  wh.multiply(h, parents, hproj_parents);
  for (int k = 0; k < cols; ++k) {
    xproj.col(k) = xproj_table.col(tokens[k]);
    hproj.col(k) = hproj_parents.col(parent(k)) + w.bh.col(0);
  }
  auto xp = xproj.leftCols(cols);
  auto hp = hproj.leftCols(cols);
  hp.topRows(2 * H) += xp.topRows(2 * H);
  apply_logistic(hp.topRows(2 * H));  // r, z
  xp.bottomRows(H).array() += hp.topRows(H).array() * hp.bottomRows(H).array();
  apply_tanh(xp.bottomRows(H));
  for (int k = 0; k < cols; ++k) {
    h_next.col(k) = ((1.0f - hp.col(k).segment(H, H).array()) * xp.col(k).tail(H).array() +
                     hp.col(k).segment(H, H).array() * h.col(parent(k)).array())
                        .matrix();
  }
}

// One LSTM step, as gru_step: state k is h.col(parent_of[k]) with memory
// cell c.col(parent_of[k]); writes the new states and cells to h_next, c_next.
void lstm_step(const detail::RecurrentWeights<float>& w, const detail::PackedMatrix& wh, const Mat<float>& xproj_table,
               const int* tokens, int cols, const Mat<float>& h, const Mat<float>& c, int parents, const int* parent_of,
               Mat<float>& hproj_parents, Mat<float>& gates, Mat<float>& h_next, Mat<float>& c_next) {
  const Eigen::Index H = w.hidden();
  auto parent = [&](int k) { return parent_of ? parent_of[k] : k; };
  wh.multiply(h, parents, hproj_parents);
  for (int k = 0; k < cols; ++k) gates.col(k) = xproj_table.col(tokens[k]) + hproj_parents.col(parent(k)) + w.bh.col(0);
  auto g = gates.leftCols(cols);
  apply_logistic(g.topRows(2 * H));  // i, f
  apply_tanh(g.middleRows(2 * H, H));
  apply_logistic(g.bottomRows(H));  // o
  for (int k = 0; k < cols; ++k) {
    c_next.col(k) = (g.col(k).segment(H, H).array() * c.col(parent(k)).array() +
                     g.col(k).head(H).array() * g.col(k).segment(2 * H, H).array())
                        .matrix();
  }
  h_next.leftCols(cols) = c_next.leftCols(cols);
  apply_tanh(h_next.leftCols(cols));
  h_next.leftCols(cols).array() *= g.bottomRows(H).array();
}

// log sum exp of a column of logits, the same bits on every CPU. Leaves
// e^(logit - max) in exp_logits and, when asked, their sum in *sum_out.
double log_sum_exp(const Eigen::Ref<const Eigen::VectorXf>& col, std::vector<float>& exp_logits,
                   double* sum_out = nullptr) {
  const float best = col.maxCoeff();
  const auto V = static_cast<int>(col.size());
  detail::exact::exp_n(col.data(), best, exp_logits.data(), V);
  double sum = 0.0;
  for (int v = 0; v < V; ++v) sum += exp_logits[static_cast<std::size_t>(v)];  // in order, as above
  if (sum_out) *sum_out = sum;
  return best + detail::exact::log(sum);
}

struct Candidate {
  double log_prob;
  int parent;
  int token;
};

// One network's side of beam search: its encoding of the utterance and the
// decoder states of the live hypotheses. An ensemble runs one per member, in
// lockstep, on the same hypotheses.
class MemberDecoder {
 public:
  // copy_ids: the target id each source token copies to (-1: none), with copy.
  MemberDecoder(const Model::Impl& m, const std::vector<int>& src, const std::vector<int>& copy_ids, int K)
      : m_(m), s_(m.shapes()), w_(m.weights()), K_(K), Tx_(static_cast<int>(src.size())), L_(s_.layers),
        lstm_(s_.cell == Cell::lstm), copy_ids_(copy_ids) {
    const Eigen::Index H = s_.hidden, he = s_.encoder_hidden(), G = s_.gates();
    const int Tx = Tx_, L = L_;
    // One encoder direction of one layer: step k reads column ids[k] of its
    // input-projection table (token ids for the first layer, positions above),
    // writes rows [row, row + he) of enc and its final state (and an LSTM's
    // final memory cell) to rows [row, row + he) of layer_h0[l] (layer_c0[l]).
    position_.resize(static_cast<std::size_t>(std::max(Tx, K)));
    std::iota(position_.begin(), position_.end(), 0);
    Mat<float> enc(H, Tx);
    Mat<float> h(he, 1), c(lstm_ ? he : 0, 1), enc_xproj(G * he, 1), enc_hproj(G * he, 1),
        enc_hproj_parent(G * he, 1), step_out(he, 1), cell_out(c.rows(), 1);
    // Each decoder layer starts from its encoder layer's final states.
    std::vector<Mat<float>> layer_h0(static_cast<std::size_t>(L), Mat<float>(H, 1));
    std::vector<Mat<float>> layer_c0(static_cast<std::size_t>(L), Mat<float>(lstm_ ? H : 0, 1));
    auto run_direction = [&](const detail::RecurrentWeights<float>& gw, const detail::PackedMatrix& wh,
                             const Mat<float>& table, const int* ids, bool reverse, Eigen::Index row, int l) {
      h.setZero();
      c.setZero();
      for (int k = 0; k < Tx; ++k) {
        const int t = reverse ? Tx - 1 - k : k;
        if (lstm_) {
          lstm_step(gw, wh, table, &ids[t], 1, h, c, 1, nullptr, enc_hproj_parent, enc_xproj, step_out, cell_out);
          c = cell_out;
        } else {
          gru_step(gw, wh, table, &ids[t], 1, h, 1, nullptr, enc_xproj, enc_hproj_parent, enc_hproj, step_out);
        }
        h = step_out;
        enc.col(t).segment(row, he) = h;
      }
      layer_h0[static_cast<std::size_t>(l)].middleRows(row, he) = h;
      if (lstm_) layer_c0[static_cast<std::size_t>(l)].middleRows(row, he) = c;
    };
    run_direction(detail::recurrent_weights(w_.enc_fwd), m.enc_fwd_wh, m.enc_fwd_table, src.data(), false, 0, 0);
    if (s_.bidirectional)
      run_direction(detail::recurrent_weights(w_.enc_bwd), m.enc_bwd_wh, m.enc_bwd_table, src.data(), true, he, 0);
    // Layers above the first read the whole output of the layer below: its
    // input projection is one product per layer, looked up by position.
    for (int l = 1; l < L; ++l) {
      const auto i = static_cast<std::size_t>(l - 1);
      const Mat<float> below = enc;
      const auto fwd = detail::recurrent_weights(w_.enc_fwd_up, l);
      Mat<float> table = input_projection(m.enc_fwd_up_wx[i], fwd.bx, below);
      run_direction(fwd, m.enc_fwd_up_wh[i], table, position_.data(), false, 0, l);
      if (s_.bidirectional) {
        const auto bwd = detail::recurrent_weights(w_.enc_bwd_up, l);
        table = input_projection(m.enc_bwd_up_wx[i], bwd.bx, below);
        run_direction(bwd, m.enc_bwd_up_wh[i], table, position_.data(), true, he, l);
      }
    }
    // wc * context = (wc * enc) * attention: Tx columns once instead of K per step.
    // Both attention products take a handful of columns per step: packed once
    // per utterance they skip Eigen's per-call GEMM packing.
    Mat<float> wc_enc_product(H, Tx);
    m.combine_wc.multiply(enc, Tx, wc_enc_product);
    wc_enc_ = detail::PackedMatrix(wc_enc_product);
    enc_t_ = detail::PackedMatrix(enc.transpose());
    if (s_.copy) {
      // The gate's context term wc * (enc a) = (wc * enc) a, as for the combination.
      copy_context_gate_.resize(1, Tx);
      m.copy_wc.multiply(enc, Tx, copy_context_gate_);
      gate_.resize(1, K);
      copy_mass_.assign(static_cast<std::size_t>(s_.tgt_vocab), 0.0);
    }

    // state_ holds the distinct parent states of the live hypotheses.
    // cell_ the same for an LSTM's memory cells (empty for a GRU).
    for (Mat<float>* mat : {&state_, &next_, &combined_}) mat->resize(H, K);
    for (Mat<float>* mat : {&cell_, &cell_next_}) mat->resize(lstm_ ? H : 0, K);
    for (Mat<float>* mat : {&xproj_, &hproj_, &hproj_parents_, &upper_xproj_}) mat->resize(G * H, K);
    // Input feeding: each parent's last attentional vector (zero at the start).
    if (s_.input_feeding) {
      fed_.setZero(H, K);
      fed_projection_.resize(G * H, K);
      fed_xproj_.resize(G * H, K);
    }
    scores_.resize(Tx, K);
    logits_.resize(s_.tgt_vocab, K);
    state_.col(0) = layer_h0[0];
    if (lstm_) cell_.col(0) = layer_c0[0];
    // The same for layers 1.. of the decoder; the top one is what attention reads.
    upper_state_.assign(static_cast<std::size_t>(L - 1), Mat<float>(H, K));
    upper_next_.assign(static_cast<std::size_t>(L - 1), Mat<float>(H, K));
    upper_cell_.assign(static_cast<std::size_t>(L - 1), Mat<float>(lstm_ ? H : 0, K));
    upper_cell_next_.assign(static_cast<std::size_t>(L - 1), Mat<float>(lstm_ ? H : 0, K));
    for (int l = 1; l < L; ++l) {
      upper_state_[static_cast<std::size_t>(l - 1)].col(0) = layer_h0[static_cast<std::size_t>(l)];
      if (lstm_) upper_cell_[static_cast<std::size_t>(l - 1)].col(0) = layer_c0[static_cast<std::size_t>(l)];
    }
  }

  // Output logits (columns 0..n-1, read by log_probs) for n hypotheses whose last
  // tokens are last_token[k] and whose states are state column parent_of[k].
  void step(const int* last_token, int n, int parents, const int* parent_of) {
    const int L = L_;
    const int Tx = Tx_;
    const Mat<float>* first_table = &m_.dec_table;
    const int* first_columns = last_token;
    if (s_.input_feeding) {
      // The first layer's input projection: the token's plus wf times the
      // parent's attentional vector, looked up by hypothesis.
      m_.dec_feed.multiply(fed_, parents, fed_projection_);
      for (int k = 0; k < n; ++k)
        fed_xproj_.col(k) = m_.dec_table.col(last_token[k]) + fed_projection_.col(parent_of ? parent_of[k] : k);
      first_table = &fed_xproj_;
      first_columns = position_.data();
    }
    decoder_step(detail::recurrent_weights(w_.dec), m_.dec_wh, *first_table, first_columns, n, state_, cell_, parents,
                 parent_of, next_, cell_next_);
    for (int l = 1; l < L; ++l) {
      const auto i = static_cast<std::size_t>(l - 1);
      const auto upper = detail::recurrent_weights(w_.dec_up, l);
      m_.dec_up_wx[i].multiply(l == 1 ? next_ : upper_next_[i - 1], n, upper_xproj_);
      upper_xproj_.leftCols(n).colwise() += upper.bx.col(0);
      decoder_step(upper, m_.dec_up_wh[i], upper_xproj_, position_.data(), n, upper_state_[i], upper_cell_[i], parents,
                   parent_of, upper_next_[i], upper_cell_next_[i]);
    }
    const Mat<float>& top = L == 1 ? next_ : upper_next_.back();
    // Attention, combination, output distribution for all n hypotheses at once.
    enc_t_.multiply(top, n, scores_);
    for (int k = 0; k < n; ++k) {
      auto col = scores_.col(k);
      detail::exact::exp_n(col.data(), col.maxCoeff(), col.data(), Tx);
      float sum = 0.0f;
      for (Eigen::Index i = 0; i < Tx; ++i) sum += col(i);  // in order: the same sum everywhere
      col /= sum;
    }
    m_.combine_ws.multiply(top, n, combined_);
    wc_enc_.multiply(scores_, n, combined_, true);
    combined_.leftCols(n).colwise() += w_.combine_b.col(0);
    apply_tanh(combined_.leftCols(n));
    m_.out_w.multiply(combined_, n, logits_);
    logits_.leftCols(n).colwise() += w_.out_b.col(0);
    if (s_.copy) {
      // The copy gate of each hypothesis: state, context (through the
      // attention weights) and input-token terms, summed in a fixed order.
      m_.copy_ws.multiply(top, n, gate_);
      for (int k = 0; k < n; ++k) {
        float context_term = 0.0f;
        for (Eigen::Index i = 0; i < Tx; ++i) context_term += copy_context_gate_(0, i) * scores_(i, k);
        gate_(0, k) += context_term;
        gate_(0, k) += m_.copy_embedding_gate(0, last_token[k]);
        gate_(0, k) += w_.copy_b(0, 0);
      }
      apply_logistic(gate_.leftCols(n));
    }
  }

  // Hypothesis k's log-probabilities of every next token (after step()):
  // the softmax's, or with copy the mixture g * softmax + (1 - g) * the
  // attention on the source positions that copy to each token.
  void log_probs(int k, std::vector<float>& exp_logits, std::vector<double>& out) {
    auto col = logits_.col(k);
    const auto V = static_cast<int>(col.size());
    if (!s_.copy) {
      const double log_sum = log_sum_exp(col, exp_logits);
      for (int v = 0; v < V; ++v) out[static_cast<std::size_t>(v)] = col(v) - log_sum;
      return;
    }
    double sum = 0.0;
    const double log_sum = log_sum_exp(col, exp_logits, &sum);
    const double g = gate_(0, k);
    const double log_g = detail::exact::log(g);
    for (int v = 0; v < V; ++v) out[static_cast<std::size_t>(v)] = log_g + (col(v) - log_sum);
    for (int i = 0; i < Tx_; ++i) {
      const int id = copy_ids_[static_cast<std::size_t>(i)];
      if (id >= 0) copy_mass_[static_cast<std::size_t>(id)] += scores_(i, k);
    }
    for (int i = 0; i < Tx_; ++i) {
      const int id = copy_ids_[static_cast<std::size_t>(i)];
      if (id < 0) continue;
      double& mass = copy_mass_[static_cast<std::size_t>(id)];
      if (mass == 0.0) continue;  // this token's mixture is already written (or it has no mass)
      const double generated = static_cast<double>(exp_logits[static_cast<std::size_t>(id)]) / sum;
      out[static_cast<std::size_t>(id)] = detail::exact::log(g * generated + (1.0 - g) * mass);
      mass = 0.0;
    }
  }

  // The state after step() of hypothesis `from` becomes parent state `slot`.
  void keep(int slot, int from) {
    state_.col(slot) = next_.col(from);
    for (std::size_t i = 0; i + 1 < static_cast<std::size_t>(L_); ++i) upper_state_[i].col(slot) = upper_next_[i].col(from);
    if (s_.input_feeding) fed_.col(slot) = combined_.col(from);
    if (!lstm_) return;
    cell_.col(slot) = cell_next_.col(from);
    for (std::size_t i = 0; i + 1 < static_cast<std::size_t>(L_); ++i) upper_cell_[i].col(slot) = upper_cell_next_[i].col(from);
  }

 private:
  // One decoder layer's step for n hypotheses, with the model's cell.
  void decoder_step(const detail::RecurrentWeights<float>& w, const detail::PackedMatrix& wh, const Mat<float>& table,
                    const int* tokens, int n, const Mat<float>& h, const Mat<float>& c, int parents,
                    const int* parent_of, Mat<float>& h_next, Mat<float>& c_next) {
    if (lstm_) {
      lstm_step(w, wh, table, tokens, n, h, c, parents, parent_of, hproj_parents_, xproj_, h_next, c_next);
    } else {
      gru_step(w, wh, table, tokens, n, h, parents, parent_of, xproj_, hproj_parents_, hproj_, h_next);
    }
  }

  const Model::Impl& m_;
  detail::Shapes s_;
  detail::WeightViews<float> w_;
  int K_, Tx_, L_;
  bool lstm_;
  std::vector<int> position_;
  detail::PackedMatrix wc_enc_, enc_t_;
  Mat<float> state_, next_, cell_, cell_next_, xproj_, hproj_, hproj_parents_, scores_, combined_, logits_,
      upper_xproj_;
  std::vector<Mat<float>> upper_state_, upper_next_, upper_cell_, upper_cell_next_;
  Mat<float> fed_, fed_projection_, fed_xproj_;  // input feeding only
  // Copy only.
  const std::vector<int>& copy_ids_;
  Mat<float> copy_context_gate_, gate_;
  std::vector<double> copy_mass_;  // by target id; all zero between calls
};

}  // namespace

std::vector<Hypothesis> Model::decode(std::span<const std::string> source_tokens, const DecodeOptions& options) const {
  if (!(options.length_normalization >= 0 && options.length_normalization <= 1))
    throw std::invalid_argument("length normalization must be in [0, 1]");
  const Impl& m = *impl_;
  const detail::Shapes s = m.shapes();
  const int K = std::max(1, options.beam_size);
  const int V = s.tgt_vocab;

  // Encoder (an empty utterance still gets one </s> so attention has a target).
  std::vector<int> src;
  for (const std::string& t : source_tokens) src.push_back(m.source.id(t));
  if (src.empty()) src.push_back(Vocabulary::kEnd);
  // The copy mechanism copies a word as written onto the target token spelled
  // the same, whether or not the source vocabulary knows it.
  std::vector<int> copy_ids(src.size(), -1);
  if (s.copy) {
    for (std::size_t i = 0; i < source_tokens.size(); ++i)
      copy_ids[i] = detail::copy_target(m.target, source_tokens[i]);
  }
  const int max_length = options.length_limit(source_tokens.size());
  std::vector<MemberDecoder> members;
  members.reserve(static_cast<std::size_t>(m.member_count()));
  members.emplace_back(m, src, copy_ids, K);
  for (const Impl& other : m.more_members) members.emplace_back(other, src, copy_ids, K);
  const double member_weight = 1.0 / static_cast<double>(members.size());

  int parents = 1;
  std::vector<int> parent_of(K, 0), slot_of_parent(K);
  // Token histories of the live hypotheses (the first `live` rows) and of
  // their extensions; swapped every step, so once their capacity has grown no
  // step allocates.
  std::vector<std::vector<int>> alive(K), extended(K);
  // The constraint's state of each live hypothesis and of each extension.
  using ConstraintState = std::unique_ptr<Constraint::State>;
  std::vector<ConstraintState> alive_constraint(K), extended_constraint(K);
  if (options.constraint) alive_constraint[0] = options.constraint->start();
  std::vector<double> alive_log_prob(K, 0.0), extended_log_prob(K);
  int live = 1;
  std::vector<double> finished_scores;
  std::vector<int> last_token(K, Vocabulary::kBegin);
  std::vector<Hypothesis> finished;
  std::vector<std::uint8_t> allowed(static_cast<std::size_t>(V));
  std::vector<float> exp_logits(static_cast<std::size_t>(V));
  std::vector<double> averaged(static_cast<std::size_t>(V)), member_log_probs(static_cast<std::size_t>(V));
  std::vector<Candidate> candidates;
  candidates.reserve(static_cast<std::size_t>(K) * V);

  for (int step = 0; step < max_length + 1 && live > 0; ++step) {
    const int n = live;
    for (MemberDecoder& member : members) member.step(last_token.data(), n, parents, parent_of.data());

    candidates.clear();
    const bool last_step = step == max_length;
    for (int k = 0; k < n; ++k) {
      // One member: its log-probabilities as they are. Several: their mean
      // (a product of the members' distributions, renormalised by search).
      auto log_prob_of = [&](int v) { return averaged[static_cast<std::size_t>(v)]; };
      // With copy these are each member's mixed distribution: the constraint
      // below masks, and search scores, the mixture.
      if (members.size() == 1) {
        members[0].log_probs(k, exp_logits, averaged);
      } else {
        std::fill(averaged.begin(), averaged.end(), 0.0);
        for (MemberDecoder& member : members) {
          member.log_probs(k, exp_logits, member_log_probs);
          for (int v = 0; v < V; ++v)
            averaged[static_cast<std::size_t>(v)] += member_log_probs[static_cast<std::size_t>(v)] * member_weight;
        }
      }
      if (options.constraint) {
        std::fill(allowed.begin(), allowed.end(), std::uint8_t{0});
        options.constraint->allow(*alive_constraint[static_cast<std::size_t>(k)], allowed);
      } else {
        std::fill(allowed.begin(), allowed.end(), std::uint8_t{1});
      }
      allowed[Vocabulary::kPad] = allowed[Vocabulary::kBegin] = 0;
      for (int v = 0; v < V; ++v) {
        if (!allowed[static_cast<std::size_t>(v)]) continue;
        if (last_step && v != Vocabulary::kEnd) continue;  // only completion fits in max_length
        candidates.push_back({alive_log_prob[static_cast<std::size_t>(k)] + log_prob_of(v), k, v});
      }
    }
    // Best candidates first; ties broken by position so results are deterministic.
    const std::size_t keep = std::min(candidates.size(), static_cast<std::size_t>(2 * K));
    std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(keep), candidates.end(),
                      [](const Candidate& a, const Candidate& b) {
                        if (a.log_prob != b.log_prob) return a.log_prob > b.log_prob;
                        if (a.parent != b.parent) return a.parent < b.parent;
                        return a.token < b.token;
                      });
    int extended_count = 0;
    std::fill(slot_of_parent.begin(), slot_of_parent.end(), -1);
    parents = 0;
    for (std::size_t c = 0; c < keep && extended_count < K; ++c) {
      const Candidate& cand = candidates[c];
      const std::vector<int>& prefix = alive[static_cast<std::size_t>(cand.parent)];
      if (cand.token == Vocabulary::kEnd) {
        Hypothesis h;
        h.tokens = prefix;
        h.log_prob = cand.log_prob;
        h.score = normalized_score(cand.log_prob, prefix.size() + 1, options.length_normalization);
        h.complete = true;
        finished.push_back(std::move(h));
        continue;
      }
      const int slot = extended_count++;
      std::vector<int>& row = extended[static_cast<std::size_t>(slot)];
      row.assign(prefix.begin(), prefix.end());
      row.push_back(cand.token);
      if (options.constraint) {
        ConstraintState& state = extended_constraint[static_cast<std::size_t>(slot)];
        state = alive_constraint[static_cast<std::size_t>(cand.parent)]->clone();
        options.constraint->advance(*state, cand.token);
      }
      extended_log_prob[static_cast<std::size_t>(slot)] = cand.log_prob;
      int& parent_slot = slot_of_parent[static_cast<std::size_t>(cand.parent)];
      if (parent_slot < 0) {
        parent_slot = parents++;
        for (MemberDecoder& member : members) member.keep(parent_slot, cand.parent);
      }
      parent_of[static_cast<std::size_t>(slot)] = parent_slot;
      last_token[static_cast<std::size_t>(slot)] = cand.token;
    }
    if (last_step) break;
    std::swap(alive, extended);
    std::swap(alive_constraint, extended_constraint);
    std::swap(alive_log_prob, extended_log_prob);
    live = extended_count;
    // Stop once K hypotheses are complete and no live one scores (so far)
    // better than the K-th of them: a short wrong completion must not end the
    // search while a better long one is alive. Exact when ranking by
    // probability (length_normalization 0): a log-probability only falls as a
    // hypothesis grows; a heuristic when ranking by a per-token mean.
    if (K == 1 && !finished.empty()) break;  // greedy: the first completion is the answer
    if (static_cast<int>(finished.size()) >= K) {
      finished_scores.clear();
      for (const Hypothesis& h : finished) finished_scores.push_back(h.score);
      std::nth_element(finished_scores.begin(), finished_scores.begin() + (K - 1), finished_scores.end(),
                       std::greater<>());
      const double kth = finished_scores[static_cast<std::size_t>(K - 1)];
      bool promising = false;
      for (std::size_t k = 0; k < static_cast<std::size_t>(live); ++k)
        promising = promising ||
                    normalized_score(alive_log_prob[k], alive[k].size() + 1, options.length_normalization) > kth;
      if (!promising) break;
    }
  }
  if (finished.empty()) {
    // Nothing completed within max_length: return the cut-off hypotheses.
    for (std::size_t k = 0; k < static_cast<std::size_t>(live); ++k) {
      Hypothesis h;
      h.tokens = alive[k];
      h.log_prob = alive_log_prob[k];
      h.score = normalized_score(alive_log_prob[k], std::max<std::size_t>(1, alive[k].size()),
                                 options.length_normalization);
      finished.push_back(std::move(h));
    }
  }
  std::stable_sort(finished.begin(), finished.end(),
                   [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  finished.resize(std::min(finished.size(), static_cast<std::size_t>(std::max(1, options.n_best))));
  return finished;
}

double exact_match(const Model& model, std::span<const TrainingPair> pairs, int max_length) {
  if (pairs.empty()) return 0.0;
  DecodeOptions options;
  options.max_length = max_length;
  std::size_t hits = 0;
  for (const TrainingPair& pair : pairs) {
    const std::vector<std::string> gold = tokenize(pair.target);
    std::string gold_text;
    for (const std::string& t : gold) gold_text += (gold_text.empty() ? "" : " ") + t;
    if (model.translate(pair.source, options) == gold_text) ++hits;
  }
  return static_cast<double>(hits) / static_cast<double>(pairs.size());
}

}  // namespace nlbtc::nn
