#include "nlbtc/frontend.hpp"

#include <algorithm>
#include <map>

#include "nlbtc/lf_tokens.hpp"
#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"
#include "nlbtc/text.hpp"
#include "control_words.hpp"

namespace nlbtc::frontend {
namespace {

SourceRange whole_line(const SourceFile& file, int line) {
  const auto length = static_cast<int>(file.line(line).size());
  return {{line, 1}, {line, std::max(length, 1) + 1}};
}

struct Command {
  int line = 0;
  text::Utterance utterance;
  // Control words (issue 11): the skeleton its clause groups go into; refused: an
  // error in them was reported.
  std::optional<control::Structure> control;
  bool refused = false;
};

bool is_count_token(const std::vector<std::string>& tokens, std::size_t k) {
  return k + 1 < tokens.size() && !tokens[k].empty() &&
         tokens[k].find_first_not_of("0123456789") == std::string::npos && tokens[k + 1] == "times";
}

// "yaw s0" with no unit word after the number: the seed says it that way only
// inside a longer command ("yaw s3 then ..."), and as a group of its own the
// model read it as roll (bare "roll s0" is the seed's commonest roll). The seed's
// commonest yaw and pitch are "yaw s0 units" / "pitch s0 units" (158 / 225), and
// "units" means what no unit means (the port's own), so the model reads that.
// Done here, on what the model reads, because the text stage's tokens are the
// seed's wording (its coverage test) and the value already knows it has no unit.
// The same for "yaw s0 degrees" (1 in the seed, against 194 "roll s0 degrees"):
// the retrained model read it as roll. The unit is already on the value, so the
// token only tells the model which axis; it reads the seed's commonest form.
void add_port_unit_to_bare_rotations(std::vector<std::string>& tokens) {
  for (std::size_t k = 0; k + 1 < tokens.size(); ++k) {
    if ((tokens[k] != "yaw" && tokens[k] != "pitch") || !lf::parse_placeholder(tokens[k + 1])) continue;
    const bool angle_word = k + 2 < tokens.size() && (tokens[k + 2] == "degrees" || tokens[k + 2] == "radians" ||
                                                      tokens[k + 2] == "degreess");
    if (angle_word) {
      tokens[k + 2] = "units";
    } else if (k + 2 >= tokens.size() || tokens[k + 2] != "units") {
      tokens.insert(tokens.begin() + static_cast<std::ptrdiff_t>(k + 2), "units");
    }
  }
}

// One clause group as the model reads it: its own placeholders s0, s1 ... and
// routines r0 ... in order of appearance, mapped back to the utterance's.
struct LocalGroup {
  std::vector<std::string> tokens;
  std::vector<int> value_of_local;    // local s<j> -> utterance value index
  std::vector<int> routine_of_local;  // local r<j> -> utterance routine index
  DecodeContext context;
};

LocalGroup localize(const text::Utterance& utterance, const text::ClauseGroup& group) {
  LocalGroup local;
  for (std::size_t k = group.begin; k < group.end; ++k) {
    std::string token = utterance.tokens[k];
    if (auto value = lf::parse_placeholder(token); value && *value < static_cast<int>(utterance.values.size())) {
      auto found = std::find(local.value_of_local.begin(), local.value_of_local.end(), *value);
      if (found == local.value_of_local.end()) {
        local.value_of_local.push_back(*value);
        const text::ExtractedValue& extracted = utterance.values[*value];
        local.context.value_is_number.push_back(std::holds_alternative<ast::Number>(extracted.value));
        local.context.value_is_measurement.push_back(std::holds_alternative<ast::Number>(extracted.value) &&
                                                     !extracted.unit.empty());
        found = local.value_of_local.end() - 1;
      }
      token = lf::placeholder_token(static_cast<int>(found - local.value_of_local.begin()));
    } else if (auto routine = lf::parse_routine(token);
               routine && *routine < static_cast<int>(utterance.routines.size())) {
      auto found = std::find(local.routine_of_local.begin(), local.routine_of_local.end(), *routine);
      if (found == local.routine_of_local.end()) {
        local.routine_of_local.push_back(*routine);
        found = local.routine_of_local.end() - 1;
      }
      token = lf::routine_token(static_cast<int>(found - local.routine_of_local.begin()));
    }
    local.tokens.push_back(std::move(token));
  }
  add_port_unit_to_bare_rotations(local.tokens);
  for (std::size_t k = 0; k < local.tokens.size(); ++k)
    if (is_count_token(local.tokens, k)) local.context.counts.push_back(std::stoll(local.tokens[k]));
  local.context.routines = static_cast<int>(local.routine_of_local.size());
  return local;
}

// The axis a direction parameter of the motion contract moves along.
std::string_view axis_of_direction(std::string_view direction) {
  if (direction == "forward" || direction == "back") return "x";
  if (direction == "left" || direction == "right") return "y";
  if (direction == "up" || direction == "down") return "z";
  if (direction == "turn_left" || direction == "turn_right") return "yaw";
  if (direction == "pitch_up" || direction == "pitch_down") return "pitch";
  if (direction == "roll_left" || direction == "roll_right") return "roll";
  return {};
}

bool is_axis_name(std::string_view name) {
  return name == "x" || name == "y" || name == "z" || name == "roll" || name == "pitch" || name == "yaw";
}

// The text stage read the direction of each number from the words ("dive 2"
// is down); the model only placed the number. So a Move parameter whose value
// came with a direction word becomes that direction parameter; when the
// command also named an axis, the axis stays unless it is the direction's own.
// A direction word whose sense is negative on any axis (the contract's FLU
// sign, which is also the plain reading of "back", "down", "right").
bool negative_sense(std::string_view direction) {
  return direction == "back" || direction == "down" || direction == "right" || direction == "turn_right";
}

void apply_directions(std::vector<std::string>& lf, text::Utterance& utterance) {
  for (std::size_t p = 1; p + 4 < lf.size(); ++p) {
    if (lf[p] != "lambda" || lf[p + 1] != "(") continue;
    const auto value = lf::parse_placeholder(lf[p + 4]);
    if (!value || *value >= static_cast<int>(utterance.values.size())) continue;
    text::ExtractedValue& extracted = utterance.values[*value];
    if (extracted.direction.empty() || !is_axis_name(lf[p - 1])) continue;
    if (!extracted.axis_named || lf[p - 1] == axis_of_direction(extracted.direction)) {
      lf[p - 1] = extracted.direction;
    } else if (auto* number = std::get_if<ast::Number>(&extracted.value); number && negative_sense(extracted.direction)) {
      // "move backwards 3 in the y direction": the named axis, the word's sign.
      number->value = -number->value;
      if (!number->spelling.empty() && number->spelling.front() == '-') {
        number->spelling.erase(0, 1);
      } else {
        number->spelling.insert(number->spelling.begin(), '-');
      }
    }
    extracted.direction.clear();  // applied once
  }
}

// "( seq A B )" -> "A B": the steps of one group, to be joined with the others.
std::vector<std::string> steps_of(const std::vector<std::string>& lf) {
  if (lf.size() >= 4 && lf[0] == "(" && lf[1] == "seq" && lf.back() == ")") {
    int depth = 0;
    for (std::size_t k = 0; k < lf.size(); ++k) {
      if (lf[k] == "(") ++depth;
      if (lf[k] == ")" && --depth == 0) {
        if (k + 1 == lf.size()) return std::vector<std::string>(lf.begin() + 2, lf.end() - 1);
        break;
      }
    }
  }
  return lf;
}

// Diagnostics about a decoded LF point into text the user never wrote, so they
// are moved onto the command's line and quote the LF instead.
void report_on_line(const DiagnosticList& from, const SourceFile& file, int line, const std::string& lf,
                    DiagnosticList& to) {
  // The decoded LF is a source of its own: a note points into it with a caret
  // under the part the finding is about, instead of pasting it into the message.
  const SourceFile decoded(file.name() + ":" + std::to_string(line) + " (logical form read from this command)", lf);
  for (const Diagnostic& d : from.all()) {
    switch (d.severity) {
      case Severity::Error: to.error(whole_line(file, line), d.message); break;
      case Severity::Warning: to.warning(whole_line(file, line), d.message); break;
      case Severity::Note: to.note(whole_line(file, line), d.message); break;
    }
    if (lf.empty() || d.severity == Severity::Note) continue;
    // The LF was parsed as if it stood on the command's line (ParseOptions.start).
    const bool on_line = d.range.begin.line == line && d.range.end.line == line;
    const SourceRange in_lf = on_line ? SourceRange{{1, d.range.begin.column}, {1, d.range.end.column}}
                                      : SourceRange{{1, 1}, {1, static_cast<int>(lf.size()) + 1}};
    to.note(decoded, in_lf, "here, in the logical form read from this command");
  }
}

SourceRange range_of(int line, text::ByteRange bytes) {
  const int begin = static_cast<int>(bytes.begin) + 1;
  const int end = std::max(static_cast<int>(bytes.end) + 1, begin + 1);
  return {{line, begin}, {line, end}};
}

text::ByteRange group_bytes(const text::Utterance& utterance, const text::ClauseGroup& group) {
  return {utterance.token_sources[group.begin].begin, utterance.token_sources[group.end - 1].end};
}


bool is_value_token(std::string_view token) {
  return lf::parse_placeholder(token) || lf::parse_routine(token) ||
         (!token.empty() && token.find_first_not_of("0123456789") == std::string::npos);
}

std::string quoted_list(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t k = 0; k < words.size(); ++k) {
    if (k > 0) out += k + 1 == words.size() ? " and " : ", ";
    out += '"' + words[k] + '"';
  }
  return out;
}

std::string action_list(const Schema& schema) {
  std::string out;
  for (const ActionSpec& action : schema.actions()) out += (out.empty() ? "" : ", ") + action.lf_name;
  return out;
}

// Only the tasks and cleaning the area take no value; a clause with no value
// and no word naming one of them ("pitch up", "dive", "find the") has nothing
// the model could place, and it answered with a task that looks right ("pitch
// up" -> gate).
bool lacks_what_its_action_needs(const text::Utterance& utterance, const text::ClauseGroup& group) {
  static constexpr std::string_view no_value_words[] = {"gate",  "goal",  "competition", "contest", "pool",
                                                        "win",   "clean", "wash",        "scrub",   "declutter",
                                                        "tidy"};
  for (std::size_t k = group.begin; k < group.end; ++k) {
    const std::string& token = utterance.tokens[k];
    if (lf::parse_placeholder(token) || lf::parse_routine(token)) return false;
    if (std::find(std::begin(no_value_words), std::end(no_value_words), token) != std::end(no_value_words))
      return false;
  }
  return true;
}

// "go forward 5 meters, 3 meters", "roll right 7 10 degrees": a measurement right after another one, with no
// verb, direction or axis of its own. The model gave it an axis of its choosing (a sideways move, a roll): a
// guess that looks right, so it is refused, and so is a number right after another ("move 3 4 in the z
// direction" rolled 3). The seed's "move s0 in the x direction and s1 in the y direction" names its axis; no
// utterance of the seed or the generated corpus has the refused shapes but five of the seed's mislabelled
// "move upwards s2 s2" lines. Returns the token of the measurement.
std::optional<std::size_t> measurement_without_motion(const text::Utterance& utterance, const text::ClauseGroup& group) {
  const std::vector<std::string>& tokens = utterance.tokens;
  for (std::size_t k = group.begin + 1; k < group.end; ++k) {
    const auto value = lf::parse_placeholder(tokens[k]);
    if (!value || *value >= static_cast<int>(utterance.values.size())) continue;
    const text::ExtractedValue& extracted = utterance.values[static_cast<std::size_t>(*value)];
    if (!std::holds_alternative<ast::Number>(extracted.value) || !extracted.direction.empty() || extracted.axis_named)
      continue;
    if (lf::parse_placeholder(tokens[k - 1])) return k;  // two numbers, one motion
    std::size_t before = k - 1;
    if (tokens[before] == "and" && before > group.begin) --before;
    if (!lf::parse_placeholder(tokens[before]) && !text::is_unit_token(tokens[before]) && tokens[before] != "direction")
      continue;
    std::size_t after = k + 1;
    if (after < group.end && text::is_unit_token(tokens[after])) ++after;
    if (after + 3 < group.end && tokens[after] == "in" && tokens[after + 1] == "the" && tokens[after + 3] == "direction")
      continue;  // "... and s1 in the y direction"
    return k;
  }
  return std::nullopt;
}

void report_measurement_without_motion(const text::Utterance& utterance, const text::ClauseGroup& group,
                                       std::size_t measurement, std::string_view line_text, int line,
                                       DiagnosticList& diagnostics) {
  text::ByteRange where = utterance.token_sources[measurement];
  const bool unit_follows = measurement + 1 < group.end && text::is_unit_token(utterance.tokens[measurement + 1]);
  if (unit_follows) where.end = std::max(where.end, utterance.token_sources[measurement + 1].end);
  const std::string said(line_text.substr(where.begin, where.end - where.begin));
  if (lf::parse_placeholder(utterance.tokens[measurement - 1])) {
    const text::ByteRange first = utterance.token_sources[measurement - 1];
    diagnostics.error(range_of(line, where), "\"" + said + "\" follows the number \"" +
                                                 std::string(line_text.substr(first.begin, first.end - first.begin)) +
                                                 "\" with nothing between: one motion takes one number (put \"then\" "
                                                 "and a verb between two)");
    return;
  }
  const bool angle = unit_follows && utterance.tokens[measurement + 1].rfind("degree", 0) == 0;
  diagnostics.error(range_of(line, where),
                    "\"" + said + "\" has no motion of its own (no verb, direction or axis): the robot would be "
                    "guessing which way; say it, for example \"then " + (angle ? "turn left " : "go left ") + said + "\"");
}

// Every word of a clause must be one the model was trained on (or a value)
// and some word must name an action (a verb of the seed's, or an action's LF
// name): otherwise the clause is refused instead of guessed. The model's
// vocabulary is the test because a word it never saw reaches it as <unk> and
// it answers with the nearest thing it knows ("make me a sandwich" -> gate).
bool check_group(const text::Utterance& utterance, const text::ClauseGroup& group, std::string_view line_text,
                 int line, const nn::Vocabulary& vocabulary, const Schema& schema, DiagnosticList& diagnostics) {
  const text::ByteRange bytes = group_bytes(utterance, group);
  const std::string clause(line_text.substr(bytes.begin, bytes.end - bytes.begin));
  std::vector<std::string> unplaced;
  std::size_t first_unplaced = group.end;
  bool has_action = false;
  for (std::size_t k = group.begin; k < group.end; ++k) {
    const std::string& token = utterance.tokens[k];
    if (is_value_token(token)) {
      if (lf::parse_routine(token)) has_action = true;
      continue;
    }
    if (text::is_action_verb(token) || schema.find_by_lf_name(token) != nullptr)
      has_action = true;
    if (!vocabulary.contains(token)) {
      const text::ByteRange source = utterance.token_sources[k];
      const std::string written(line_text.substr(source.begin, source.end - source.begin));
      if (std::find(unplaced.begin(), unplaced.end(), written) == unplaced.end()) unplaced.push_back(written);
      if (first_unplaced == group.end) first_unplaced = k;
    }
  }
  if (unplaced.empty() && has_action && !lacks_what_its_action_needs(utterance, group)) {
    const std::optional<std::size_t> measurement = measurement_without_motion(utterance, group);
    if (!measurement) return true;
    report_measurement_without_motion(utterance, group, *measurement, line_text, line, diagnostics);
    return false;
  }
  // "run patrol twice" with no line "patrol: ...".
  if (first_unplaced < group.end && first_unplaced > group.begin) {
    const std::string& verb = utterance.tokens[first_unplaced - 1];
    if (verb == "run" || verb == "do" || verb == "execute" || verb == "perform" || verb == "call") {
      const std::string& name = utterance.tokens[first_unplaced];
      diagnostics.error(range_of(line, utterance.token_sources[first_unplaced]),
                        "no routine named \"" + name + "\" is defined (define it on a line of its own: \"" + name +
                            ": ...\")");
      return false;
    }
  }
  // "surface", "dive", "go forward": a motion with no number. The robot only moves by distances and angles,
  // so say that, with the command in the form that works, rather than "could not place".
  const bool has_value = std::any_of(utterance.tokens.begin() + static_cast<std::ptrdiff_t>(group.begin),
                                     utterance.tokens.begin() + static_cast<std::ptrdiff_t>(group.end),
                                     [](const std::string& token) { return is_value_token(token); });
  // Only when nothing else is unknown: "go to the kitchen" is about "kitchen".
  const bool only_motion_unplaced = std::all_of(unplaced.begin(), unplaced.end(), [](const std::string& word) {
    std::string lower = word;
    for (char& c : lower)
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return text::motion_example(lower, lower).has_value();
  });
  for (std::size_t k = group.begin; k < group.end && !has_value && only_motion_unplaced; ++k) {
    const text::ByteRange source = utterance.token_sources[k];
    const std::string_view said = line_text.substr(source.begin, bytes.end - source.begin);
    const std::optional<std::string> example = text::motion_example(utterance.tokens[k], said);
    if (!example) continue;
    diagnostics.error(range_of(line, {source.begin, bytes.end}),
                      "\"" + std::string(said) + "\" needs how far: this robot moves by distances and turns by angles (for example \"" +
                          *example + "\")");
    return false;
  }
  std::string message = "cannot understand \"" + clause + "\": ";
  if (!unplaced.empty()) {
    message += "could not place " + quoted_list(unplaced);
    std::vector<std::string> candidates = text::action_verbs();
    for (const ActionSpec& action : schema.actions()) candidates.push_back(action.lf_name);
    std::vector<std::string> suggestions;
    for (const std::string& word : unplaced) {
      std::string lower = word;
      for (char& c : lower)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
      const std::string close = closest_name(lower, candidates);
      if (!close.empty() && close != lower && edit_distance(lower, close) <= (lower.size() >= 6 ? 2u : 1u))
        suggestions.push_back("\"" + word + "\" -> \"" + close + "\"");
    }
    if (!suggestions.empty()) {
      message += " (did you mean ";
      for (std::size_t k = 0; k < suggestions.size(); ++k) message += (k ? ", " : "") + suggestions[k];
      message += "?)";
    }
  } else if (has_action) {
    message += "it gives no number, object or words to act on (say how far or what, e.g. \"pitch up 10 degrees\", "
               "\"find the red buoy\")";
  } else {
    message += "no word of it names an action";
  }
  message += "; the actions this robot has are: " + action_list(schema);
  const text::ByteRange where = first_unplaced < group.end ? utterance.token_sources[first_unplaced] : bytes;
  diagnostics.error(range_of(line, where), std::move(message));
  return false;
}

}  // namespace

std::string decode_anonymized(std::string_view anonymized_utterance, const DecodeContext& context,
                              const nn::Model& model, const Schema& schema, const Options& options) {
  nn::DecodeOptions decode;
  decode.beam_size = options.beam;
  decode.n_best = 1;
  decode.max_length = options.max_length;
  if (options.constrained) decode.constraint = make_constraint(model.target_vocabulary(), schema, context);
  const std::vector<std::string> tokens = lf::split_lf_tokens(anonymized_utterance);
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
  const std::size_t first_diagnostic = diagnostics.all().size();
  std::vector<Command> commands;
  text::AnonymizeOptions text_options;
  std::vector<std::string>& routines = text_options.routines;
  const int lines = static_cast<int>(std::count(file.text().begin(), file.text().end(), '\n')) + 1;
  for (int line = 1; line <= lines; ++line) {
    const std::string_view text = file.line(line);
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || text[first] == '#') continue;
    text::AnonymizeResult result = text::anonymize(text);
    for (const text::TextError& note : result.notes)
      diagnostics.warning(range_of(line, {note.offset, note.offset + 1}), note.message);
    if (!result.ok()) {
      text::report(result.errors, line, diagnostics);
      continue;
    }
    if (result.utterance.tokens.empty()) {
      diagnostics.error(whole_line(file, line), "nothing to do in this command");
      continue;
    }
    if (result.utterance.label && control::is_control_label(*result.utterance.label)) result.utterance.label.reset();
    if (result.utterance.label) {
      if (std::find(routines.begin(), routines.end(), *result.utterance.label) != routines.end()) {
        const auto begin = static_cast<int>(result.utterance.label_source.begin) + 1;
        const auto end = static_cast<int>(result.utterance.label_source.end) + 1;
        diagnostics.error({{line, begin}, {line, end}}, "routine \"" + *result.utterance.label + "\" is defined twice");
        continue;
      }
      routines.push_back(*result.utterance.label);
    }
    commands.push_back(Command{line, std::move(result.utterance), std::nullopt, false});
  }
  for (Command& command : commands) {
    std::optional<std::string> label = command.utterance.label;
    command.utterance = text::anonymize(file.line(command.line), text_options).utterance;
    command.utterance.label = std::move(label);
    control::Result structure = control::structure(file.line(command.line), text_options);
    text::report(structure.errors, command.line, diagnostics);
    command.refused = !structure.errors.empty();
    if (structure.structure) {
      text::Utterance& leaves = structure.structure->utterance;  // keeps the line's routine label
      leaves.label = std::move(command.utterance.label);
      leaves.label_source = command.utterance.label_source;
      command.utterance = std::move(leaves);
      command.control = std::move(structure.structure);
    }
  }

  // Pass 2: each clause group decoded on its own (short inputs, re-anonymised),
  // the groups' steps joined into one sequence, then parsed and bound; one
  // failing line never stops the others.
  ast::Program program;
  std::map<int, std::string> lf_of_line;
  for (Command& command : commands) {
    text::Utterance& utterance = command.utterance;
    const std::string_view line_text = file.line(command.line);
    if (command.refused) continue;
    bool ok = !utterance.groups.empty() || command.control;  // "wait 5 seconds" has no clause
    if (!ok) diagnostics.error(whole_line(file, command.line), "nothing to do in this command");
    for (const text::ClauseGroup& group : utterance.groups)
      ok = check_group(utterance, group, line_text, command.line, model.source_vocabulary(), schema, diagnostics) && ok;
    if (!ok) continue;
    std::vector<std::vector<std::string>> steps;
    for (const text::ClauseGroup& group : utterance.groups) {
      const LocalGroup local = localize(utterance, group);
      const std::string lf = decode_anonymized(lf::join_lf_tokens(local.tokens), local.context, model, schema, options);
      if (lf.empty()) {
        const text::ByteRange bytes = group_bytes(utterance, group);
        diagnostics.error(range_of(command.line, bytes),
                          "could not read \"" + std::string(line_text.substr(bytes.begin, bytes.end - bytes.begin)) +
                              "\": no logical form fits the grammar, the schema and its values");
        ok = false;
        continue;
      }
      std::vector<std::string> lf_tokens = lf::split_lf_tokens(lf);
      for (std::string& token : lf_tokens) {
        if (auto value = lf::parse_placeholder(token); value && *value < static_cast<int>(local.value_of_local.size())) {
          token = lf::placeholder_token(local.value_of_local[*value]);
        } else if (auto lambda = lf::parse_lambda_var(token);
                   lambda && *lambda < static_cast<int>(local.value_of_local.size())) {
          token = lf::lambda_var_token(local.value_of_local[*lambda]);
        } else if (auto routine = lf::parse_routine(token);
                   routine && *routine < static_cast<int>(local.routine_of_local.size())) {
          token = utterance.routines[local.routine_of_local[*routine]].name;
        }
      }
      apply_directions(lf_tokens, utterance);
      steps.push_back(steps_of(lf_tokens));
    }
    if (!ok) continue;
    std::vector<std::string> joined{"(", "seq"};
    const std::size_t tail_from = utterance.repeat_tail ? utterance.repeat_tail->first_group : steps.size();
    for (std::size_t g = 0; g < steps.size() && g < tail_from; ++g) joined.insert(joined.end(), steps[g].begin(), steps[g].end());
    if (tail_from < steps.size()) {
      for (const char* word : {"(", "repeat"}) joined.emplace_back(word);
      joined.push_back(std::to_string(utterance.repeat_tail->count));
      for (const char* word : {"(", "seq"}) joined.emplace_back(word);
      for (std::size_t g = tail_from; g < steps.size(); ++g) joined.insert(joined.end(), steps[g].begin(), steps[g].end());
      joined.emplace_back(")");
      joined.emplace_back(")");
    }
    joined.emplace_back(")");
    if (command.control) joined = control::assemble(*command.control, steps);
    const std::string named_lf = lf::join_lf_tokens(joined);
    DiagnosticList local;
    SourceFile lf_source(file.name(), named_lf);
    ast::Program parsed = parse_lf(lf_source, local, ParseOptions{SourcePosition{command.line, 1}});
    if (!local.has_errors()) bind_placeholders(parsed, utterance.bound_values(), local);
    if (local.has_errors() || parsed.forms.size() != 1) {
      if (!local.has_errors()) local.error(whole_line(file, command.line), "expected exactly one logical form");
      report_on_line(local, file, command.line, named_lf, diagnostics);
      continue;
    }
    ast::Form form = std::move(parsed.forms.front());
    form.subtree_name = utterance.label;
    if (form.subtree_name) {
      const auto& label = utterance.label_source;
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
  diagnostics.order_by_line(first_diagnostic);  // the passes above each report over the whole file
  return program;
}

}  // namespace nlbtc::frontend
