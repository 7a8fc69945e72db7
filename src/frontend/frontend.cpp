#include "nlbtc/frontend.hpp"

#include <algorithm>
#include <map>

#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "nlbtc/text.hpp"

namespace nlbtc::frontend {
namespace {

std::vector<std::string> split_tokens(std::string_view text) { return nn::tokenize(text); }

// The stand-in "r<k>" the model reads instead of the k-th routine name.
std::string routine_token(int k) {
  std::string token(1, 'r');
  token += std::to_string(k);
  return token;
}

std::string join_tokens(const std::vector<std::string>& tokens) {
  std::string out;
  for (const std::string& token : tokens) {
    if (!out.empty()) out += ' ';
    out += token;
  }
  return out;
}

SourceRange whole_line(const SourceFile& file, int line) {
  const auto length = static_cast<int>(file.line(line).size());
  return {{line, 1}, {line, std::max(length, 1) + 1}};
}

struct Command {
  int line = 0;
  text::Utterance utterance;
};

DecodeContext context_of(const Command& command) {
  DecodeContext context;
  for (const text::ExtractedValue& value : command.utterance.values) {
    context.value_is_number.push_back(std::holds_alternative<ast::Number>(value.value));
  }
  for (const text::RepeatCount& count : command.utterance.counts) context.counts.push_back(count.count);
  context.routines = static_cast<int>(command.utterance.routines.size());
  return context;
}

// Diagnostics about a decoded LF point into text the user never wrote, so they
// are moved onto the command's line and quote the LF instead.
void report_on_line(const DiagnosticList& from, const SourceFile& file, int line, const std::string& lf,
                    DiagnosticList& to) {
  for (const Diagnostic& d : from.all()) {
    std::string message = d.message;
    if (!lf.empty()) message += " (in the logical form \"" + lf + "\" read from this command)";
    switch (d.severity) {
      case Severity::Error: to.error(whole_line(file, line), std::move(message)); break;
      case Severity::Warning: to.warning(whole_line(file, line), std::move(message)); break;
      case Severity::Note: to.note(whole_line(file, line), std::move(message)); break;
    }
  }
}

}  // namespace

std::string decode_anonymized(std::string_view anonymized_utterance, const DecodeContext& context,
                              const nn::Model& model, const Schema& schema, const Options& options) {
  nn::DecodeOptions decode;
  decode.beam_size = options.beam;
  decode.n_best = 1;
  decode.max_length = options.max_length;
  if (options.constrained) decode.constraint = make_constraint(model.target_vocabulary(), schema, context);
  const std::vector<std::string> tokens = split_tokens(anonymized_utterance);
  const std::vector<nn::Hypothesis> best = model.decode(tokens, decode);
  if (best.empty() || !best.front().complete) return {};
  return model.join(best.front());
}

ast::Program compile_commands(const SourceFile& file, const nn::Model& model, const Schema& schema,
                              const Options& options, DiagnosticList& diagnostics) {
  // Pass 1: the text stage on every line to learn the routine labels, so a
  // routine may be called before the line that defines it (BehaviorTree.CPP
  // does not care about order). Pass 2 reads each line again knowing them, so
  // their names reach the model as r0, r1, ... as it was trained.
  std::vector<Command> commands;
  text::AnonymizeOptions text_options;
  std::vector<std::string>& routines = text_options.routines;
  const int lines = static_cast<int>(std::count(file.text().begin(), file.text().end(), '\n')) + 1;
  for (int line = 1; line <= lines; ++line) {
    const std::string_view text = file.line(line);
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || text[first] == '#') continue;
    text::AnonymizeResult result = text::anonymize(text);
    if (!result.ok()) {
      text::report(result.errors, line, diagnostics);
      continue;
    }
    if (result.utterance.tokens.empty()) {
      diagnostics.error(whole_line(file, line), "nothing to do in this command");
      continue;
    }
    if (result.utterance.label) {
      if (std::find(routines.begin(), routines.end(), *result.utterance.label) != routines.end()) {
        const auto begin = static_cast<int>(result.utterance.label_source.begin) + 1;
        const auto end = static_cast<int>(result.utterance.label_source.end) + 1;
        diagnostics.error({{line, begin}, {line, end}}, "routine \"" + *result.utterance.label + "\" is defined twice");
        continue;
      }
      routines.push_back(*result.utterance.label);
    }
    commands.push_back(Command{line, std::move(result.utterance)});
  }
  for (Command& command : commands) {
    std::optional<std::string> label = command.utterance.label;
    command.utterance = text::anonymize(file.line(command.line), text_options).utterance;
    command.utterance.label = std::move(label);
  }

  // Pass 2: decode, parse, bind each command; one failing line never stops the others.
  ast::Program program;
  std::map<int, std::string> lf_of_line;
  for (Command& command : commands) {
    const std::string lf = decode_anonymized(join_tokens(command.utterance.tokens), context_of(command), model, schema, options);
    if (lf.empty()) {
      diagnostics.error(whole_line(file, command.line),
                        "could not read this command: no logical form fits the grammar, the schema and its values");
      continue;
    }
    std::vector<std::string> lf_tokens = split_tokens(lf);
    for (std::string& token : lf_tokens) {
      for (std::size_t k = 0; k < command.utterance.routines.size(); ++k) {
        if (token == routine_token(static_cast<int>(k))) token = command.utterance.routines[k].name;
      }
    }
    const std::string named_lf = join_tokens(lf_tokens);
    DiagnosticList local;
    SourceFile lf_source(file.name(), named_lf);
    ast::Program parsed = parse_lf(lf_source, local, ParseOptions{SourcePosition{command.line, 1}});
    if (!local.has_errors()) bind_placeholders(parsed, command.utterance.bound_values(), local);
    if (local.has_errors() || parsed.forms.size() != 1) {
      if (!local.has_errors()) local.error(whole_line(file, command.line), "expected exactly one logical form");
      report_on_line(local, file, command.line, named_lf, diagnostics);
      continue;
    }
    ast::Form form = std::move(parsed.forms.front());
    form.subtree_name = command.utterance.label;
    if (form.subtree_name) {
      const auto& label = command.utterance.label_source;
      form.name_range = {{command.line, static_cast<int>(label.begin) + 1}, {command.line, static_cast<int>(label.end) + 1}};
    }
    program.forms.push_back(std::move(form));
    lf_of_line[command.line] = named_lf;
  }

  // Validation sees the whole mission, so calls between routines are checked;
  // each finding goes back to the line whose LF it is about.
  DiagnosticList findings;
  if (!program.forms.empty()) validate_and_resolve(program, schema, findings);
  for (const Diagnostic& d : findings.all()) {
    DiagnosticList one;
    if (d.severity == Severity::Error) one.error(d.range, d.message);
    else if (d.severity == Severity::Warning) one.warning(d.range, d.message);
    else one.note(d.range, d.message);
    const auto found = lf_of_line.find(d.range.begin.line);
    report_on_line(one, file, d.range.begin.line, found == lf_of_line.end() ? std::string() : found->second, diagnostics);
  }
  return program;
}

}  // namespace nlbtc::frontend
