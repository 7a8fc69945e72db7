// The shipped model's score on the seed test set. Decoding is deterministic,
// so the counts are exact: a change to the model file or to the decoder that
// moves them must update them here (and the figures in README).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "nlbtc/dataset.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/nn.hpp"
#include "nlbtc/text.hpp"

namespace nlbtc {
namespace {

// Measured with model/robot.nlbtc as trained by scripts/train-model.sh.
constexpr int kTestExamples = 250;
constexpr int kExactPublishedBeam5 = 201;  // 80.4% against the published gold
constexpr int kExactAuditedBeam5 = 245;    // 98.0% against the audited labels
constexpr int kExactAuditedGreedy = 245;

int exact_matches(const nn::Model& model, const Corpus& corpus, int beam) {
  nn::DecodeOptions options;
  options.beam_size = beam;
  // A model trained with --normalize-text reads normalised utterances, as eval gives it.
  const bool normalize = model.metadata().find("normalize_text=1") != std::string::npos;
  int hits = 0;
  for (const Example& e : corpus.examples) {
    std::string gold;
    for (const std::string& t : nn::tokenize(e.logical_form)) gold += (gold.empty() ? "" : " ") + t;
    const std::string utterance = normalize ? text::normalize_anonymized(e.utterance) : e.utterance;
    hits += model.translate(utterance, options) == gold;
  }
  return hits;
}

TEST(ShippedModel, ExactMatchOnTheSeedTestSet) {
  const std::string model_path = std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc";
  const std::string test_path = std::string(NLBTC_SOURCE_DIR) + "/data/seed/test_data.txt";
  const std::string corrections_path = std::string(NLBTC_SOURCE_DIR) + "/data/corrections/test.tsv";
  // All three are in the repository: a missing one throws (the test fails), it does not skip.

  const nn::Model model = nn::Model::load(model_path);
  const SourceFile test_source(test_path, read_file(test_path));
  DiagnosticList diagnostics;
  Corpus published = read_corpus(test_source, diagnostics);
  ASSERT_EQ(static_cast<int>(published.examples.size()), kTestExamples);
  EXPECT_EQ(exact_matches(model, published, 5), kExactPublishedBeam5);

  Corpus audited = read_corpus(test_source, diagnostics);
  const SourceFile corrections_source(corrections_path, read_file(corrections_path));
  const std::vector<Correction> corrections = read_corrections(corrections_source, diagnostics);
  apply_corrections(audited, corrections, corrections_source, diagnostics);
  EXPECT_EQ(diagnostics.error_count(), 0u) << render_all(diagnostics, corrections_source);
  ASSERT_EQ(static_cast<int>(audited.examples.size()), kTestExamples);
  EXPECT_EQ(exact_matches(model, audited, 5), kExactAuditedBeam5);
  EXPECT_EQ(exact_matches(model, audited, 1), kExactAuditedGreedy);
}

// The shipped GRU model is written back byte for byte: the writer's format for
// one-layer GRU models (flags word included) is the one the file was made with.
TEST(ShippedModel, IsWrittenBackByteForByte) {
  const std::string model_path = std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc";
  const std::string bytes = read_file(model_path);
  const nn::Model model = nn::Model::from_bytes(bytes, model_path);
  EXPECT_EQ(model.hyperparameters().cell, nn::Cell::gru);
  EXPECT_TRUE(model.to_bytes() == bytes);  // not EXPECT_EQ: a 2 MB diff is no help
}

// Every product kernel this CPU runs (NLBTC_NN_KERNEL picks one) decodes the
// shipped model to the same hypotheses with the same log-probabilities, to the
// bit; and so does every architecture: the fingerprint is the x86-64 result
// (CI checks it under qemu-aarch64 and on an emulated CPU without AVX2).
TEST(ShippedModel, EveryKernelAndArchitectureDecodesTheSameBits) {
  const std::string test_path = std::string(NLBTC_SOURCE_DIR) + "/data/seed/test_data.txt";
  const SourceFile test_source(test_path, read_file(test_path));
  DiagnosticList diagnostics;
  const Corpus corpus = read_corpus(test_source, diagnostics);
  ASSERT_GE(corpus.examples.size(), 20u);
  auto decode_all = [&](const char* kernel) {
    ::setenv("NLBTC_NN_KERNEL", kernel, 1);
    const nn::Model model = nn::Model::load(std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc");
    ::unsetenv("NLBTC_NN_KERNEL");
    std::uint64_t h = 1469598103934665603ULL;  // FNV-1a over tokens and log-probability bits
    auto mix = [&h](std::uint64_t v) {
      h ^= v;
      h *= 1099511628211ULL;
    };
    nn::DecodeOptions options;
    options.beam_size = 5;
    options.n_best = 5;
    for (std::size_t i = 0; i < 20; ++i) {
      for (const nn::Hypothesis& hypothesis : model.decode(nn::tokenize(corpus.examples[i].utterance), options)) {
        for (int token : hypothesis.tokens) mix(static_cast<std::uint64_t>(token));
        mix(std::bit_cast<std::uint64_t>(hypothesis.log_prob));
      }
    }
    return h;
  };
  const std::uint64_t portable = decode_all("portable");
  EXPECT_EQ(decode_all("avx2"), portable);    // where the CPU lacks a kernel, the best one it has
  EXPECT_EQ(decode_all("avx512"), portable);
  // model/robot.nlbtc as retrained on the final issue-10 text stage, ranked by probability (length normalization 0)
  EXPECT_EQ(portable, 0xbdf7cb56e6ba230bULL);
}

}  // namespace
}  // namespace nlbtc
