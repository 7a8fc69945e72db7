// Interpolated Witten-Bell n-grams written in ARPA back-off form.
//
// Witten-Bell because the LM text is small and generated: Kneser-Ney's
// continuation counts assume natural text and its discounts need count-of-counts
// that sampling distorts; Witten-Bell only needs, per history, how often it was
// seen and how many different words followed it.
//
//   P(w | h) = (c(h w) + T(h) P(w | h')) / (c(h) + T(h))      h' = h without its first word
//
// For a seen (h, w) this is what ARPA stores; the back-off weight of h that
// turns ARPA's back-off into the same interpolation is exactly
// T(h) / (c(h) + T(h)) (the mass the interpolation gives to the lower order).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "nlbtc/speech_model.hpp"

namespace nlbtc::speech {
namespace {

using Gram = std::vector<int>;

struct HistoryStats {
  double total = 0;  // c(h)
  double types = 0;  // T(h)
};

std::string format_log(double probability) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6f", probability <= 0 ? -99.0 : std::log10(probability));
  return buffer;
}

}  // namespace

std::string witten_bell_arpa(const std::vector<WeightedSentence>& sentences, int order) {
  if (order < 1 || order > 4) throw std::invalid_argument("n-gram order must be 1 to 4");
  // Word ids in lexical order, so that ordered maps of ids list n-grams sorted by their words.
  std::set<std::string> vocabulary = {"<s>", "</s>"};
  for (const WeightedSentence& s : sentences) vocabulary.insert(s.words.begin(), s.words.end());
  const std::vector<std::string> words(vocabulary.begin(), vocabulary.end());
  std::unordered_map<std::string, int> id;
  for (std::size_t i = 0; i < words.size(); ++i) id[words[i]] = static_cast<int>(i);
  const int start = id["<s>"];

  // counts[n-1][gram]: how often gram (n words) was seen with its last word predicted.
  std::vector<std::map<Gram, double>> counts(static_cast<std::size_t>(order));
  for (const WeightedSentence& s : sentences) {
    Gram tokens = {start};
    for (const std::string& w : s.words) tokens.push_back(id[w]);
    tokens.push_back(id["</s>"]);
    for (std::size_t i = 1; i < tokens.size(); ++i) {
      for (int n = 1; n <= order && static_cast<std::size_t>(n) <= i + 1; ++n) {
        counts[static_cast<std::size_t>(n - 1)][Gram(tokens.begin() + static_cast<long>(i) - (n - 1),
                                                    tokens.begin() + static_cast<long>(i) + 1)] += s.count;
      }
    }
  }

  // History statistics for every order >= 2.
  std::vector<std::map<Gram, HistoryStats>> histories(static_cast<std::size_t>(order));
  for (int n = 2; n <= order; ++n) {
    for (const auto& [gram, c] : counts[static_cast<std::size_t>(n - 1)]) {
      HistoryStats& h = histories[static_cast<std::size_t>(n - 1)][Gram(gram.begin(), gram.end() - 1)];
      h.total += c;
      h.types += 1;
    }
  }

  // Interpolated probabilities, lowest order first (each needs the one below).
  std::vector<std::map<Gram, double>> probability(static_cast<std::size_t>(order));
  {
    double total = 0;
    for (const auto& [gram, c] : counts[0]) total += c;
    const double types = static_cast<double>(counts[0].size());
    const double uniform = 1.0 / types;
    for (const auto& [gram, c] : counts[0]) probability[0][gram] = (c + types * uniform) / (total + types);
  }
  for (int n = 2; n <= order; ++n) {
    const auto& lower = probability[static_cast<std::size_t>(n - 2)];
    for (const auto& [gram, c] : counts[static_cast<std::size_t>(n - 1)]) {
      const HistoryStats& h = histories[static_cast<std::size_t>(n - 1)].at(Gram(gram.begin(), gram.end() - 1));
      const double backoff = lower.at(Gram(gram.begin() + 1, gram.end()));
      probability[static_cast<std::size_t>(n - 1)][gram] = (c + h.types * backoff) / (h.total + h.types);
    }
  }

  std::string out = "\\data\\\n";
  const std::size_t unigrams = probability[0].size() + (probability[0].count({start}) ? 0 : 1);
  for (int n = 1; n <= order; ++n) {
    const std::size_t size = n == 1 ? unigrams : probability[static_cast<std::size_t>(n - 1)].size();
    out += "ngram " + std::to_string(n) + "=" + std::to_string(size) + "\n";
  }
  for (int n = 1; n <= order; ++n) {
    out += "\n\\" + std::to_string(n) + "-grams:\n";
    std::map<Gram, double>& grams = probability[static_cast<std::size_t>(n - 1)];
    if (n == 1) grams.emplace(Gram{start}, 0.0);  // <s> is never predicted: log10 0 -> -99
    for (const auto& [gram, p] : grams) {
      out += format_log(p) + "\t";
      for (std::size_t i = 0; i < gram.size(); ++i) out += (i ? " " : "") + words[static_cast<std::size_t>(gram[i])];
      if (n < order) {
        const auto& next = histories[static_cast<std::size_t>(n)];
        const auto found = next.find(gram);
        if (found != next.end()) out += "\t" + format_log(found->second.types / (found->second.total + found->second.types));
      }
      out += "\n";
    }
  }
  out += "\n\\end\\\n";
  return out;
}

}  // namespace nlbtc::speech
