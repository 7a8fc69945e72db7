// The trainer: RMSProp on mini-batches, each batch split across worker threads
// (data parallel; every worker owns its workspace and gradient buffer and the
// gradients are summed in worker order, so a seed and thread count give
// bit-identical models).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "model_impl.hpp"
#include "random.hpp"
#include "unknown_words.hpp"

namespace nlbtc::nn {

namespace {

using detail::Mat;

struct EncodedPair {
  std::vector<int> src;
  std::vector<int> tgt;  // without <s> / </s>
};

std::vector<int> encode(const std::vector<std::string>& tokens, const Vocabulary& v) {
  std::vector<int> ids;
  ids.reserve(tokens.size());
  for (const std::string& t : tokens) ids.push_back(v.id(t));
  return ids;
}

struct Worker {
  detail::Workspace<float> workspace;
  detail::Batch<float> batch;
  detail::DropoutMasks<float> dropout;
  detail::FloatBuffer grad;
  std::vector<int> source;  // one example's source after unknown-word dropout
  double loss = 0;
};

// Dropout mask for one batch item's columns; padding columns stay 1 (unused).
void fill_mask(Mat<float>& mask, Eigen::Index rows, Eigen::Index steps, Eigen::Index batch, Eigen::Index b,
               Eigen::Index length, float keep, std::uint64_t key) {
  detail::SplitMix64 rng{key};
  const float scale = 1.0f / keep;
  // 16 random bits per unit: four decisions per draw.
  const std::uint32_t threshold = static_cast<std::uint32_t>(static_cast<double>(keep) * 65536.0);
  std::uint64_t bits = 0;
  int left = 0;
  for (Eigen::Index t = 0; t < steps; ++t) {
    float* col = mask.col(t * batch + b).data();
    if (t >= length) {
      std::fill(col, col + rows, 1.0f);
      continue;
    }
    for (Eigen::Index i = 0; i < rows; ++i) {
      if (left == 0) {
        bits = rng.next();
        left = 4;
      }
      col[i] = static_cast<std::uint32_t>(bits & 0xFFFF) < threshold ? scale : 0.0f;
      bits >>= 16;
      --left;
    }
  }
}

void build_batch(const std::vector<EncodedPair>& data, std::span<const std::size_t> items, float token_weight,
                 double dropout, double embedding_dropout, const detail::UnknownWordDropout& unknown_words,
                 const std::vector<int>& copy_of_source, int embedding, int hidden, std::uint64_t epoch_key,
                 Worker& w) {
  detail::Batch<float>& b = w.batch;
  const Eigen::Index B = static_cast<Eigen::Index>(items.size());
  Eigen::Index tx = 1, ty = 1;
  for (std::size_t i : items) {
    tx = std::max<Eigen::Index>(tx, static_cast<Eigen::Index>(data[i].src.size()));
    ty = std::max<Eigen::Index>(ty, static_cast<Eigen::Index>(data[i].tgt.size()) + 1);
  }
  b.size = B;
  b.src_steps = tx;
  b.tgt_steps = ty;
  b.src.assign(static_cast<std::size_t>(tx * B), Vocabulary::kPad);
  b.tgt_in.assign(static_cast<std::size_t>(ty * B), Vocabulary::kPad);
  b.tgt_out.assign(static_cast<std::size_t>(ty * B), Vocabulary::kPad);
  b.tgt_weight.assign(static_cast<std::size_t>(ty * B), 0.0f);
  b.src_mask.setZero(tx, B);
  // The copy mechanism's targets come from the words as written, so a word
  // dropped to <unk> can still be copied.
  if (!copy_of_source.empty()) b.src_copy.assign(static_cast<std::size_t>(tx * B), -1);
  b.tgt_mask.setZero(ty, B);
  for (Eigen::Index k = 0; k < B; ++k) {
    const std::size_t example = items[static_cast<std::size_t>(k)];
    const EncodedPair& p = data[example];
    // An empty utterance is encoded as a lone </s> so attention has something to attend to.
    const std::vector<int> empty_src = {Vocabulary::kEnd};
    const std::vector<int>* source = p.src.empty() ? &empty_src : &p.src;
    if (unknown_words.active() && !p.src.empty()) {
      w.source.assign(p.src.begin(), p.src.end());
      unknown_words.apply(w.source, detail::mix_key(detail::mix_key(epoch_key, example), 4));
      source = &w.source;
    }
    const std::vector<int>& src = *source;
    for (std::size_t t = 0; t < src.size(); ++t) {
      b.src[t * B + k] = src[t];
      b.src_mask(static_cast<Eigen::Index>(t), k) = 1;
    }
    if (!copy_of_source.empty()) {
      for (std::size_t t = 0; t < p.src.size(); ++t)
        b.src_copy[t * B + k] = copy_of_source[static_cast<std::size_t>(p.src[t])];
    }
    const std::size_t n = p.tgt.size() + 1;
    for (std::size_t t = 0; t < n; ++t) {
      const std::size_t col = t * B + k;
      b.tgt_in[col] = t == 0 ? Vocabulary::kBegin : p.tgt[t - 1];
      b.tgt_out[col] = t < p.tgt.size() ? p.tgt[t] : Vocabulary::kEnd;
      b.tgt_mask(static_cast<Eigen::Index>(t), k) = 1;
      b.tgt_weight[col] = token_weight;
    }
  }
  // Masks only grow (the layers read leftCols), so steady state allocates nothing.
  if (embedding_dropout > 0) {
    detail::reserve(w.dropout.src, embedding, tx * B);
    detail::reserve(w.dropout.tgt, embedding, ty * B);
  }
  if (dropout > 0) detail::reserve(w.dropout.combined, hidden, ty * B);
  for (Eigen::Index k = 0; k < B; ++k) {
    const std::size_t example = items[static_cast<std::size_t>(k)];
    const std::uint64_t key = detail::mix_key(epoch_key, example);
    const EncodedPair& p = data[example];
    const Eigen::Index src_len = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(p.src.size()));
    const Eigen::Index tgt_len = static_cast<Eigen::Index>(p.tgt.size()) + 1;
    if (embedding_dropout > 0) {
      const float keep = static_cast<float>(1.0 - embedding_dropout);
      fill_mask(w.dropout.src, embedding, tx, B, k, src_len, keep, detail::mix_key(key, 1));
      fill_mask(w.dropout.tgt, embedding, ty, B, k, tgt_len, keep, detail::mix_key(key, 2));
    }
    if (dropout > 0)
      fill_mask(w.dropout.combined, hidden, ty, B, k, tgt_len, static_cast<float>(1.0 - dropout),
                detail::mix_key(key, 3));
  }
}

// Runs fn(part, begin, end) on `parts` contiguous slices of [0, n), one thread each.
template <class Fn>
void parallel_ranges(int parts, std::size_t n, const Fn& fn) {
  const std::size_t p = static_cast<std::size_t>(std::max(1, parts));
  std::vector<std::jthread> pool;
  for (std::size_t k = 1; k < p; ++k) pool.emplace_back([&, k] { fn(k, n * k / p, n * (k + 1) / p); });
  fn(0, 0, n / p);
}

void shuffle(std::vector<std::size_t>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[detail::uniform_below(rng, i)]);
}

// An LSTM's forget-gate input bias starts at 1 instead of near 0 (common
// practice since Gers et al. 2000; Jozefowicz et al. 2015 measured it), so the
// memory cell keeps what it holds from the first batches on. Applied after
// every weight is drawn, so the random stream is that of a GRU of the same size.
void start_forget_gates_open(detail::FloatBuffer& params, const detail::Shapes& shapes) {
  auto v = detail::bind_views<float, detail::MatMap<float>>(params.data(), shapes);
  auto open = [](detail::MatMap<float> bx) {  // a view: writes go to params
    const Eigen::Index H = bx.rows() / 4;
    bx.middleRows(H, H).setOnes();  // gate order i, f, g, o
  };
  open(v.enc_fwd[2]);
  if (shapes.bidirectional) open(v.enc_bwd[2]);
  open(v.dec[2]);
  for (int l = 1; l < shapes.layers; ++l) {
    open(detail::recurrent_grads(v.enc_fwd_up, l).bx);
    if (shapes.bidirectional) open(detail::recurrent_grads(v.enc_bwd_up, l).bx);
    open(detail::recurrent_grads(v.dec_up, l).bx);
  }
}

void validate(const TrainOptions& o) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(o.epochs >= 0, "--epochs must be >= 0");
  require(o.batch_size >= 1, "--batch must be >= 1");
  require(o.model.hidden >= 1 && o.model.hidden <= 8192, "--hidden must be in 1..8192");
  require(o.model.embedding >= 1 && o.model.embedding <= 8192, "--embedding must be in 1..8192");
  require(!o.model.bidirectional || o.model.hidden % 2 == 0, "--bidirectional needs an even --hidden");
  require(o.model.layers >= 1 && o.model.layers <= Hyperparameters::kMaxLayers, "--layers must be 1 to 8");
  require(o.dropout >= 0 && o.dropout < 1, "--dropout must be in [0, 1)");
  require(o.embedding_dropout >= 0 && o.embedding_dropout < 1, "--embedding-dropout must be in [0, 1)");
  require(o.learning_rate > 0, "--lr must be > 0");
  require(o.rmsprop_alpha >= 0 && o.rmsprop_alpha < 1, "--rmsprop-alpha must be in [0, 1)");
  require(o.threads >= 1 && o.threads <= 256, "--threads must be in 1..256");
  require(o.min_frequency >= 1, "--min-frequency must be >= 1");
  require(o.init_scale >= 0, "--init-scale must be >= 0");
  require(o.ensemble >= 1 && o.ensemble <= TrainOptions::kMaxEnsemble, "--ensemble must be in 1..16");
  require(o.auto_dev >= 0 && o.auto_dev < 0.5, "--auto-dev must be in [0, 0.5)");
  require(o.unk_rate >= 0 && o.unk_rate < 1, "--unk-rate must be in [0, 1)");
  require(o.unk_max_count >= 1, "--unk-max-count must be >= 1");
  require(o.average_decay >= 0 && o.average_decay < 1, "--average-decay must be in [0, 1)");
  require(o.label_smoothing >= 0 && o.label_smoothing < 1, "--label-smoothing must be in [0, 1)");
  // The copy mixture's loss has no smoothed form here; refusing beats silently ignoring the flag.
  require(o.label_smoothing == 0 || !o.model.copy, "--label-smoothing cannot be combined with --copy");
}

}  // namespace

namespace {

// What one member's training ends with.
struct TrainedNetwork {
  detail::FloatBuffer params;
  double best_dev = -1;  // -1: no dev set
  int best_epoch = 0;
};

// Trains one network from scratch on `originals` (already encoded with the
// shared vocabularies), keeping the best epoch on `dev_set` when it is not
// empty. With `per_epoch` > 0, every epoch adds that many pairs of `pool`,
// drawn afresh.
TrainedNetwork train_network(const std::vector<EncodedPair>& originals, const std::vector<EncodedPair>& pool,
                             std::size_t per_epoch, std::span<const TrainingPair> dev_set, const Vocabulary& source,
                             const Vocabulary& target, const TrainOptions& options,
                             const detail::UnknownWordDropout& unknown_words, int member, int members,
                             std::vector<Worker>& workers, const ProgressFn& progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const detail::Shapes shapes = detail::shapes_of(options.model, source.size(), target.size());
  const std::size_t n_params = detail::parameter_count(shapes);
  std::mt19937_64 rng(options.seed);
  detail::FloatBuffer params(n_params);
  for (float& p : params) p = static_cast<float>((2.0 * detail::uniform01(rng) - 1.0) * options.init_scale);
  if (shapes.cell == Cell::lstm) start_forget_gates_open(params, shapes);
  detail::FloatBuffer grad(n_params), mean_square(n_params, 0.0f);

  const int threads = options.threads;
  for (Worker& w : workers) {
    w.grad.assign(n_params, 0.0f);
    w.batch.label_smoothing = static_cast<float>(options.label_smoothing);
  }
  // Copy only: the target id of every source word (-1: none).
  std::vector<int> copy_of_source;
  if (shapes.copy)
    for (int id = 0; id < source.size(); ++id) copy_of_source.push_back(detail::copy_target(target, source.token(id)));

  // `data` is this epoch's examples: the originals, then the pairs drawn from the pool.
  std::vector<EncodedPair> data = originals;
  data.resize(originals.size() + per_epoch);
  std::vector<std::size_t> pool_order(pool.size());
  std::iota(pool_order.begin(), pool_order.end(), std::size_t{0});

  std::vector<std::size_t> order(data.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const int batches = static_cast<int>((data.size() + options.batch_size - 1) / options.batch_size);
  double learning_rate = options.learning_rate;
  detail::FloatBuffer best_params;
  double best_dev = -1;
  int best_epoch = 0;
  // Polyak averaging: `average` follows the weights after every batch. Debiased
  // as Adam's moments are (a zero start divided by 1 - decay^steps, folded into
  // the step's weight), so the first step overwrites it with the weights and
  // the random initialization never counts (it stands only for no steps at
  // all). Off, training runs exactly as without it.
  const bool averaging = options.average_decay > 0;
  detail::FloatBuffer average = averaging ? params : detail::FloatBuffer{};
  double decay_power = 1;  // decay^steps

  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    const auto epoch_start = clock::now();
    if (per_epoch > 0) {
      // A stream of its own, so the shuffles and dropout draw what they would without a pool.
      std::mt19937_64 draw(detail::mix_key(detail::mix_key(options.seed, 0xA06'3E57ull), static_cast<std::uint64_t>(epoch)));
      for (std::size_t i = 0; i < per_epoch; ++i) {
        std::swap(pool_order[i], pool_order[i + detail::uniform_below(draw, pool_order.size() - i)]);
        data[originals.size() + i] = pool[pool_order[i]];
      }
    }
    shuffle(order, rng);
    if (options.bucket_by_length) {
      // Sort the shuffled examples by target length (ties stay shuffled), cut
      // into batches, and shuffle the batches: similar lengths, little padding.
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return data[a].tgt.size() < data[b].tgt.size(); });
      std::vector<std::size_t> batch_order(static_cast<std::size_t>(batches));
      std::iota(batch_order.begin(), batch_order.end(), std::size_t{0});
      shuffle(batch_order, rng);
      std::vector<std::size_t> bucketed;
      bucketed.reserve(order.size());
      for (std::size_t b : batch_order) {
        const std::size_t lo = b * options.batch_size;
        const std::size_t hi = std::min(order.size(), lo + static_cast<std::size_t>(options.batch_size));
        bucketed.insert(bucketed.end(), order.begin() + static_cast<std::ptrdiff_t>(lo),
                        order.begin() + static_cast<std::ptrdiff_t>(hi));
      }
      order = std::move(bucketed);
    }
    const std::uint64_t epoch_key = detail::mix_key(options.seed, static_cast<std::uint64_t>(epoch));
    double epoch_loss = 0, epoch_tokens = 0;
    for (int bi = 0; bi < batches; ++bi) {
      const std::size_t lo = static_cast<std::size_t>(bi) * options.batch_size;
      const std::size_t hi = std::min(order.size(), lo + static_cast<std::size_t>(options.batch_size));
      const std::size_t count = hi - lo;
      const float token_weight = 1.0f / static_cast<float>(count);
      const std::size_t used = std::min<std::size_t>(static_cast<std::size_t>(threads), count);
      auto work = [&](std::size_t k) {
        Worker& w = workers[k];
        const std::size_t a = lo + count * k / used, b = lo + count * (k + 1) / used;
        std::span<const std::size_t> items(order.data() + a, b - a);
        build_batch(data, items, token_weight, options.dropout, options.embedding_dropout, unknown_words,
                    copy_of_source, shapes.embedding, shapes.hidden, epoch_key, w);
        std::fill(w.grad.begin(), w.grad.end(), 0.0f);
        const auto weights = detail::bind_views<float, detail::ConstMatMap<float>>(params.data(), shapes);
        auto grads = detail::bind_views<float, detail::MatMap<float>>(w.grad.data(), shapes);
        w.loss = detail::forward_backward(weights, shapes, w.batch, w.dropout, w.workspace, grads);
      };
      {
        std::vector<std::jthread> pool;
        for (std::size_t k = 1; k < used; ++k) pool.emplace_back(work, k);
        work(0);
      }
      double batch_loss = 0;
      for (std::size_t k = 0; k < used; ++k) batch_loss += workers[k].loss;
      double tokens = 0;
      for (std::size_t i = lo; i < hi; ++i) tokens += static_cast<double>(data[order[i]].tgt.size() + 1);
      epoch_loss += batch_loss * static_cast<double>(count);
      epoch_tokens += tokens;

      // Sum the workers' gradients, clip by global norm, then RMSProp (as
      // torch.optim.RMSprop): element-wise, so split across the threads too,
      // with the norm's partial sums combined in a fixed order.
      std::vector<double> partial_norm2(static_cast<std::size_t>(threads), 0.0);
      parallel_ranges(threads, n_params, [&](std::size_t part, std::size_t a, std::size_t b) {
        double sum = 0;
        for (std::size_t i = a; i < b; ++i) {
          float g = workers[0].grad[i];
          for (std::size_t k = 1; k < used; ++k) g += workers[k].grad[i];
          grad[i] = g;
          sum += static_cast<double>(g) * g;
        }
        partial_norm2[part] = sum;
      });
      double norm2 = 0;
      for (double v : partial_norm2) norm2 += v;
      const double norm = std::sqrt(norm2);
      const float clip = options.clip_norm > 0 && norm > options.clip_norm
                             ? static_cast<float>(options.clip_norm / norm) : 1.0f;
      const float alpha = static_cast<float>(options.rmsprop_alpha);
      const float eps = static_cast<float>(options.rmsprop_epsilon);
      const float lr = static_cast<float>(learning_rate);
      decay_power *= options.average_decay;
      const float average_weight = static_cast<float>((1.0 - options.average_decay) / (1.0 - decay_power));
      parallel_ranges(threads, n_params, [&](std::size_t, std::size_t a, std::size_t b) {
        for (std::size_t i = a; i < b; ++i) {
          const float g = grad[i] * clip;
          mean_square[i] = alpha * mean_square[i] + (1.0f - alpha) * g * g;
          params[i] -= lr * g / (std::sqrt(mean_square[i]) + eps);
        }
        if (averaging)
          for (std::size_t i = a; i < b; ++i) average[i] += average_weight * (params[i] - average[i]);
      });
      if (progress) {
        TrainingProgress p;
        p.epoch = epoch;
        p.epochs = options.epochs;
        p.batch = bi + 1;
        p.batches = batches;
        p.loss = epoch_loss / std::max(1.0, epoch_tokens);
        const double seconds = std::chrono::duration<double>(clock::now() - epoch_start).count();
        p.tokens_per_second = seconds > 0 ? epoch_tokens / seconds : 0;
        p.elapsed_seconds = std::chrono::duration<double>(clock::now() - start).count();
        p.learning_rate = learning_rate;
        p.member = member;
        p.members = members;
        progress(p);
      }
    }
    learning_rate *= options.learning_rate_decay;

    TrainingProgress p;
    p.epoch = epoch;
    p.epochs = options.epochs;
    p.batch = p.batches = batches;
    p.epoch_done = true;
    p.loss = epoch_loss / std::max(1.0, epoch_tokens);
    const double seconds = std::chrono::duration<double>(clock::now() - epoch_start).count();
    p.tokens_per_second = seconds > 0 ? epoch_tokens / seconds : 0;
    p.learning_rate = learning_rate;
    p.member = member;
    p.members = members;
    const bool evaluate = !dev_set.empty() && (epoch % std::max(1, options.eval_every) == 0 || epoch == options.epochs);
    // The weights that would be kept: the average when averaging.
    const detail::FloatBuffer& kept = averaging ? average : params;
    if (evaluate) {
      const Model snapshot = ModelAccess::make(make_model_impl(options.model, source, target, kept));
      const double score = exact_match(snapshot, dev_set, options.max_output_length);
      p.dev_exact_match = score;
      if (score > best_dev) {
        best_dev = score;
        best_params = kept;
        best_epoch = epoch;
        p.new_best = true;
      }
    }
    p.elapsed_seconds = std::chrono::duration<double>(clock::now() - start).count();
    if (progress) progress(p);
  }

  TrainedNetwork result;
  result.best_dev = best_dev;
  result.best_epoch = best_epoch;
  if (!best_params.empty()) {
    result.params = std::move(best_params);
  } else {
    result.params = averaging ? std::move(average) : std::move(params);
  }
  return result;
}

}  // namespace

std::optional<std::string> refusal(const TrainOptions& options) {
  try {
    validate(options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return std::nullopt;
}

Model train(std::span<const TrainingPair> train_set, std::span<const TrainingPair> dev_set,
            const TrainOptions& options, const ProgressFn& progress) {
  validate(options);
  if (train_set.empty()) throw std::invalid_argument("the training set is empty");

  // One pair of vocabularies for every member (built on the whole training
  // set, automatic dev parts included), so their distributions can be averaged.
  // The pool's pairs follow the training set's, so a pool used whole every
  // epoch trains exactly as the same pairs appended to the training set.
  const std::span<const TrainingPair> pool = options.augmentation.pool;
  std::vector<std::vector<std::string>> src_tokens, tgt_tokens;
  for (std::span<const TrainingPair> pairs : {train_set, pool}) {
    for (const TrainingPair& p : pairs) {
      src_tokens.push_back(tokenize(p.source));
      tgt_tokens.push_back(tokenize(p.target));
    }
  }
  Vocabulary source = Vocabulary::build(src_tokens, options.min_frequency);
  Vocabulary target = Vocabulary::build(tgt_tokens, options.min_frequency);
  const bool drawn = options.augmentation.per_epoch > 0 && options.augmentation.per_epoch < pool.size();
  const std::size_t per_epoch = drawn ? options.augmentation.per_epoch : 0;
  std::vector<EncodedPair> data, drawn_pool;
  for (std::size_t i = 0; i < src_tokens.size(); ++i)
    (drawn && i >= train_set.size() ? drawn_pool : data)
        .push_back({encode(src_tokens[i], source), encode(tgt_tokens[i], target)});
  // A recombination pool makes these ten times the training set: freed before training grows its workspaces.
  src_tokens = {};
  tgt_tokens = {};
  detail::UnknownWordDropout unknown_words;  // off unless asked for: no copy of the sources to count them
  if (options.unk_rate > 0) {
    std::vector<std::vector<int>> encoded_sources;
    for (const EncodedPair& p : data) encoded_sources.push_back(p.src);
    unknown_words = detail::UnknownWordDropout(encoded_sources, source.size(), options.unk_max_count, options.unk_rate);
  }

  // Without a dev set, an automatic one: member k holds out its own k-th
  // slice of one shuffle, so the ensemble as a whole learns from every pair.
  const int members = options.ensemble;
  const std::size_t held_out = dev_set.empty() && options.auto_dev > 0 && data.size() >= 2
                                   ? std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(
                                                                 options.auto_dev * static_cast<double>(data.size()))),
                                                             1, data.size() - 1)
                                   : 0;
  std::vector<std::size_t> shuffled(data.size());
  std::iota(shuffled.begin(), shuffled.end(), std::size_t{0});
  if (held_out > 0) {
    std::mt19937_64 split_rng(detail::mix_key(options.seed, 0x5EED'DE5Eull));
    shuffle(shuffled, split_rng);
  }

  std::vector<TrainedNetwork> trained;
  // One set of workers for every member: their workspaces, grown by the
  // first, are reused by the rest (an ensemble's peak memory stays that of
  // one training plus the finished members' parameters).
  std::vector<Worker> workers(static_cast<std::size_t>(options.threads));
  for (int k = 0; k < members; ++k) {
    TrainOptions member_options = options;
    member_options.seed = options.seed + static_cast<std::uint64_t>(k);
    if (held_out == 0) {
      trained.push_back(train_network(data, drawn_pool, per_epoch, dev_set, source, target, member_options,
                                      unknown_words, k + 1, members, workers, progress));
    } else {
      const std::size_t begin = (static_cast<std::size_t>(k) * held_out) % data.size();
      std::vector<bool> is_dev(data.size(), false);
      for (std::size_t i = 0; i < held_out; ++i) is_dev[shuffled[(begin + i) % data.size()]] = true;
      std::vector<EncodedPair> part;
      std::vector<TrainingPair> dev_part;
      for (std::size_t i = 0; i < data.size(); ++i) {
        if (is_dev[i]) {
          dev_part.push_back(i < train_set.size() ? train_set[i] : pool[i - train_set.size()]);
        } else {
          part.push_back(data[i]);
        }
      }
      trained.push_back(train_network(part, drawn_pool, per_epoch, dev_part, source, target, member_options,
                                      unknown_words, k + 1, members, workers, progress));
    }
  }

  Model::Impl impl = make_model_impl(options.model, source, target, std::move(trained[0].params));
  for (std::size_t k = 1; k < trained.size(); ++k)
    impl.more_members.push_back(make_model_impl(options.model, source, target, std::move(trained[k].params)));
  Model model = ModelAccess::make(std::move(impl));
  std::string meta = "trainer=nlbtc train\n";
  // An epoch's examples: the training set and what it adds from the pool.
  meta += "examples=" + std::to_string(train_set.size() + (drawn ? per_epoch : pool.size())) + "\n";
  if (drawn) meta += "drawn_per_epoch=" + std::to_string(per_epoch) + " of " + std::to_string(pool.size()) + "\n";
  meta += "epochs=" + std::to_string(options.epochs) + "\n";
  meta += "seed=" + std::to_string(options.seed) + "\n";
  meta += "threads=" + std::to_string(options.threads) + "\n";
  meta += "batch=" + std::to_string(options.batch_size) + "\n";
  meta += "dropout=" + std::to_string(options.dropout) + "\n";
  meta += "embedding_dropout=" + std::to_string(options.embedding_dropout) + "\n";
  meta += "bidirectional=" + std::to_string(options.model.bidirectional) + "\n";
  meta += "hidden=" + std::to_string(options.model.hidden) + "\n";
  if (options.model.cell == Cell::lstm) meta += "cell=lstm\n";  // a GRU's metadata stays as it was
  if (options.model.input_feeding) meta += "input_feeding=1\n";
  if (options.model.copy) meta += "copy=1\n";
  if (options.unk_rate > 0)  // without unknown-word dropout the metadata stays as it was
    meta += "unk_rate=" + std::to_string(options.unk_rate) + "\nunk_max_count=" +
            std::to_string(options.unk_max_count) + "\n";
  if (options.average_decay > 0) meta += "average_decay=" + std::to_string(options.average_decay) + "\n";
  if (options.label_smoothing > 0) meta += "label_smoothing=" + std::to_string(options.label_smoothing) + "\n";
  meta += "lr=" + std::to_string(options.learning_rate) + "\n";
  if (members > 1) meta += "ensemble=" + std::to_string(members) + "\n";
  if (held_out > 0) meta += "auto_dev=" + std::to_string(options.auto_dev) + "\n";
  for (std::size_t k = 0; k < trained.size(); ++k) {
    if (trained[k].best_dev < 0) continue;
    const std::string suffix = members > 1 ? "." + std::to_string(k + 1) : "";
    meta += "best_epoch" + suffix + "=" + std::to_string(trained[k].best_epoch) + "\n";
    meta += "dev_exact_match" + suffix + "=" + std::to_string(trained[k].best_dev) + "\n";
  }
  model.set_metadata(std::move(meta));
  return model;
}

}  // namespace nlbtc::nn
