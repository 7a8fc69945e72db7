// libFuzzer target for the LF front end (see README.md in this folder).
// Besides "no crash, no sanitizer report" it checks two properties:
// - the file parser and the prefix analysis agree on whether the input's
//   whitespace tokens form a complete program;
// - the expected set is exact: appending any expected terminal keeps the
//   prefix viable, appending any other terminal makes it non-viable;
// - the incremental LfPrefixState, fed the tokens one by one, answers as the
//   full analysis does after every token.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/parser.hpp"

namespace {

using nlbtc::Terminal;

void check(bool condition) {
  if (!condition) __builtin_trap();
}

std::vector<std::string> split_whitespace(std::string_view text) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < text.size() && !(text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r')) ++i;
    if (i > start) tokens.emplace_back(text.substr(start, i - start));
  }
  return tokens;
}

// One spelling per terminal class (EndOfInput and Invalid have none).
constexpr std::array<std::pair<Terminal, std::string_view>, 15> kNamedSamples{{
    {Terminal::LParen, "("},         {Terminal::RParen, ")"},       {Terminal::Seq, "seq"},
    {Terminal::Fallback, "fallback"}, {Terminal::Repeat, "repeat"},  {Terminal::Retry, "retry"},
    {Terminal::SubTree, "subtree"},   {Terminal::Run, "run"},        {Terminal::Lambda, "lambda"},
    {Terminal::Identifier, "a"},      {Terminal::LambdaVar, "$0"},   {Terminal::Placeholder, "s0"},
    {Terminal::Integer, "1"},         {Terminal::Decimal, "1.5"},    {Terminal::String, "\"x\""},
}};

// ... and every control-node keyword.
const std::vector<std::pair<Terminal, std::string_view>> kSamples = [] {
  std::vector<std::pair<Terminal, std::string_view>> samples(kNamedSamples.begin(), kNamedSamples.end());
  for (const nlbtc::ControlNodeSpec& spec : nlbtc::kControlNodes) {
    samples.emplace_back(nlbtc::lf::control_terminal(spec), spec.keyword);
  }
  return samples;
}();

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  {
    const nlbtc::SourceFile source("fuzz.lf", text);
    nlbtc::DiagnosticList diagnostics;
    const nlbtc::ast::Program program = nlbtc::parse_lf(source, diagnostics);
    // The grammar needs at least one form, so an empty program is an error.
    check(!program.forms.empty() || diagnostics.has_errors());
    for (const nlbtc::Diagnostic& d : diagnostics.all()) {
      check(d.range.begin.line >= 1 && d.range.begin.column >= 1);
      check(d.range.end.line > d.range.begin.line ||
            (d.range.end.line == d.range.begin.line && d.range.end.column >= d.range.begin.column));
    }
    (void)nlbtc::render_all(diagnostics, source);
  }

  std::vector<std::string> tokens = split_whitespace(text);
  const nlbtc::PrefixAnalysis analysis = nlbtc::analyze_lf_prefix(tokens);

  {
    // Every prefix for short inputs (the full analysis is linear in the
    // prefix), the whole input for long ones.
    nlbtc::LfPrefixState state;
    const auto same = [](const nlbtc::PrefixAnalysis& a, const nlbtc::PrefixAnalysis& b) {
      return a.viable == b.viable && a.expected == b.expected;
    };
    for (std::size_t n = 0; n < tokens.size(); ++n) {
      if (tokens.size() <= 64) check(same(state.analysis(), nlbtc::analyze_lf_prefix(std::span(tokens).first(n))));
      state.push(tokens[n]);
    }
    check(same(state.analysis(), analysis));
    for (const auto& [terminal, spelling] : kSamples) {
      (void)spelling;
      check(state.expects(terminal) == (std::find(analysis.expected.begin(), analysis.expected.end(), terminal) !=
                                        analysis.expected.end()));
    }
  }
  check(std::is_sorted(analysis.expected.begin(), analysis.expected.end()));
  check(analysis.viable || analysis.expected.empty());

  const bool tokens_valid = std::all_of(tokens.begin(), tokens.end(), [](const std::string& token) {
    return nlbtc::classify_lf_token(token) != Terminal::Invalid;
  });
  if (!tokens_valid) {
    check(!analysis.viable);
    return 0;
  }

  std::string joined;
  for (const std::string& token : tokens) (joined += token) += ' ';
  const nlbtc::SourceFile joined_source("joined.lf", joined);
  nlbtc::DiagnosticList joined_diagnostics;
  (void)nlbtc::parse_lf(joined_source, joined_diagnostics);
  const bool complete = analysis.viable && std::find(analysis.expected.begin(), analysis.expected.end(),
                                                     Terminal::EndOfInput) != analysis.expected.end();
  check(complete == !joined_diagnostics.has_errors());

  if (!analysis.viable || tokens.size() > 64) return 0;
  for (const auto& [terminal, spelling] : kSamples) {
    tokens.emplace_back(spelling);
    const bool expected = std::find(analysis.expected.begin(), analysis.expected.end(), terminal) !=
                          analysis.expected.end();
    check(nlbtc::analyze_lf_prefix(tokens).viable == expected);
    tokens.pop_back();
  }
  return 0;
}
