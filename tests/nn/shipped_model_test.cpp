// The shipped model's score on the seed test set. Decoding is deterministic,
// so the counts are exact: a change to the model file or to the decoder that
// moves them must update them here (and the figures in README).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "nlbtc/dataset.hpp"
#include "nlbtc/io.hpp"
#include "nlbtc/nn.hpp"
#include "nlbtc/text.hpp"

namespace nlbtc {
namespace {

// Measured with model/robot.nlbtc as trained by scripts/train-model.sh.
constexpr int kTestExamples = 250;
constexpr int kExactPublishedBeam5 = 200;  // 80.0% against the published gold
constexpr int kExactAuditedBeam5 = 246;    // 98.4% against the audited labels
constexpr int kExactAuditedGreedy = 246;

std::string first_existing(std::initializer_list<std::string> paths) {
  for (const std::string& p : paths)
    if (std::filesystem::exists(p)) return p;
  return {};
}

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
  const std::string test_path = first_existing({std::string(NLBTC_SOURCE_DIR) + "/data/seed/test_data.txt",
                                                std::string(NLBTC_SOURCE_DIR) + "/../shared/data/seed/test_data.txt"});
  const std::string corrections_path = std::string(NLBTC_SOURCE_DIR) + "/data/corrections/test.tsv";
  if (test_path.empty() || !std::filesystem::exists(model_path) || !std::filesystem::exists(corrections_path))
    GTEST_SKIP() << "needs model/robot.nlbtc, the seed test set and data/corrections/test.tsv";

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

}  // namespace
}  // namespace nlbtc
