// Training, decoding and the model file, on tiny corpora (no full training).
#include <gtest/gtest.h>

#include <memory>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "model_impl.hpp"
#include "nlbtc/nn.hpp"
#include "unknown_words.hpp"

namespace nlbtc::nn {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

const std::vector<TrainingPair> kTiny = {
    {"move s0 in the x direction", "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )"},
    {"move s0 in the y direction", "( seq ( move ( y lambda ( $0 ( s0 ) ) ) ) )"},
    {"say s0", "( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) )"},
    {"say s0 then roll s1 degrees",
     "( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( move ( roll lambda ( $1 ( s1 ) ) ) ) )"},
    {"find the s0", "( seq ( find ( val lambda ( $0 ( s0 ) ) ) ) )"},
    {"do the gate task", "( seq ( gate ) )"},
    {"go to the goal then say s0", "( seq ( goal ) ( say ( words lambda ( $0 ( s0 ) ) ) ) )"},
    {"flatten s0", "( seq ( flatten ( num lambda ( $0 ( s0 ) ) ) ) )"},
    {"clean the s0", "( seq ( clean ( obj lambda ( $0 ( s0 ) ) ) ) )"},
    {"pitch s0 units then do the gate task", "( seq ( move ( pitch lambda ( $0 ( s0 ) ) ) ) ( gate ) )"},
};

TrainOptions tiny_options() {
  TrainOptions o;
  o.model.embedding = 24;
  o.model.hidden = 32;
  o.epochs = 150;
  o.batch_size = 2;
  o.dropout = 0;
  o.learning_rate = 0.01;
  o.seed = 7;
  o.threads = 2;
  return o;
}

// The tiny corpus trained with the tiny options changed by `change` (one variant's model, made once per test
// program by the caller's static).
Model train_tiny(void (*change)(TrainOptions&)) {
  TrainOptions o = tiny_options();
  change(o);
  return train(kTiny, {}, o);
}

// One model shared by the tests that only need "some trained model".
const Model& tiny_model() {
  static const Model model = train(kTiny, {}, tiny_options());
  return model;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("nlbtc_nn_test_" + name)).string();
}

std::string message_of_loading(std::string_view bytes) {
  try {
    Model::from_bytes(bytes, "model/robot.nlbtc");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(Tokenize, SplitsOnWhitespaceRuns) {
  EXPECT_EQ(tokenize("  ( seq\t( gate )  )\n"), (std::vector<std::string>{"(", "seq", "(", "gate", ")", ")"}));
  EXPECT_TRUE(tokenize(" \t ").empty());
}

TEST(Tokenize, SpacedParenthesesAreTokensOfTheirOwn) {
  EXPECT_EQ(spaced_parentheses("(find (λ$1:e (is_a $1 o0) (at $1 l0)))"),
            "( find ( λ$1:e ( is_a $1 o0 ) ( at $1 l0 ) ) )");
  EXPECT_EQ(spaced_parentheses("  ( seq\t( gate )  )\n"), "( seq ( gate ) )");
  EXPECT_EQ(spaced_parentheses("answer(x)"), "answer ( x )");
  EXPECT_EQ(spaced_parentheses(" \t "), "");
}

TEST(Tokenize, TidiedUtterancesSplitOffEdgePunctuation) {
  EXPECT_EQ(tidied_utterance("Go to the galley, then say \"done\".", true), "go to the galley , then say \" done \" .");
  EXPECT_EQ(tidied_utterance("Go to the Galley!", false), "Go to the Galley !");
  // Inside a word it stays: numbers, abbreviations, possessives; a word of punctuation alone is its tokens.
  EXPECT_EQ(tidied_utterance("dive 2.5 m, e.g. the robot's ... way?!", true),
            "dive 2.5 m , e.g . the robot's . . . way ? !");
  EXPECT_EQ(tidied_utterance("  already\ttidy  ", true), "already tidy");
  EXPECT_EQ(tidied_utterance("ÉCOLE", true), "École");  // ASCII letters only, whatever the locale
}

TEST(Vocabulary, SpecialsFirstThenByFrequency) {
  const std::vector<std::vector<std::string>> sentences = {{"b", "a", "a"}, {"c", "a", "b"}, {"d"}};
  const Vocabulary v = Vocabulary::build(sentences, 1);
  EXPECT_EQ(v.tokens(), (std::vector<std::string>{"<pad>", "<unk>", "<s>", "</s>", "a", "b", "c", "d"}));
  EXPECT_EQ(v.id("a"), 4);
  EXPECT_EQ(v.id("zebra"), Vocabulary::kUnknown);
  EXPECT_FALSE(v.contains("zebra"));
  const Vocabulary frequent = Vocabulary::build(sentences, 2);
  EXPECT_EQ(frequent.size(), 6);
  EXPECT_THROW(Vocabulary::from_tokens({"a", "b"}), std::invalid_argument);
}

TEST(Training, TinyCorpusIsLearnedPerfectly) {
  const Model& model = tiny_model();
  EXPECT_TRUE(model.hyperparameters().bidirectional);
  EXPECT_DOUBLE_EQ(exact_match(model, kTiny), 1.0);
  // Beam search agrees on a corpus it knows by heart.
  DecodeOptions beam;
  beam.beam_size = 5;
  for (const TrainingPair& p : kTiny) EXPECT_EQ(model.translate(p.source, beam), p.target) << p.source;
}

// Eigen's vectorized loops peel to an aligned address, so over a buffer at
// another alignment they sum in another order: results must not depend on
// where the allocator happens to put the parameters. Trainings in one process
// see different heaps; live padding blocks move them around further. Small
// models take Eigen's coefficient-wise product paths, where it showed.
TEST(Training, WeightsDoNotDependOnWhereTheHeapPutsThem) {
  for (bool bidirectional : {false, true}) {
    TrainOptions o = tiny_options();
    o.model.embedding = 8;
    o.model.hidden = 8;
    o.model.bidirectional = bidirectional;
    o.epochs = 2;
    o.threads = 1;
    const Model reference = train(kTiny, {}, o);
    for (std::size_t padding : {0u, 8u, 24u, 40u, 1000u, 4104u}) {
      std::vector<std::unique_ptr<char[]>> blocks;
      for (int i = 0; i < 64 && padding > 0; ++i) blocks.push_back(std::make_unique<char[]>(padding));
      const Model again = train(kTiny, {}, o);
      EXPECT_TRUE(std::equal(reference.parameters().begin(), reference.parameters().end(),
                             again.parameters().begin(), again.parameters().end()))
          << (bidirectional ? "bidirectional" : "unidirectional") << ", padding " << padding;
    }
  }
}

TEST(Training, SameSeedSameThreadsGivesIdenticalWeights) {
  TrainOptions o = tiny_options();
  o.epochs = 3;
  o.dropout = 0.5;
  const Model a = train(kTiny, {}, o);
  const Model b = train(kTiny, {}, o);
  ASSERT_EQ(a.parameters().size(), b.parameters().size());
  EXPECT_TRUE(std::equal(a.parameters().begin(), a.parameters().end(), b.parameters().begin()));
  o.seed = 8;
  const Model c = train(kTiny, {}, o);
  EXPECT_FALSE(std::equal(a.parameters().begin(), a.parameters().end(), c.parameters().begin()));
}

TEST(Training, UnidirectionalEncoderTrains) {
  TrainOptions o = tiny_options();
  o.model.bidirectional = false;
  o.epochs = kSanitized ? 5 : 150;
  const Model model = train(kTiny, {}, o);
  EXPECT_FALSE(model.hyperparameters().bidirectional);
  if (!kSanitized) {
    EXPECT_DOUBLE_EQ(exact_match(model, kTiny), 1.0);
  }
}

TEST(Training, DevSetKeepsTheBestEpoch) {
  TrainOptions o = tiny_options();
  o.epochs = 6;
  std::vector<int> evaluated;
  const Model model = train(kTiny, kTiny, o, [&](const TrainingProgress& p) {
    if (p.epoch_done && p.dev_exact_match) evaluated.push_back(p.epoch);
  });
  EXPECT_EQ(evaluated, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_NE(model.metadata().find("best_epoch="), std::string::npos);
}

TEST(Training, RejectsBadOptions) {
  TrainOptions o = tiny_options();
  o.model.bidirectional = true;
  o.model.hidden = 31;
  EXPECT_THROW(train(kTiny, {}, o), std::invalid_argument);
  EXPECT_THROW(train({}, {}, tiny_options()), std::invalid_argument);
}

// The decoder's incremental path and the trainer's batched path compute the
// same function: the log-probability of a gold sequence forced through beam
// search equals minus the training loss of that pair.
// Decoding (inference code) and the training loss (training code) compute
// the same network: the forced decode's log-probability is minus the loss.
// The pair's target (ids in `gold`) forced through beam search: its
// log-probability is the sum of its tokens' (and </s>'s).
std::vector<Hypothesis> forced_decode(const Model& model, const TrainingPair& pair, std::vector<int>& gold) {
  gold.clear();
  for (const std::string& t : tokenize(pair.target)) gold.push_back(model.target_vocabulary().id(t));
  DecodeOptions forced;
  forced.constraint = prefix_constraint([&](std::span<const int> prefix, std::vector<std::uint8_t>& allowed) {
    allowed[prefix.size() < gold.size() ? gold[prefix.size()] : Vocabulary::kEnd] = 1;
  });
  return model.decode(tokenize(pair.source), forced);
}

void expect_forced_decoding_matches_training_loss(const Model& model) {
  const TrainingPair& pair = kTiny[3];
  std::vector<int> gold;
  const std::vector<Hypothesis> best = forced_decode(model, pair, gold);
  ASSERT_EQ(best.size(), 1u);
  EXPECT_EQ(best[0].tokens, gold);

  const Model::Impl impl = deserialize_model(model.to_bytes(), "copy");
  detail::Batch<float> b;
  b.size = 1;
  for (const std::string& t : tokenize(pair.source)) b.src.push_back(impl.source.id(t));
  b.src_steps = static_cast<Eigen::Index>(b.src.size());
  b.tgt_steps = static_cast<Eigen::Index>(gold.size()) + 1;
  b.src_mask = detail::Mat<float>::Ones(b.src_steps, 1);
  b.tgt_mask = detail::Mat<float>::Ones(b.tgt_steps, 1);
  b.tgt_in.push_back(Vocabulary::kBegin);
  b.tgt_in.insert(b.tgt_in.end(), gold.begin(), gold.end());
  b.tgt_out = gold;
  b.tgt_out.push_back(Vocabulary::kEnd);
  b.tgt_weight.assign(gold.size() + 1, 1.0f);
  if (impl.hyper.copy)
    for (const std::string& t : tokenize(pair.source)) b.src_copy.push_back(detail::copy_target(impl.target, t));
  std::vector<float> grad(impl.params.size());
  auto g = detail::bind_views<float, detail::MatMap<float>>(grad.data(), impl.shapes());
  detail::Workspace<float> ws;
  const float loss = detail::forward_backward(impl.weights(), impl.shapes(), b, {}, ws, g);
  EXPECT_NEAR(best[0].log_prob, -loss, 1e-4 * std::max(1.0f, loss));
  EXPECT_EQ(best[0].score, best[0].log_prob);  // ranked by probability itself by default
}

TEST(Decoding, ForcedDecodingMatchesTrainingLoss) { expect_forced_decoding_matches_training_loss(tiny_model()); }

const Model& two_layer_model() {
  static const Model model = train_tiny([](TrainOptions& o) { o.model.layers = 2; });
  return model;
}

void expect_tiny_corpus_learned_greedy_and_beam(const Model& model) {
  DecodeOptions beam;
  beam.beam_size = 5;
  for (const TrainingPair& p : kTiny) {
    EXPECT_EQ(model.translate(p.source), p.target) << p.source;
    EXPECT_EQ(model.translate(p.source, beam), p.target) << p.source;
  }
}

TEST(Layers, TwoLayerModelLearnsTheTinyCorpus) {
  const Model& model = two_layer_model();
  EXPECT_EQ(model.hyperparameters().layers, 2);
  expect_tiny_corpus_learned_greedy_and_beam(model);
}

TEST(Layers, ForcedDecodingMatchesTrainingLoss) {
  expect_forced_decoding_matches_training_loss(two_layer_model());
  TrainOptions o = tiny_options();
  o.model.layers = 3;
  o.model.bidirectional = false;
  o.epochs = 5;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
}

TEST(Layers, SaveLoadKeepsTheLayersAndThePredictions) {
  const Model& model = two_layer_model();
  const Model loaded = Model::from_bytes(model.to_bytes(), "two-layer");
  EXPECT_EQ(loaded.hyperparameters().layers, 2);
  EXPECT_TRUE(std::equal(model.parameters().begin(), model.parameters().end(), loaded.parameters().begin(),
                         loaded.parameters().end()));
  DecodeOptions beam;
  beam.beam_size = 5;
  beam.n_best = 5;
  for (const TrainingPair& p : kTiny) {
    const auto a = model.decode(tokenize(p.source), beam), b = loaded.decode(tokenize(p.source), beam);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].tokens, b[i].tokens);
      EXPECT_EQ(a[i].log_prob, b[i].log_prob);
    }
  }
}

TEST(Decoding, NeverExceedsMaxLength) {
  TrainOptions o = tiny_options();
  o.epochs = 0;  // an untrained model babbles: the length limit must stop it
  const Model model = train(kTiny, {}, o);
  for (int beam : {1, 5}) {
    for (int max_length : {1, 7, 30}) {
      DecodeOptions d;
      d.beam_size = beam;
      d.n_best = beam;
      d.max_length = max_length;
      const std::vector<Hypothesis> n_best = model.decode(tokenize("move s0 in the x direction"), d);
      ASSERT_FALSE(n_best.empty());
      for (const Hypothesis& h : n_best) EXPECT_LE(static_cast<int>(h.tokens.size()), max_length);
    }
  }
  // A constraint that never allows </s>: decoding still stops, with cut-off hypotheses.
  DecodeOptions endless;
  endless.beam_size = 3;
  endless.max_length = 12;
  endless.constraint =
      prefix_constraint([](std::span<const int>, std::vector<std::uint8_t>& allowed) { allowed[5] = 1; });
  const std::vector<Hypothesis> cut = model.decode(tokenize("say s0"), endless);
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_FALSE(cut[0].complete);
  EXPECT_EQ(cut[0].tokens, std::vector<int>(12, 5));
}

// max_length 0: 10 output tokens per source token, at least 100 and at most
// 1000, so a command longer than any seen in training is not cut off by a
// fixed cap, and a pathological input is still bounded.
TEST(Decoding, AutomaticLengthLimitGrowsWithTheSource) {
  EXPECT_EQ(DecodeOptions{}.length_limit(0), 100);
  EXPECT_EQ(DecodeOptions{}.length_limit(10), 100);
  EXPECT_EQ(DecodeOptions{}.length_limit(23), 230);
  EXPECT_EQ(DecodeOptions{}.length_limit(100), 1000);
  EXPECT_EQ(DecodeOptions{}.length_limit(100000), 1000);
  DecodeOptions fixed;
  fixed.max_length = 40;
  EXPECT_EQ(fixed.length_limit(23), 40);

  TrainOptions o = tiny_options();
  o.epochs = 0;
  const Model model = train(kTiny, {}, o);
  DecodeOptions endless;
  endless.beam_size = 2;
  endless.constraint =
      prefix_constraint([](std::span<const int>, std::vector<std::uint8_t>& allowed) { allowed[5] = 1; });
  std::string source = "say";
  for (int i = 1; i < 23; ++i) source += " s0";  // 23 tokens
  const std::vector<Hypothesis> cut = model.decode(tokenize(source), endless);
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_FALSE(cut[0].complete);
  EXPECT_EQ(cut[0].tokens.size(), 230u);
  EXPECT_EQ(model.decode(tokenize("say s0"), endless).at(0).tokens.size(), 100u);
}

// Beam hypotheses are ranked by log_prob / tokens^A: A = 0 by probability, A = 1 by the mean per token.
TEST(Decoding, LengthNormalizationSetsTheRanking) {
  const Model& model = tiny_model();
  DecodeOptions d;
  d.beam_size = 5;
  d.n_best = 5;
  for (const double exponent : {0.0, 0.5, 1.0}) {
    d.length_normalization = exponent;
    const std::vector<Hypothesis> n_best = model.decode(tokenize("say s0 then roll s1 degrees"), d);
    ASSERT_EQ(n_best.size(), 5u) << exponent;
    for (std::size_t i = 0; i < n_best.size(); ++i) {
      const double tokens = static_cast<double>(n_best[i].tokens.size() + 1);
      EXPECT_NEAR(n_best[i].score, n_best[i].log_prob / std::pow(tokens, exponent), 1e-12) << exponent;
      if (i > 0) {
        EXPECT_GE(n_best[i - 1].score, n_best[i].score) << exponent;
      }
    }
  }
  for (const double bad : {-0.5, 1.5}) {
    d.length_normalization = bad;
    EXPECT_THROW(model.decode(tokenize("say s0"), d), std::invalid_argument) << bad;
  }
}

TEST(Decoding, NBestIsSortedAndRespectsTheConstraint) {
  const Model& model = tiny_model();
  const Vocabulary& out = model.target_vocabulary();
  DecodeOptions d;
  d.beam_size = 5;
  d.n_best = 5;
  const std::vector<Hypothesis> n_best = model.decode(tokenize("say s0 then roll s1 degrees"), d);
  ASSERT_EQ(n_best.size(), 5u);
  for (std::size_t i = 1; i < n_best.size(); ++i) EXPECT_GE(n_best[i - 1].score, n_best[i].score);
  EXPECT_EQ(model.join(n_best[0]), kTiny[3].target);

  // Forbid "say": the best hypothesis must do without it.
  const int say = out.id("say");
  ASSERT_NE(say, Vocabulary::kUnknown);
  d.constraint = prefix_constraint([&](std::span<const int>, std::vector<std::uint8_t>& allowed) {
    std::fill(allowed.begin(), allowed.end(), std::uint8_t{1});
    allowed[static_cast<std::size_t>(say)] = 0;
  });
  for (const Hypothesis& h : model.decode(tokenize("say s0 then roll s1 degrees"), d))
    EXPECT_EQ(std::count(h.tokens.begin(), h.tokens.end(), say), 0);
}

TEST(Decoding, UnknownAndEmptyInputsDecode) {
  const Model& model = tiny_model();
  EXPECT_EQ(model.source_vocabulary().id("xylophone"), Vocabulary::kUnknown);
  EXPECT_FALSE(model.decode(tokenize("xylophone s0 quickly")).empty());
  EXPECT_FALSE(model.decode({}).empty());
}

// Beam search through both models gives the same hypotheses, bit for bit.
void expect_same_decodes(const Model& a_model, const Model& b_model, int beam) {
  DecodeOptions d;
  d.beam_size = beam;
  d.n_best = beam;
  for (const TrainingPair& p : kTiny) {
    const auto a = a_model.decode(tokenize(p.source), d);
    const auto b = b_model.decode(tokenize(p.source), d);
    ASSERT_EQ(a.size(), b.size()) << p.source;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].tokens, b[i].tokens) << p.source;
      EXPECT_EQ(a[i].log_prob, b[i].log_prob) << p.source;  // bit-identical, not approximately
    }
  }
}

TEST(ModelFile, SaveLoadGivesBitIdenticalPredictions) {
  const Model& model = tiny_model();
  const std::string path = temp_path("roundtrip.nlbtc");
  model.save(path);
  const Model loaded = Model::load(path);
  EXPECT_EQ(loaded.to_bytes(), model.to_bytes());
  EXPECT_EQ(loaded.source_vocabulary().tokens(), model.source_vocabulary().tokens());
  EXPECT_EQ(loaded.target_vocabulary().tokens(), model.target_vocabulary().tokens());
  EXPECT_EQ(loaded.metadata(), model.metadata());
  expect_same_decodes(model, loaded, 5);
  std::filesystem::remove(path);
}

TEST(ModelFile, SaveIsAtomicAndLeavesNoTemporaryFiles) {
  const std::filesystem::path dir = temp_path("atomic_dir");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  tiny_model().save((dir / "m.nlbtc").string());
  tiny_model().save((dir / "m.nlbtc").string());  // overwrite
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"m.nlbtc"});
  EXPECT_THROW(tiny_model().save((dir / "missing" / "m.nlbtc").string()), ModelError);
  std::filesystem::remove_all(dir);
}

TEST(ModelFile, EmptyFile) {
  EXPECT_EQ(message_of_loading(""), "model/robot.nlbtc: empty file, not an nlbtc model");
}

TEST(ModelFile, ForeignFile) {
  EXPECT_EQ(message_of_loading("move s0 in the x direction\t( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )\n"),
            "model/robot.nlbtc: not an nlbtc model (bad magic)");
  EXPECT_EQ(message_of_loading("\x7f" "ELF\x02\x01\x01"), "model/robot.nlbtc: not an nlbtc model (bad magic)");
}

TEST(ModelFile, TruncatedAtEveryKindOfOffset) {
  const std::string bytes = tiny_model().to_bytes();
  for (std::size_t size : {std::size_t{3}, std::size_t{6}, std::size_t{12}, std::size_t{17}, std::size_t{18},
                           std::size_t{40}, bytes.size() / 2, bytes.size() - 4, bytes.size() - 1}) {
    const std::string message = message_of_loading(std::string_view(bytes).substr(0, size));
    EXPECT_TRUE(message.starts_with("model/robot.nlbtc: truncated")) << size << ": " << message;
  }
}

TEST(ModelFile, FlippedByteIsAChecksumMismatch) {
  const std::string good = tiny_model().to_bytes();
  for (std::size_t at : {std::size_t{30}, good.size() / 3, good.size() / 2, good.size() - 10, good.size() - 2}) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    EXPECT_EQ(message_of_loading(bad), "model/robot.nlbtc: checksum mismatch — the file is damaged") << at;
  }
  std::string bad_magic = good;
  bad_magic[1] = 'X';
  EXPECT_EQ(message_of_loading(bad_magic), "model/robot.nlbtc: not an nlbtc model (bad magic)");
  std::string appended = good + "extra";
  EXPECT_EQ(message_of_loading(appended), "model/robot.nlbtc: 5 unexpected bytes after the end of the model");
}

// Rewrites size and checksum so that only the semantic checks can catch the
// damage. The CRC-32 is computed independently of zlib on purpose.
std::string with_valid_checksum(std::string bytes) {
  bytes.resize(bytes.size() - 4);
  const std::uint64_t total = bytes.size() + 4;
  for (int i = 0; i < 8; ++i) bytes[10 + i] = static_cast<char>((total >> (8 * i)) & 0xFF);
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char c : bytes) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xFFFFFFFFu;
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((crc >> (8 * i)) & 0xFF));
  return bytes;
}

void put_u32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

// The header's flags word sits at offset 26.
std::uint32_t flags_of(const std::string& bytes) {
  std::uint32_t flags = 0;
  for (int i = 0; i < 4; ++i) flags |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[26 + i])) << (8 * i);
  return flags;
}

// What loading `bytes` says once its flags word is `flags` (checksum fixed).
std::string message_with_flags(std::string bytes, std::uint32_t flags) {
  put_u32(bytes, 26, flags);
  return message_of_loading(with_valid_checksum(bytes));
}

TEST(ModelFile, NewerFormatVersion) {
  std::string bytes = tiny_model().to_bytes();
  put_u32(bytes, 6, 7);
  EXPECT_EQ(message_of_loading(with_valid_checksum(bytes)),
            "model/robot.nlbtc: format version 7 is newer than this nlbtc (2)");
}

TEST(ModelFile, HugeSizesInAValidlyChecksummedHeaderDoNotAllocate) {
  const std::string good = tiny_model().to_bytes();
  // Header: magic(6) version(4) size(8) embedding(4) hidden(4) flags(4) metadata length(4).
  std::string huge_hidden = good;
  put_u32(huge_hidden, 22, 1u << 20);
  EXPECT_TRUE(message_of_loading(with_valid_checksum(huge_hidden)).starts_with("model/robot.nlbtc: corrupt model: "));
  std::string huge_metadata = good;
  put_u32(huge_metadata, 30, 0xFFFFFFF0u);
  EXPECT_TRUE(
      message_of_loading(with_valid_checksum(huge_metadata)).starts_with("model/robot.nlbtc: corrupt model: "));
  std::uint32_t metadata_length = 0;
  for (int i = 0; i < 4; ++i) metadata_length |= static_cast<std::uint32_t>(static_cast<unsigned char>(good[30 + i])) << (8 * i);
  std::string huge_vocabulary = good;
  put_u32(huge_vocabulary, 34 + metadata_length, 0x7FFFFFFFu);
  const std::string message = message_of_loading(with_valid_checksum(huge_vocabulary));
  EXPECT_EQ(message.rfind("model/robot.nlbtc: corrupt model: source vocabulary size 2147483647 is impossible", 0), 0u)
      << message;
}

// The layer count sits in bits 8-15 of the header's flags (offset 26), so a
// one-layer file is exactly the first format's: flags 0 or 1 (bidirectional).
TEST(ModelFile, LayerCountInTheFlagsWord) {
  EXPECT_EQ(flags_of(tiny_model().to_bytes()), 1u);
  EXPECT_EQ(flags_of(two_layer_model().to_bytes()), 0x101u);
  std::string nine_layers = tiny_model().to_bytes();
  put_u32(nine_layers, 26, 0x801u);
  EXPECT_EQ(message_of_loading(with_valid_checksum(nine_layers)).rfind("model/robot.nlbtc: corrupt model: ", 0), 0u);
  EXPECT_EQ(message_with_flags(tiny_model().to_bytes(), 0x11u),
            "model/robot.nlbtc: corrupt model: unknown model flags 0x10 (written by a newer nlbtc?) (at byte 30)");

  TrainOptions o = tiny_options();
  o.model.layers = Hyperparameters::kMaxLayers + 1;
  EXPECT_THROW(train(kTiny, {}, o), std::invalid_argument);
}

TEST(ModelFile, MissingFileAndDirectory) {
  EXPECT_THROW(Model::load(temp_path("does_not_exist.nlbtc")), ModelError);
  EXPECT_THROW(Model::load(std::filesystem::temp_directory_path().string()), ModelError);
}

// ---------------------------------------------------------------- ensembles

std::uint32_t version_of(const std::string& bytes) {
  std::uint32_t version = 0;
  for (int i = 0; i < 4; ++i) version |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[6 + i])) << (8 * i);
  return version;
}

const Model& tiny_ensemble() {
  static const Model model = train_tiny([](TrainOptions& o) { o.ensemble = 2; });
  return model;
}

TEST(Ensemble, TrainsOneMemberPerSeedAndLearnsTheTinyCorpus) {
  const Model& model = tiny_ensemble();
  EXPECT_EQ(model.member_count(), 2);
  EXPECT_NE(model.metadata().find("ensemble=2\n"), std::string::npos) << model.metadata();
  // Member 1 is the single model of the same seed, bit for bit.
  EXPECT_EQ(tiny_model().member_count(), 1);
  EXPECT_TRUE(std::equal(model.parameters().begin(), model.parameters().end(), tiny_model().parameters().begin(),
                         tiny_model().parameters().end()));
  for (const TrainingPair& p : kTiny) EXPECT_EQ(model.translate(p.source), p.target) << p.source;
}

TEST(Ensemble, AveragingAModelWithItselfChangesNothing) {
  std::vector<Model> twice;
  twice.push_back(Model::from_bytes(tiny_model().to_bytes(), "a"));
  twice.push_back(Model::from_bytes(tiny_model().to_bytes(), "b"));
  const Model doubled = Model::ensemble(std::move(twice));
  EXPECT_EQ(doubled.member_count(), 2);
  expect_same_decodes(tiny_model(), doubled, 3);  // halves of equal doubles sum exactly
}

double forced_log_prob(const Model& model, const TrainingPair& pair) {
  std::vector<int> gold;
  const std::vector<Hypothesis> best = forced_decode(model, pair, gold);
  EXPECT_EQ(best.size(), 1u);
  return best.empty() ? 0.0 : best[0].log_prob;
}

TEST(Ensemble, AveragesTheMembersLogProbabilities) {
  TrainOptions o = tiny_options();
  o.seed = 8;
  o.epochs = 20;  // a weaker second member, so the two disagree
  const Model other = train(kTiny, {}, o);
  std::vector<Model> members;
  members.push_back(Model::from_bytes(tiny_model().to_bytes(), "a"));
  members.push_back(Model::from_bytes(other.to_bytes(), "b"));
  const Model both = Model::ensemble(std::move(members));
  for (const TrainingPair& p : kTiny) {
    const double first = forced_log_prob(tiny_model(), p), second = forced_log_prob(other, p);
    EXPECT_GT(std::abs(first - second), 1e-3) << p.source;
    EXPECT_NEAR(forced_log_prob(both, p), (first + second) / 2, 1e-9) << p.source;
  }
}

TEST(Ensemble, RefusesMembersWithOtherSizesOrVocabularies) {
  TrainOptions o = tiny_options();
  o.epochs = 1;
  o.model.hidden = 16;
  std::vector<Model> other_size;
  other_size.push_back(Model::from_bytes(tiny_model().to_bytes(), "a"));
  other_size.push_back(train(kTiny, {}, o));
  EXPECT_THROW(Model::ensemble(std::move(other_size)), std::invalid_argument);
  std::vector<Model> other_words;
  other_words.push_back(Model::from_bytes(tiny_model().to_bytes(), "a"));
  o = tiny_options();
  o.epochs = 1;
  other_words.push_back(train(std::span(kTiny).first(3), {}, o));
  EXPECT_THROW(Model::ensemble(std::move(other_words)), std::invalid_argument);
  EXPECT_THROW(Model::ensemble({}), std::invalid_argument);
}

TEST(Ensemble, FileRoundTripKeepsEveryMember) {
  const Model& model = tiny_ensemble();
  const std::string bytes = model.to_bytes();
  EXPECT_EQ(version_of(bytes), 2u);
  const Model loaded = Model::from_bytes(bytes, "ensemble");
  EXPECT_EQ(loaded.member_count(), 2);
  EXPECT_EQ(loaded.to_bytes(), bytes);
  expect_same_decodes(model, loaded, 4);
  // A damaged member count is reported, not allocated: it sits right after
  // the first member's tensors, i.e. where a single model's checksum would
  // (the single model's metadata lacks the ensemble line).
  const std::size_t count_at =
      tiny_model().to_bytes().size() - 4 + (model.metadata().size() - tiny_model().metadata().size());
  std::string bad = bytes;
  put_u32(bad, count_at, 1000);
  EXPECT_EQ(message_of_loading(with_valid_checksum(bad)).rfind(
                "model/robot.nlbtc: corrupt model: impossible ensemble member count 1000", 0),
            0u)
      << message_of_loading(with_valid_checksum(bad));
  std::string zero = bytes;
  put_u32(zero, count_at, 0);
  EXPECT_EQ(message_of_loading(with_valid_checksum(zero)).rfind(
                "model/robot.nlbtc: corrupt model: impossible ensemble member count 0", 0),
            0u);
}

TEST(Ensemble, SingleModelsStayInTheFirstFormat) {
  // Files of one model are written as version 1, byte for byte as before
  // ensembles existed, so older nlbtc builds still read them.
  EXPECT_EQ(version_of(tiny_model().to_bytes()), 1u);
  EXPECT_EQ(version_of(two_layer_model().to_bytes()), 1u);
}

TEST(AutoDev, EachMemberKeepsItsBestEpochOnItsOwnSlice) {
  TrainOptions o = tiny_options();
  o.epochs = 40;
  o.ensemble = 2;
  o.auto_dev = 0.2;
  o.eval_every = 5;
  const Model a = train(kTiny, {}, o);
  const std::string& meta = a.metadata();
  EXPECT_NE(meta.find("auto_dev=0.2"), std::string::npos) << meta;
  EXPECT_NE(meta.find("best_epoch.1="), std::string::npos) << meta;
  EXPECT_NE(meta.find("best_epoch.2="), std::string::npos) << meta;
  // Vocabularies cover the held-out pairs too (every member shares them).
  EXPECT_EQ(a.source_vocabulary().tokens(), tiny_model().source_vocabulary().tokens());
  const Model b = train(kTiny, {}, o);
  EXPECT_EQ(a.to_bytes(), b.to_bytes());  // deterministic
  o.auto_dev = 0.5;
  EXPECT_THROW(train(kTiny, {}, o), std::invalid_argument);
  o.auto_dev = 0;
  o.ensemble = TrainOptions::kMaxEnsemble + 1;
  EXPECT_THROW(train(kTiny, {}, o), std::invalid_argument);
}

// ---------------------------------------------------------------- LSTM cells

const Model& tiny_lstm() {
  static const Model model = train_tiny([](TrainOptions& o) { o.model.cell = Cell::lstm; });
  return model;
}

TEST(Lstm, LearnsTheTinyCorpusGreedyAndBeam) {
  const Model& model = tiny_lstm();
  EXPECT_EQ(model.hyperparameters().cell, Cell::lstm);
  EXPECT_NE(model.metadata().find("cell=lstm\n"), std::string::npos) << model.metadata();
  EXPECT_EQ(tiny_model().metadata().find("cell="), std::string::npos);  // a GRU's metadata is as before
  expect_tiny_corpus_learned_greedy_and_beam(model);
}

// The decoder's LSTM steps (memory cells carried from the encoder, per beam
// hypothesis) compute the trainer's network: one layer and three.
TEST(Lstm, ForcedDecodingMatchesTrainingLoss) {
  expect_forced_decoding_matches_training_loss(tiny_lstm());
  TrainOptions o = tiny_options();
  o.model.cell = Cell::lstm;
  o.model.layers = 3;
  o.epochs = 5;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
  o.model.bidirectional = false;
  o.model.layers = 2;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
}

TEST(Lstm, SameSeedGivesIdenticalBytes) {
  TrainOptions o = tiny_options();
  o.model.cell = Cell::lstm;
  o.epochs = 3;
  o.dropout = 0.5;
  o.embedding_dropout = 0.2;
  const std::string a = train(kTiny, {}, o).to_bytes();
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), a);
  o.seed = 8;
  EXPECT_NE(train(kTiny, {}, o).to_bytes(), a);
}

TEST(Lstm, ForgetGateBiasStartsAtOne) {
  TrainOptions o = tiny_options();
  o.model.cell = Cell::lstm;
  o.epochs = 0;
  const Model model = train(kTiny, {}, o);
  const Model::Impl impl = deserialize_model(model.to_bytes(), "lstm");
  const auto w = impl.weights();
  const Eigen::Index he = impl.shapes().encoder_hidden(), H = impl.hyper.hidden;
  for (const auto* bx : {&w.enc_fwd[2], &w.enc_bwd[2]}) {
    ASSERT_EQ(bx->rows(), 4 * he);
    EXPECT_EQ(bx->col(0).segment(he, he), detail::Mat<float>::Ones(he, 1)) << "forget gate";
    EXPECT_LE(bx->col(0).head(he).cwiseAbs().maxCoeff(), 0.08f) << "input gate: drawn as every weight";
  }
  EXPECT_EQ(w.dec[2].col(0).segment(H, H), detail::Mat<float>::Ones(H, 1));
  // The recurrent bias is drawn like every other weight.
  EXPECT_LE(w.dec[3].cwiseAbs().maxCoeff(), 0.08f);
}

// Bit 1 of the flags word (offset 26) marks LSTM cells; a GRU file keeps
// flags 1 (bidirectional), as before the option existed.
TEST(Lstm, FileRoundTripKeepsTheCellBytesAndPredictions) {
  const Model& model = tiny_lstm();
  const std::string bytes = model.to_bytes();
  EXPECT_EQ(flags_of(bytes), 0x3u);
  EXPECT_EQ(version_of(bytes), 1u);
  const std::string path = temp_path("lstm.nlbtc");
  model.save(path);
  const Model loaded = Model::load(path);
  std::filesystem::remove(path);
  EXPECT_EQ(loaded.hyperparameters().cell, Cell::lstm);
  EXPECT_EQ(loaded.to_bytes(), bytes);
  expect_same_decodes(model, loaded, 1);
  expect_same_decodes(model, loaded, 5);
  // The same file read as a GRU would have other tensor shapes: refused, not misread.
  const std::string as_gru = message_with_flags(bytes, 0x1u);
  EXPECT_EQ(as_gru.rfind("model/robot.nlbtc: corrupt model: tensor enc_fwd.wx is 64x24, expected 48x24", 0), 0u)
      << as_gru;
}

TEST(Lstm, AFileWithFlagsThisReaderDoesNotKnowIsRefused) {
  const std::string bytes = tiny_lstm().to_bytes();
  EXPECT_EQ(message_with_flags(bytes, 0x3u | (1u << 7)),
            "model/robot.nlbtc: corrupt model: unknown model flags 0x80 (written by a newer nlbtc?) (at byte 30)");
  EXPECT_EQ(message_with_flags(bytes, 0x3u | (1u << 31) | (1u << 16)),
            "model/robot.nlbtc: corrupt model: unknown model flags 0x80010000 (written by a newer nlbtc?) (at byte 30)");
}

TEST(Lstm, EnsemblesAverageLstmsAndRefuseMixedCells) {
  std::vector<Model> twice;
  twice.push_back(Model::from_bytes(tiny_lstm().to_bytes(), "a"));
  twice.push_back(Model::from_bytes(tiny_lstm().to_bytes(), "b"));
  const Model doubled = Model::ensemble(std::move(twice));
  expect_same_decodes(tiny_lstm(), doubled, 3);
  const Model loaded = Model::from_bytes(doubled.to_bytes(), "ensemble");
  EXPECT_EQ(loaded.hyperparameters().cell, Cell::lstm);
  expect_same_decodes(doubled, loaded, 3);
  std::vector<Model> mixed;
  mixed.push_back(Model::from_bytes(tiny_model().to_bytes(), "gru"));
  mixed.push_back(Model::from_bytes(tiny_lstm().to_bytes(), "lstm"));
  EXPECT_THROW(Model::ensemble(std::move(mixed)), std::invalid_argument);
}

TEST(Lstm, ConstrainedDecodingOnlyEmitsAllowedTokens) {
  const Model& model = tiny_lstm();
  const int say = model.target_vocabulary().id("say");
  ASSERT_NE(say, Vocabulary::kUnknown);
  DecodeOptions d;
  d.beam_size = 3;
  d.n_best = 3;
  d.max_length = 6;
  d.constraint = prefix_constraint([&](std::span<const int> prefix, std::vector<std::uint8_t>& allowed) {
    for (int v = 4; v < static_cast<int>(allowed.size()); ++v) allowed[static_cast<std::size_t>(v)] = v != say;
    allowed[Vocabulary::kEnd] = prefix.size() >= 2;
  });
  const std::vector<Hypothesis> best = model.decode(tokenize("say s0"), d);
  ASSERT_FALSE(best.empty());
  for (const Hypothesis& h : best) {
    EXPECT_EQ(std::count(h.tokens.begin(), h.tokens.end(), say), 0);
    EXPECT_GE(h.tokens.size(), 2u);
  }
}

// ---------------------------------------------------------------- input feeding

const Model& tiny_input_feeding() {
  static const Model model = train_tiny([](TrainOptions& o) { o.model.input_feeding = true; });
  return model;
}

TEST(InputFeeding, LearnsTheTinyCorpusGreedyAndBeam) {
  const Model& model = tiny_input_feeding();
  EXPECT_TRUE(model.hyperparameters().input_feeding);
  EXPECT_NE(model.metadata().find("input_feeding=1\n"), std::string::npos) << model.metadata();
  expect_tiny_corpus_learned_greedy_and_beam(model);
}

// The decoder feeds each hypothesis its own parent's attentional vector, as
// the trainer feeds each step the one before: GRU and LSTM, one layer and two.
TEST(InputFeeding, ForcedDecodingMatchesTrainingLoss) {
  expect_forced_decoding_matches_training_loss(tiny_input_feeding());
  TrainOptions o = tiny_options();
  o.model.input_feeding = true;
  o.model.cell = Cell::lstm;
  o.epochs = 5;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
  o.model.layers = 2;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
  o.model.cell = Cell::gru;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
}

// Bit 2 of the flags word; one more tensor (dec.wf) after all the others.
TEST(InputFeeding, FileRoundTripKeepsTheFlagAndThePredictions) {
  const Model& model = tiny_input_feeding();
  const std::string bytes = model.to_bytes();
  EXPECT_EQ(flags_of(bytes), 0x5u);
  const Model loaded = Model::from_bytes(bytes, "feeding");
  EXPECT_TRUE(loaded.hyperparameters().input_feeding);
  EXPECT_EQ(loaded.to_bytes(), bytes);
  expect_same_decodes(model, loaded, 1);
  expect_same_decodes(model, loaded, 5);
  const std::string without = message_with_flags(bytes, 0x1u);
  EXPECT_EQ(without.rfind("model/robot.nlbtc: corrupt model: expected 19 tensors, found 20", 0), 0u) << without;
  std::vector<Model> mixed;
  mixed.push_back(Model::from_bytes(tiny_model().to_bytes(), "plain"));
  mixed.push_back(Model::from_bytes(bytes, "feeding"));
  EXPECT_THROW(Model::ensemble(std::move(mixed)), std::invalid_argument);
}

TEST(InputFeeding, SameSeedGivesIdenticalBytes) {
  TrainOptions o = tiny_options();
  o.model.input_feeding = true;
  o.epochs = 3;
  o.dropout = 0.5;
  const std::string a = train(kTiny, {}, o).to_bytes();
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), a);
}

// Ids 4..7 seen 3, 1, 2 and 1 times; specials appear too and are never replaced.
const std::vector<std::vector<int>> kCounted = {{4, 5, 6, 3}, {4, 6, 1, 2}, {4, 7, 0}};

// How often each id of `source` became <unk> over `draws` keys.
std::vector<double> replacement_rates(const detail::UnknownWordDropout& dropout, const std::vector<int>& source,
                                      int draws) {
  std::vector<double> rate(source.size(), 0);
  for (int k = 0; k < draws; ++k) {
    std::vector<int> s = source;
    dropout.apply(s, detail::mix_key(99, static_cast<std::uint64_t>(k)));
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] != source[i]) {
        EXPECT_EQ(s[i], Vocabulary::kUnknown);
        rate[i] += 1.0 / draws;
      }
    }
  }
  return rate;
}

TEST(UnknownWords, OnlyWordsSeenAtMostKTimesAreReplacedAtAboutTheRate) {
  const std::vector<int> source = {0, 1, 2, 3, 4, 5, 6, 7, 5};
  const detail::UnknownWordDropout singletons(kCounted, 8, 1, 0.3);
  const std::vector<double> once = replacement_rates(singletons, source, 20000);
  for (std::size_t i : {0u, 1u, 2u, 3u, 4u, 6u}) EXPECT_EQ(once[i], 0.0) << "id " << source[i];
  for (std::size_t i : {5u, 7u, 8u}) EXPECT_NEAR(once[i], 0.3, 0.015) << "position " << i;

  const detail::UnknownWordDropout twice(kCounted, 8, 2, 0.7);
  const std::vector<double> rates = replacement_rates(twice, source, 20000);
  for (std::size_t i : {0u, 1u, 2u, 3u, 4u}) EXPECT_EQ(rates[i], 0.0) << "id " << source[i];
  for (std::size_t i : {5u, 6u, 7u, 8u}) EXPECT_NEAR(rates[i], 0.7, 0.015) << "position " << i;
}

TEST(UnknownWords, TheDrawsFollowTheKeyAndRateZeroChangesNothing) {
  const std::vector<int> source(64, 5);  // a singleton, 64 times
  const detail::UnknownWordDropout dropout(kCounted, 8, 1, 0.5);
  std::vector<int> a = source, b = source, c = source;
  dropout.apply(a, 1234);
  dropout.apply(b, 1234);
  dropout.apply(c, 1235);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, source);

  const detail::UnknownWordDropout off(kCounted, 8, 1, 0.0);
  EXPECT_FALSE(off.active());
  std::vector<int> untouched = source;
  off.apply(untouched, 1234);
  EXPECT_EQ(untouched, source);
}

// The <unk> column of the source embedding.
std::vector<float> unknown_embedding(const Model& model) {
  const Model::Impl impl = deserialize_model(model.to_bytes(), "copy");
  const detail::WeightViews<float> weights = impl.weights();
  const auto column = weights.src_embedding.col(Vocabulary::kUnknown);
  return {column.data(), column.data() + column.size()};
}

TEST(UnknownWords, TrainingWithARateTrainsTheUnknownEmbeddingOnlyThen) {
  TrainOptions o = tiny_options();
  o.epochs = 3;
  o.dropout = 0.5;
  TrainOptions untrained = o;
  untrained.epochs = 0;
  const std::vector<float> initial = unknown_embedding(train(kTiny, {}, untrained));
  const Model off = train(kTiny, {}, o);
  EXPECT_EQ(unknown_embedding(off), initial);  // nothing ever reaches <unk> without the flag
  EXPECT_EQ(off.metadata().find("unk_"), std::string::npos) << off.metadata();

  o.unk_rate = 0.5;
  const Model on = train(kTiny, {}, o);
  EXPECT_NE(unknown_embedding(on), initial);
  EXPECT_NE(on.metadata().find("\nunk_rate=0.500000\nunk_max_count=1\n"), std::string::npos) << on.metadata();
  EXPECT_EQ(on.source_vocabulary().tokens(), off.source_vocabulary().tokens());  // the rare words stay

  // Rate 0 is byte for byte the training without the flag, whatever K.
  o.unk_rate = 0;
  o.unk_max_count = 5;
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), off.to_bytes());
}

TEST(UnknownWords, OnlyWordsWithinTheCountAreReplacedInTraining) {
  std::vector<TrainingPair> doubled = kTiny;  // every word seen at least twice
  doubled.insert(doubled.end(), kTiny.begin(), kTiny.end());
  TrainOptions o = tiny_options();
  o.epochs = 2;
  const Model off = train(doubled, {}, o);
  o.unk_rate = 0.9;
  const Model singletons = train(doubled, {}, o);  // there are none: nothing changes but the metadata
  EXPECT_TRUE(std::ranges::equal(singletons.parameters(), off.parameters()));
  EXPECT_NE(singletons.metadata(), off.metadata());
  o.unk_max_count = 2;
  EXPECT_FALSE(std::ranges::equal(train(doubled, {}, o).parameters(), off.parameters()));
}

TEST(UnknownWords, SameSeedAndThreadsGiveIdenticalBytes) {
  TrainOptions o = tiny_options();
  o.epochs = 3;
  o.unk_rate = 0.5;
  o.unk_max_count = 2;
  const std::string a = train(kTiny, {}, o).to_bytes();
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), a);
  o.seed = 8;
  EXPECT_NE(train(kTiny, {}, o).to_bytes(), a);
}

TEST(UnknownWords, BadRatesAndCountsAreRefused) {
  auto message = [](double rate, int max_count) -> std::string {
    TrainOptions o = tiny_options();
    o.epochs = 1;
    o.unk_rate = rate;
    o.unk_max_count = max_count;
    try {
      train(kTiny, {}, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(trained)";
  };
  EXPECT_EQ(message(1.0, 1), "--unk-rate must be in [0, 1)");
  EXPECT_EQ(message(-0.1, 1), "--unk-rate must be in [0, 1)");
  EXPECT_EQ(message(0.5, 0), "--unk-max-count must be >= 1");
  EXPECT_EQ(message(0.0, 0), "--unk-max-count must be >= 1");
  EXPECT_EQ(message(0.99, 1), "(trained)");
}

// ---------------------------------------------------------------- copy mechanism

const Model& tiny_copy() {
  static const Model model = train_tiny([](TrainOptions& o) { o.model.copy = true; });
  return model;
}

TEST(Copy, LearnsTheTinyCorpusGreedyAndBeam) {
  const Model& model = tiny_copy();
  EXPECT_TRUE(model.hyperparameters().copy);
  EXPECT_NE(model.metadata().find("\ncopy=1\n"), std::string::npos) << model.metadata();
  EXPECT_EQ(tiny_model().metadata().find("copy="), std::string::npos) << tiny_model().metadata();
  expect_tiny_corpus_learned_greedy_and_beam(model);
}

// Decoding scores (and the forcing constraint masks) the same mixed
// distribution as the trainer's loss: GRU and LSTM, input feeding, two layers.
TEST(Copy, ForcedDecodingMatchesTrainingLoss) {
  expect_forced_decoding_matches_training_loss(tiny_copy());
  TrainOptions o = tiny_options();
  o.model.copy = true;
  o.model.cell = Cell::lstm;
  o.epochs = 5;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
  o.model.input_feeding = true;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
  o.model.cell = Cell::gru;
  o.model.input_feeding = false;
  o.model.layers = 2;
  expect_forced_decoding_matches_training_loss(train(kTiny, {}, o));
}

// Bit 3 of the flags word; four more tensors (copy.ws, copy.wc, copy.we,
// copy.b) after all the others, so files without copy are unchanged.
TEST(Copy, FileRoundTripKeepsTheFlagAndThePredictions) {
  const Model& model = tiny_copy();
  const std::string bytes = model.to_bytes();
  EXPECT_EQ(flags_of(bytes), 0x9u);
  EXPECT_EQ(version_of(bytes), 1u);
  const Model loaded = Model::from_bytes(bytes, "copy");
  EXPECT_TRUE(loaded.hyperparameters().copy);
  EXPECT_EQ(loaded.to_bytes(), bytes);
  expect_same_decodes(model, loaded, 1);
  expect_same_decodes(model, loaded, 5);
  // Read without the flag, or a file without copy read with it: refused, never misread.
  const std::string without = message_with_flags(bytes, 0x1u);
  EXPECT_EQ(without.rfind("model/robot.nlbtc: corrupt model: expected 19 tensors, found 23", 0), 0u) << without;
  const std::string with = message_with_flags(tiny_model().to_bytes(), 0x9u);
  EXPECT_EQ(with.rfind("model/robot.nlbtc: corrupt model: expected 23 tensors, found 19", 0), 0u) << with;
  std::vector<Model> mixed;
  mixed.push_back(Model::from_bytes(tiny_model().to_bytes(), "plain"));
  mixed.push_back(Model::from_bytes(bytes, "copy"));
  EXPECT_THROW(Model::ensemble(std::move(mixed)), std::invalid_argument);
}

TEST(Copy, EnsemblesAverageTheMixedDistributions) {
  std::vector<Model> twice;
  twice.push_back(Model::from_bytes(tiny_copy().to_bytes(), "a"));
  twice.push_back(Model::from_bytes(tiny_copy().to_bytes(), "b"));
  const Model doubled = Model::ensemble(std::move(twice));
  // The mean of two equal log-distributions is that distribution: the same search.
  DecodeOptions d;
  d.beam_size = 3;
  d.n_best = 3;
  for (const TrainingPair& p : kTiny) {
    const auto a = tiny_copy().decode(tokenize(p.source), d);
    const auto b = doubled.decode(tokenize(p.source), d);
    ASSERT_EQ(a.size(), b.size()) << p.source;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].tokens, b[i].tokens) << p.source;
      EXPECT_NEAR(a[i].log_prob, b[i].log_prob, 1e-12) << p.source;
    }
  }
  const Model loaded = Model::from_bytes(doubled.to_bytes(), "ensemble");
  EXPECT_TRUE(loaded.hyperparameters().copy);
  expect_same_decodes(doubled, loaded, 3);
}

TEST(Copy, SameSeedAndThreadsGiveIdenticalBytes) {
  TrainOptions o = tiny_options();
  o.model.copy = true;
  o.epochs = 3;
  o.dropout = 0.5;
  o.embedding_dropout = 0.2;
  o.unk_rate = 0.5;
  const std::string a = train(kTiny, {}, o).to_bytes();
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), a);
  o.threads = 1;
  const std::string one_thread = train(kTiny, {}, o).to_bytes();
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), one_thread);
}

TEST(Copy, ACopiedWordIsTheTargetTokenSpelledTheSame) {
  const Vocabulary target = Vocabulary::from_tokens({"<pad>", "<unk>", "<s>", "</s>", "(", "s0", "box"});
  EXPECT_EQ(detail::copy_target(target, "box"), 6);
  EXPECT_EQ(detail::copy_target(target, "s0"), 5);
  EXPECT_EQ(detail::copy_target(target, "crate"), -1);  // not an output token: nothing to copy onto
  EXPECT_EQ(detail::copy_target(target, "</s>"), -1);   // nor a special one
  EXPECT_EQ(detail::copy_target(target, "<unk>"), -1);
}

// The output must repeat a word in a position where training never had it:
// "halt" and "pause" are output tokens only as whole commands, never as what
// is said or found. With copy the gate learns to take the argument from the
// source; without, the model has no way to produce the word there. Both when
// the word is unknown to the source vocabulary (copied as written) and when
// it is known from another command. Seeds 1-3, 60 epochs of a 16-unit model:
// 0.02 s each.
TEST(Copy, RepeatsAnInputWordInAPositionTrainingNeverHadItIn) {
  const std::vector<TrainingPair> arguments = {
      {"say apple", "( say apple )"},   {"say box", "( say box )"},   {"say cup", "( say cup )"},
      {"say door", "( say door )"},     {"find apple", "( find apple )"}, {"find box", "( find box )"},
      {"find cup", "( find cup )"},     {"find door", "( find door )"}};
  const std::vector<TrainingPair> unseen = {{"say halt", "( say halt )"}, {"find pause", "( find pause )"},
                                            {"say pause", "( say pause )"}, {"find halt", "( find halt )"}};
  std::vector<TrainingPair> unknown_words = arguments, known_words = arguments;
  unknown_words.insert(unknown_words.end(), {{"stop now", "( halt )"}, {"wait here", "( pause )"}});
  known_words.insert(known_words.end(), {{"halt now", "( halt )"}, {"pause here", "( pause )"}});
  ASSERT_EQ(tokenize("say halt")[1], "halt");
  DecodeOptions beam;
  beam.beam_size = 5;
  for (const std::vector<TrainingPair>* corpus : {&unknown_words, &known_words}) {
    for (bool copy : {false, true}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        TrainOptions o;
        o.model.embedding = 16;
        o.model.hidden = 16;
        o.model.copy = copy;
        o.epochs = 60;
        o.batch_size = 2;
        o.dropout = 0;
        o.seed = seed;
        o.threads = 1;
        const Model model = train(*corpus, {}, o);
        const std::string what = std::string(copy ? "copy" : "no copy") + ", seed " + std::to_string(seed) +
                                 (corpus == &known_words ? ", known words" : ", unknown words");
        EXPECT_EQ(exact_match(model, unseen), copy ? 1.0 : 0.0) << what;
        if (copy) {
          for (const TrainingPair& p : unseen) EXPECT_EQ(model.translate(p.source, beam), p.target) << what;
        }
      }
    }
  }
}

// ------------------------------------------------- averaging of the weights

TEST(Averaging, OffTrainsTheSameBitsAsBefore) {
  TrainOptions o = tiny_options();
  ASSERT_EQ(o.average_decay, 0.0);  // off by default
  o.average_decay = 0;
  const Model off = train(kTiny, {}, o);
  EXPECT_EQ(off.to_bytes(), tiny_model().to_bytes());
  EXPECT_EQ(off.metadata().find("average"), std::string::npos) << off.metadata();
  EXPECT_EQ(train_tiny([](TrainOptions& x) { x.ensemble = 2; x.average_decay = 0; }).to_bytes(),
            tiny_ensemble().to_bytes());
}

// The tiny corpus has 5 batches an epoch: a decay of 0.95 averages over about 4 epochs.
const Model& tiny_averaged() {
  static const Model model = train_tiny([](TrainOptions& o) { o.average_decay = 0.95; });
  return model;
}

TEST(Averaging, TheAverageDiffersFromTheLastWeightsAndLearnsTheTinyCorpus) {
  const Model& averaged = tiny_averaged();
  ASSERT_EQ(averaged.parameters().size(), tiny_model().parameters().size());
  // The same training (the average does not feed back): only what is kept differs.
  std::size_t differing = 0;
  for (std::size_t i = 0; i < averaged.parameters().size(); ++i)
    differing += averaged.parameters()[i] != tiny_model().parameters()[i];
  EXPECT_GT(differing, averaged.parameters().size() / 2);
  expect_tiny_corpus_learned_greedy_and_beam(averaged);
  EXPECT_NE(averaged.metadata().find("\naverage_decay=0.950000\n"), std::string::npos) << averaged.metadata();
  TrainOptions o = tiny_options();
  o.average_decay = 0.95;
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), averaged.to_bytes());  // deterministic
}

// With one batch an epoch, the weights after epoch k of a longer training are
// those of a k-epoch training (the same draws and learning rates), so the
// average can be checked against its definition: m1 = x1, then
// m_t = m_(t-1) + (1 - d) / (1 - d^t) * (x_t - m_(t-1)).
TEST(Averaging, IsTheDebiasedMovingAverageOfTheWeightsAfterEachBatch) {
  TrainOptions o = tiny_options();
  o.batch_size = static_cast<int>(kTiny.size());
  auto weights_after = [&](int epochs, double decay) {
    TrainOptions x = o;
    x.epochs = epochs;
    x.average_decay = decay;
    const Model m = train(kTiny, {}, x);
    return std::vector<float>(m.parameters().begin(), m.parameters().end());
  };
  const double d = 0.5;
  // No step at all: the initial weights, not zeros.
  EXPECT_EQ(weights_after(0, d), weights_after(0, 0));
  const std::vector<float> first = weights_after(1, 0);
  std::vector<double> expected(first.begin(), first.end());
  for (int t = 2; t <= 3; ++t) {
    const std::vector<float> x = weights_after(t, 0);
    const double w = (1 - d) / (1 - std::pow(d, t));
    for (std::size_t i = 0; i < x.size(); ++i) expected[i] += w * (x[i] - expected[i]);
  }
  const std::vector<float> averaged = weights_after(3, d);
  const std::vector<float> last = weights_after(3, 0);
  ASSERT_EQ(averaged.size(), expected.size());
  double largest_error = 0;
  std::size_t apart_from_last = 0;
  for (std::size_t i = 0; i < averaged.size(); ++i) {
    largest_error = std::max(largest_error, std::abs(averaged[i] - expected[i]));
    apart_from_last += std::abs(averaged[i] - last[i]) > 1e-5f;
  }
  EXPECT_LT(largest_error, 1e-6);
  EXPECT_GT(apart_from_last, averaged.size() / 2);
}

// A dev set scores the average, and the best epoch keeps the average of that
// epoch: the same weights as a training without dev that stops there.
TEST(Averaging, TheDevSetScoresAndKeepsTheAverage) {
  TrainOptions o = tiny_options();
  o.epochs = 12;
  o.average_decay = 0.9;
  std::vector<double> scores;
  const Model with_dev = train(kTiny, kTiny, o, [&](const TrainingProgress& p) {
    if (p.epoch_done && p.dev_exact_match) scores.push_back(*p.dev_exact_match);
  });
  ASSERT_EQ(scores.size(), 12u);
  const std::string& meta = with_dev.metadata();
  const std::size_t at = meta.find("\nbest_epoch=");
  ASSERT_NE(at, std::string::npos) << meta;
  const int best_epoch = std::stoi(meta.substr(at + 12));
  ASSERT_GE(best_epoch, 1);
  ASSERT_LE(best_epoch, 12);
  EXPECT_EQ(scores[static_cast<std::size_t>(best_epoch - 1)], *std::ranges::max_element(scores));
  o.epochs = best_epoch;
  const Model stopped = train(kTiny, {}, o);
  EXPECT_TRUE(std::ranges::equal(with_dev.parameters(), stopped.parameters())) << "best epoch " << best_epoch;
  EXPECT_DOUBLE_EQ(exact_match(stopped, kTiny), scores[static_cast<std::size_t>(best_epoch - 1)]);
}

TEST(Averaging, DecaysOutsideZeroToOneAreRefused) {
  TrainOptions o = tiny_options();
  o.epochs = 1;
  for (double bad : {-0.1, 1.0, 1.5}) {
    o.average_decay = bad;
    EXPECT_THROW(train(kTiny, {}, o), std::invalid_argument) << bad;
  }
}

// ---------------------------------------------------------------- label smoothing

TEST(LabelSmoothing, ChangesTrainingIsRecordedAndDeterministic) {
  TrainOptions o = tiny_options();
  ASSERT_EQ(o.label_smoothing, 0.0);  // off by default
  o.label_smoothing = 0.1;
  const Model smoothed = train(kTiny, {}, o);
  EXPECT_FALSE(std::ranges::equal(smoothed.parameters(), tiny_model().parameters()));
  EXPECT_NE(smoothed.metadata().find("\nlabel_smoothing=0.100000\n"), std::string::npos) << smoothed.metadata();
  EXPECT_EQ(tiny_model().metadata().find("label_smoothing"), std::string::npos);
  EXPECT_EQ(train(kTiny, {}, o).to_bytes(), smoothed.to_bytes());  // deterministic
}

TEST(LabelSmoothing, OutOfRangeOrWithCopyIsRefused) {
  auto message = [](double smoothing, bool copy) -> std::string {
    TrainOptions o = tiny_options();
    o.epochs = 1;
    o.label_smoothing = smoothing;
    o.model.copy = copy;
    try {
      train(kTiny, {}, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(trained)";
  };
  EXPECT_EQ(message(1.0, false), "--label-smoothing must be in [0, 1)");
  EXPECT_EQ(message(-0.1, false), "--label-smoothing must be in [0, 1)");
  EXPECT_EQ(message(0.1, true), "--label-smoothing cannot be combined with --copy");
  EXPECT_EQ(message(0.0, true), "(trained)");
  EXPECT_EQ(message(0.5, false), "(trained)");
}

// Augmentation: pairs of a pool drawn afresh every epoch.
TEST(Augmentation, AWholePoolTrainsAsThePairsAppendedToTheTrainingSet) {
  const std::span<const TrainingPair> first(kTiny.data(), 6), rest(kTiny.data() + 6, kTiny.size() - 6);
  for (std::size_t per_epoch : {std::size_t{0}, rest.size(), rest.size() + 5}) {
    TrainOptions o = tiny_options();
    o.augmentation = {rest, per_epoch};
    EXPECT_EQ(train(first, {}, o).to_bytes(), tiny_model().to_bytes()) << per_epoch;
  }
}

TEST(Augmentation, DrawsDifferentPairsEachEpochTheSameForTheSameSeed) {
  const std::span<const TrainingPair> first(kTiny.data(), 6), rest(kTiny.data() + 6, kTiny.size() - 6);
  TrainOptions o = tiny_options();
  o.augmentation = {rest, 2};
  std::set<int> batches;
  const Model drawn = train(first, {}, o, [&](const TrainingProgress& p) {
    if (!p.epoch_done) batches.insert(p.batches);
  });
  EXPECT_EQ(batches, (std::set<int>{4}));  // 6 + 2 examples an epoch, 2 a batch
  EXPECT_NE(drawn.metadata().find("\nexamples=8\ndrawn_per_epoch=2 of 4\n"), std::string::npos) << drawn.metadata();
  // Two pool pairs an epoch, yet over the epochs every one of the four is drawn and learned.
  EXPECT_DOUBLE_EQ(exact_match(drawn, kTiny), 1.0);
  EXPECT_EQ(train(first, {}, o).to_bytes(), drawn.to_bytes());
  o.seed = 8;
  EXPECT_NE(train(first, {}, o).to_bytes(), drawn.to_bytes());
}

TEST(Augmentation, TwoPairsEveryEpochLeaveTheOtherTwoUnlearned) {
  // The control for the test above: two of the four pool pairs, the same two every epoch.
  const std::span<const TrainingPair> first(kTiny.data(), 6), rest(kTiny.data() + 6, kTiny.size() - 6);
  TrainOptions o = tiny_options();
  o.augmentation = {rest.first(2), 0};
  const Model same_two = train(first, {}, o);
  EXPECT_DOUBLE_EQ(exact_match(same_two, rest.first(2)), 1.0);
  EXPECT_DOUBLE_EQ(exact_match(same_two, rest.last(2)), 0.0);
}

}  // namespace
}  // namespace nlbtc::nn
