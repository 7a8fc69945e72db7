// libFuzzer target for the output grammar a model learns from its corpus and
// keeps in its metadata (see README.md in this folder). The input is read two
// ways: as a corpus ("utterance<TAB>form" lines), whose learned grammar must
// survive to_string/parse unchanged and whose constraint must accept every one
// of its own forms token by token; and as a stored description, which either
// parses (and then round-trips) or is refused. Nothing may crash.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/nn.hpp"

namespace {

void check(bool condition) {
  if (!condition) __builtin_trap();
}

std::vector<nlbtc::nn::TrainingPair> corpus_of(std::string_view text) {
  std::vector<nlbtc::nn::TrainingPair> pairs;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    const std::string_view line = text.substr(0, end);
    if (const std::size_t tab = line.find('\t'); tab != std::string_view::npos)
      pairs.push_back({std::string(line.substr(0, tab)), std::string(line.substr(tab + 1))});
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return pairs;
}

void accepts_its_own_forms(const nlbtc::nn::OutputGrammar& grammar, const std::vector<nlbtc::nn::TrainingPair>& pairs) {
  std::vector<std::vector<std::string>> targets;
  for (const auto& pair : pairs) targets.push_back(nlbtc::nn::tokenize(pair.target));
  const nlbtc::nn::Vocabulary vocabulary = nlbtc::nn::Vocabulary::build(targets, 1);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto constraint = grammar.constraint(vocabulary, nlbtc::nn::tokenize(pairs[i].source));
    auto state = constraint->start();
    std::vector<std::uint8_t> allowed;
    for (const std::string& token : targets[i]) {
      allowed.assign(static_cast<std::size_t>(vocabulary.size()), 0);
      constraint->allow(*state, allowed);
      check(allowed[static_cast<std::size_t>(vocabulary.id(token))] == 1);
      constraint->advance(*state, vocabulary.id(token));
    }
    allowed.assign(static_cast<std::size_t>(vocabulary.size()), 0);
    constraint->allow(*state, allowed);
    check(allowed[nlbtc::nn::Vocabulary::kEnd] == 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<nlbtc::nn::TrainingPair> pairs = corpus_of(text);
  if (const auto grammar = nlbtc::nn::OutputGrammar::learn(pairs); grammar && !pairs.empty()) {
    const auto read = nlbtc::nn::OutputGrammar::parse(grammar->to_string());
    check(read && read->to_string() == grammar->to_string());
    accepts_its_own_forms(*grammar, pairs);
  }
  if (const auto described = nlbtc::nn::OutputGrammar::parse(text)) {
    const auto again = nlbtc::nn::OutputGrammar::parse(described->to_string());
    check(again && again->to_string() == described->to_string());
  }
  return 0;
}
