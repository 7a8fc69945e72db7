// `nlbtc eval` and `nlbtc train --dev-split`: a model measured on a corpus,
// and the reproducible dev split.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "nlbtc/eval.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"

namespace nlbtc::eval {
namespace {

std::vector<std::string> whitespace_tokens(const std::string& text) {
  std::vector<std::string> tokens;
  std::istringstream in(text);
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
}

std::string normalized(const std::string& text) {
  std::string out;
  for (const std::string& t : whitespace_tokens(text)) out += (out.empty() ? "" : " ") + t;
  return out;
}

// Number of actions of a gold LF: the children of its top-level seq (1 for
// anything else), for the breakdown; corpus-agnostic.
int action_count(const std::string& lf) {
  const std::vector<std::string> tokens = whitespace_tokens(lf);
  if (tokens.size() < 2 || tokens[0] != "(" || tokens[1] != "seq") return 1;
  int depth = 0, children = 0;
  for (const std::string& t : tokens) {
    if (t == "(") {
      if (depth == 1) ++children;
      ++depth;
    } else if (t == ")") {
      --depth;
    }
  }
  return std::max(1, children);
}

// Gold length bucket for corpora that are not robot LFs: "1-10", "11-20", ...
int length_bucket(const std::string& lf) { return static_cast<int>((whitespace_tokens(lf).size() + 9) / 10); }

std::string percent(const ExactMatchReport::Hits& hits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%zu/%zu = %.1f%%", hits.right, hits.total,
                hits.total == 0 ? 0.0 : 100.0 * static_cast<double>(hits.right) / static_cast<double>(hits.total));
  return buffer;
}

void count(ExactMatchReport::Hits& hits, bool right) {
  hits.right += right;
  ++hits.total;
}

}  // namespace

bool compiles_under(const Schema& schema, const std::string& lf) {
  if (lf.empty()) return false;
  const SourceFile source("<prediction>", lf);
  DiagnosticList diagnostics(source);
  const ast::Program program = parse_lf(source, diagnostics);
  if (!diagnostics.has_errors()) validate(program, schema, diagnostics);
  return !diagnostics.has_errors();
}

Split dev_split(std::size_t count, double fraction, std::uint64_t seed) {
  // Fisher-Yates with unbiased draws, so the split is the same on every platform.
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> order(count);
  for (std::size_t i = 0; i < count; ++i) order[i] = i;
  for (std::size_t i = count; i > 1; --i) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % i;
    std::uint64_t x;
    do x = rng();
    while (x >= limit);
    std::swap(order[i - 1], order[x % i]);
  }
  const auto dev_size = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(count)));
  Split split;
  for (std::size_t i = 0; i < order.size(); ++i) (i < dev_size ? split.dev : split.train).push_back(order[i]);
  return split;
}

ExactMatchReport exact_match(const Corpus& corpus, const Schema& schema, const DecodeFn& decode, bool list_misses) {
  ExactMatchReport report;
  std::ostringstream misses;
  std::size_t gold_compiles = 0;
  for (const Example& e : corpus.examples) {
    const std::string predicted = decode(e.utterance);
    const std::string gold = normalized(e.logical_form);
    const bool hit = predicted == gold;
    count(report.overall, hit);
    count(report.by_actions[action_count(gold)], hit);
    count(report.by_length[length_bucket(gold)], hit);
    count(report.compiles, compiles_under(schema, predicted));
    gold_compiles += compiles_under(schema, gold);
    report.predictions[e.line] = predicted;
    if (!hit && list_misses) {
      misses << printable(corpus.name) << ":" << e.line << ": miss\n  utterance: " << printable(e.utterance)
             << "\n  gold:      " << printable(gold) << "\n  predicted: " << printable(predicted) << "\n";
    }
  }
  report.robot_corpus = gold_compiles > 0;
  report.misses = misses.str();
  return report;
}

std::string format_exact_match(const ExactMatchReport& report) {
  std::ostringstream out;
  out << report.misses;
  out << "exact match: " << percent(report.overall) << "\n";
  // A corpus in another meaning language (GeoQuery, ATIS, ...) has no
  // actions and nothing to compile: its breakdown is by gold length instead.
  if (report.robot_corpus) {
    out << "compiles under the schema: " << percent(report.compiles) << "\n";
    out << "by number of actions:\n";
    for (const auto& [actions, hits] : report.by_actions)
      out << "  " << actions << (actions == 1 ? " action:  " : " actions: ") << percent(hits) << "\n";
  } else {
    out << "compiles under the schema: not applicable (no gold form of this corpus is a robot LF)\n";
    out << "by gold length:\n";
    for (const auto& [bucket, hits] : report.by_length)
      out << "  " << (bucket == 0 ? 0 : bucket * 10 - 9) << "-" << bucket * 10 << " tokens: " << percent(hits) << "\n";
  }
  return out.str();
}

std::string predictions_by_line(const ExactMatchReport& report, int line_count) {
  std::string out;
  for (int line = 1; line <= line_count; ++line) {
    const auto it = report.predictions.find(line);
    if (it != report.predictions.end()) out += it->second;
    out += '\n';
  }
  return out;
}

}  // namespace nlbtc::eval
