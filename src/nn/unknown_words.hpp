// Source-word dropout to <unk>: during training, an occurrence of a rare
// source word (training count <= K) becomes <unk> with probability P, drawn
// afresh every epoch. Without it every training word is in the vocabulary and
// the <unk> embedding is never trained, yet every unseen word at test time
// maps to it. The vocabulary keeps the rare words, so a word seen in training
// is still used when it appears at test time. Internal header.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "nlbtc/nn.hpp"
#include "random.hpp"

namespace nlbtc::nn::detail {

class UnknownWordDropout {
 public:
  UnknownWordDropout() = default;
  // `sentences`: the encoded training sources (counts come from them);
  // `vocabulary_size`: the source vocabulary's. Special ids are never eligible.
  UnknownWordDropout(std::span<const std::vector<int>> sentences, int vocabulary_size, int max_count, double rate)
      : rate_(rate) {
    if (rate <= 0) return;
    std::vector<int> counts(static_cast<std::size_t>(vocabulary_size), 0);
    for (const std::vector<int>& s : sentences)
      for (int id : s)
        if (id >= 0 && id < vocabulary_size) ++counts[static_cast<std::size_t>(id)];
    eligible_.assign(counts.size(), 0);
    for (std::size_t id = kFirstWord; id < counts.size(); ++id)
      eligible_[id] = counts[id] > 0 && counts[id] <= max_count;
  }

  bool active() const { return rate_ > 0; }
  bool eligible(int id) const {
    return id >= 0 && static_cast<std::size_t>(id) < eligible_.size() && eligible_[static_cast<std::size_t>(id)];
  }

  // Replaces eligible ids of one example's source in place. `key` is that
  // example's in its epoch (seed, epoch, example), so the draws do not depend
  // on batching or threads; one draw per position, eligible or not.
  void apply(std::span<int> source, std::uint64_t key) const {
    if (!active()) return;
    SplitMix64 rng{key};
    for (int& id : source) {
      const double u = static_cast<double>(rng.next() >> 11) * 0x1.0p-53;
      if (u < rate_ && eligible(id)) id = Vocabulary::kUnknown;
    }
  }

 private:
  static constexpr std::size_t kFirstWord = 4;  // after <pad>, <unk>, <s>, </s>
  double rate_ = 0;
  std::vector<std::uint8_t> eligible_;  // by source id
};

}  // namespace nlbtc::nn::detail
