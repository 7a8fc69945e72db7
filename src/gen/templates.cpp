// Reader of the phrase-template file (format: data/templates/constructs.txt).
#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "nlbtc/gen.hpp"
#include "sexpr.hpp"

namespace nlbtc::gen {
namespace {

struct Token {
  std::string_view text;
  std::size_t offset = 0;  // byte offset in the line
};

std::vector<Token> split_words(std::string_view line, std::size_t begin, std::size_t end) {
  std::vector<Token> tokens;
  std::size_t i = begin;
  while (i < end) {
    while (i < end && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < end && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) tokens.push_back({line.substr(start, i - start), start});
  }
  return tokens;
}

bool is_lower_word(std::string_view word) {
  return !word.empty() && std::all_of(word.begin(), word.end(), [](char c) { return c >= 'a' && c <= 'z'; });
}

// GCC 12 flags `"literal" + std::string(...)` at -O3 with a false -Wrestrict,
// so messages are assembled by appending.
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view part : parts) out.append(part);
  return out;
}

std::string quoted(std::string_view text) { return cat({"'", text, "'"}); }

// unit := name | kind "(" unit ("," unit)* ")", kind one of seq fallback repeat retry;
// the whole key must be a construct (not seq, not a bare name).
bool read_unit(std::string_view text, std::size_t& pos, bool must_be_construct) {
  const std::size_t start = pos;
  while (pos < text.size() && text[pos] >= 'a' && text[pos] <= 'z') ++pos;
  const std::string_view name = text.substr(start, pos - start);
  if (name.empty()) return false;
  if (pos >= text.size() || text[pos] != '(') return !must_be_construct;
  if (name != "seq" && name != "fallback" && name != "repeat" && name != "retry") return false;
  if (must_be_construct && name == "seq") return false;
  do {
    ++pos;  // '(' or ','
    if (!read_unit(text, pos, false)) return false;
  } while (pos < text.size() && text[pos] == ',');
  if (pos >= text.size() || text[pos] != ')') return false;
  ++pos;
  return true;
}

bool is_combination_key(std::string_view text) {
  std::size_t pos = 0;
  return read_unit(text, pos, true) && pos == text.size();
}

class TemplateReader {
 public:
  TemplateReader(const SourceFile& source, DiagnosticList& diagnostics)
      : source_(source), diagnostics_(diagnostics) {}

  std::optional<TemplateSet> read() {
    const std::size_t errors_before = diagnostics_.error_count();
    const std::string& text = source_.text();
    const int line_count = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
    for (int line_number = 1; line_number <= line_count; ++line_number) {
      std::string_view line = source_.line(line_number);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      read_line(line_number, line);
    }
    const SourceRange file_start{{1, 1}, {1, 1}};
    if (set_.separators.empty()) diagnostics_.error(file_start, "the file has no 'separators:' list");
    if (set_.joins.empty()) diagnostics_.error(file_start, "the file has no 'joins:' list");
    if (set_.verbs.empty()) diagnostics_.error(file_start, "the file has no 'verbs:' list");
    for (Split split : {Split::Train, Split::Heldout}) {
      const bool any = std::any_of(set_.phrases.begin(), set_.phrases.end(),
                                   [&](const PhraseTemplate& p) { return p.split == split; });
      if (!any) {
        diagnostics_.error(file_start, cat({"the file has no ", split == Split::Train ? "'train'" : "'heldout'", " phrase"}));
      }
    }
    if (diagnostics_.error_count() > errors_before) return std::nullopt;
    return std::move(set_);
  }

 private:
  SourceRange range(int line, std::size_t offset, std::size_t length) const {
    return {{line, static_cast<int>(offset) + 1}, {line, static_cast<int>(offset + std::max<std::size_t>(length, 1)) + 1}};
  }
  SourceRange range(int line, const Token& token) const { return range(line, token.offset, token.text.size()); }

  void read_line(int line_number, std::string_view line) {
    const std::vector<Token> all = split_words(line, 0, line.size());
    if (all.empty() || all.front().text.front() == '#') return;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) {
      diagnostics_.error(range(line_number, all.front()),
                         "expected 'KIND SPLIT: pattern' or 'LIST: item | item', found no ':'");
      return;
    }
    const std::vector<Token> head = split_words(line, 0, colon);
    if (head.empty()) {
      diagnostics_.error(range(line_number, colon, 1), "expected a keyword before ':'");
      return;
    }
    const std::string_view keyword = head.front().text;
    if (keyword == "separators" || keyword == "joins" || keyword == "verbs" || keyword == "train-combinations" ||
        keyword == "heldout-combinations") {
      if (head.size() > 1) {
        diagnostics_.error(range(line_number, head[1]), cat({"expected ':' after ", quoted(keyword), ", found ", quoted(head[1].text)}));
        return;
      }
      read_list(line_number, line, colon + 1, keyword);
      return;
    }
    if (keyword == "clause") {
      if (head.size() > 1) {
        diagnostics_.error(range(line_number, head[1]), cat({"expected ':' after 'clause', found ", quoted(head[1].text)}));
        return;
      }
      read_clause(line_number, line, colon + 1);
      return;
    }
    ConstructKind kind{};
    if (keyword == "fallback") {
      kind = ConstructKind::Fallback;
    } else if (keyword == "repeat") {
      kind = ConstructKind::Repeat;
    } else if (keyword == "retry") {
      kind = ConstructKind::Retry;
    } else if (keyword == "run") {
      kind = ConstructKind::Run;
    } else {
      diagnostics_.error(range(line_number, head.front()),
                         cat({"unknown keyword ", quoted(keyword),
                              "; expected fallback, repeat, retry, run, clause, separators, joins, verbs, "
                              "train-combinations or heldout-combinations"}));
      return;
    }
    if (head.size() < 2) {
      diagnostics_.error(range(line_number, colon, 1),
                         cat({"expected 'train' or 'heldout' after ", quoted(keyword), ", found ':'"}));
      return;
    }
    Split split{};
    if (head[1].text == "train") {
      split = Split::Train;
    } else if (head[1].text == "heldout") {
      split = Split::Heldout;
    } else {
      diagnostics_.error(range(line_number, head[1]), cat({"expected 'train' or 'heldout' after ", quoted(keyword), ", found ",
                                                               quoted(head[1].text)}));
      return;
    }
    if (head.size() > 2) {
      diagnostics_.error(range(line_number, head[2]), cat({"expected ':' after ", quoted(head[1].text), ", found ", quoted(head[2].text)}));
      return;
    }
    read_phrase(line_number, line, colon + 1, kind, split);
  }

  // clause: move s0 in the x direction => ( move ( x lambda ( $0 ( s0 ) ) ) )
  // The words are lower-case words and placeholders s0, s1 ... numbered in
  // order; the step is one action whose placeholders are exactly those.
  void read_clause(int line_number, std::string_view line, std::size_t begin) {
    const std::size_t arrow = line.find("=>", begin);
    if (arrow == std::string_view::npos) {
      diagnostics_.error(range(line_number, begin, 1), "expected 'clause: WORDS => STEP', found no '=>'");
      return;
    }
    const std::vector<Token> words = split_words(line, begin, arrow);
    const std::vector<Token> step = split_words(line, arrow + 2, line.size());
    if (words.empty()) {
      diagnostics_.error(range(line_number, arrow, 2), "expected the clause's words before '=>'");
      return;
    }
    SeedClause clause;
    clause.seed_line = line_number;
    for (const Token& word : words) {
      const int k = detail::placeholder_index(word.text, 's');
      if (k >= 0 && k != clause.placeholder_count) {
        diagnostics_.error(range(line_number, word),
                           cat({"expected placeholder s", std::to_string(clause.placeholder_count), ", found ",
                                quoted(word.text), " (number them in order)"}));
        return;
      }
      if (k < 0 && !is_lower_word(word.text)) {
        diagnostics_.error(range(line_number, word), cat({"expected a lower-case word or s<k>, found ", quoted(word.text)}));
        return;
      }
      if (k >= 0) ++clause.placeholder_count;
      clause.words.emplace_back(word.text);
    }
    std::string lf;
    for (const Token& token : step) {
      if (!lf.empty()) lf.push_back(' ');
      lf.append(token.text);
      clause.step_lf.emplace_back(token.text);
    }
    const std::optional<detail::Sexpr> root = detail::parse_sexpr(lf);
    if (!root || !root->is_list || root->items.empty() || root->items[0].is_list || !is_lower_word(root->items[0].atom)) {
      diagnostics_.error(range(line_number, arrow + 2, line.size() - arrow - 2),
                         "expected one action step such as '( move ( x lambda ( $0 ( s0 ) ) ) )'");
      return;
    }
    clause.action = root->items[0].atom;
    int used = 0;
    for (const std::string& token : clause.step_lf)
      if (detail::placeholder_index(token, 's') >= 0) ++used;
    if (used != clause.placeholder_count) {
      diagnostics_.error(range(line_number, arrow + 2, line.size() - arrow - 2),
                         cat({"the step uses ", std::to_string(used), " placeholders, the words have ",
                              std::to_string(clause.placeholder_count)}));
      return;
    }
    set_.clauses.push_back(std::move(clause));
  }

  void read_list(int line_number, std::string_view line, std::size_t begin, std::string_view keyword) {
    std::size_t item_begin = begin;
    while (item_begin <= line.size()) {
      std::size_t bar = line.find('|', item_begin);
      if (bar == std::string_view::npos) bar = line.size();
      const std::vector<Token> words = split_words(line, item_begin, bar);
      if (words.empty()) {
        diagnostics_.error(range(line_number, std::min(bar, line.size() > 0 ? line.size() - 1 : 0), 1),
                           cat({"empty item in the ", quoted(keyword), " list"}));
      } else if (keyword == "train-combinations" || keyword == "heldout-combinations") {
        if (words.size() > 1 || !is_combination_key(words.front().text)) {
          diagnostics_.error(range(line_number, words.size() > 1 ? words[1] : words.front()),
                             cat({"expected one combination like fallback(find,gate) or repeat(seq(say,flatten)), "
                                  "found ",
                                  quoted(words.size() > 1 ? words[1].text : words.front().text)}));
        } else {
          const bool train = keyword == "train-combinations";
          const std::string key(words.front().text);
          const auto [it, inserted] = combination_lines_.emplace(key, std::make_pair(line_number, train));
          if (!inserted) {
            diagnostics_.error(range(line_number, words.front()),
                               cat({"combination ", quoted(key), " is already listed at line ",
                                    std::to_string(it->second.first),
                                    it->second.second == train ? "" : " in the other split"}));
          } else {
            (train ? set_.train_combinations : set_.heldout_combinations).push_back(key);
          }
        }
      } else {
        bool good = true;
        for (const Token& word : words) {
          if (!is_lower_word(word.text)) {
            diagnostics_.error(range(line_number, word), cat({"list items are lower-case words (a-z), found ", quoted(word.text)}));
            good = false;
          }
        }
        if (keyword == "verbs" && words.size() > 1) {
          diagnostics_.error(range(line_number, words[1]), cat({"a verb is a single word, found a second word ", quoted(words[1].text)}));
          good = false;
        }
        if (good) {
          std::vector<std::string> item;
          for (const Token& word : words) item.emplace_back(word.text);
          if (keyword == "verbs") {
            set_.verbs.push_back(item.front());
          } else if (keyword == "joins") {
            set_.joins.push_back(std::move(item));
          } else {
            set_.separators.push_back(std::move(item));
          }
        }
      }
      item_begin = bar + 1;
    }
  }

  void read_phrase(int line_number, std::string_view line, std::size_t begin, ConstructKind kind, Split split) {
    const std::vector<Token> tokens = split_words(line, begin, line.size());
    if (tokens.empty()) {
      diagnostics_.error(range(line_number, begin > 0 ? begin - 1 : 0, 1), "expected a pattern after ':'");
      return;
    }
    PhraseTemplate phrase;
    phrase.kind = kind;
    phrase.split = split;
    phrase.line = line_number;
    const std::size_t errors_before = diagnostics_.error_count();
    std::map<std::string, const Token*> slots_seen;
    int steps_seen = 0;  // {A} {B} {C} must come in this order
    bool order_reported = false;
    bool has_word = false;
    const Token* previous_unit = nullptr;  // last step-like slot, to forbid "{A} {B}"
    for (const Token& token : tokens) {
      TemplatePiece piece;
      const std::string_view t = token.text;
      if (t.find('{') != std::string_view::npos || t.find('}') != std::string_view::npos) {
        if (t.size() < 3 || t.front() != '{' || t.back() != '}') {
          diagnostics_.error(range(line_number, token), cat({"malformed slot ", quoted(t), "; a slot is a whole word: {A} {B} {C} {STEPS} {N} {R}"}));
          continue;
        }
        const std::string_view name = t.substr(1, t.size() - 2);
        if (name == "A" || name == "B" || name == "C") {
          piece.kind = TemplatePiece::Kind::Step;
          piece.step = name[0] - 'A';
          if (piece.step != steps_seen && !slots_seen.count(std::string(name)) && !order_reported) {
            diagnostics_.error(range(line_number, token),
                               cat({"slot ", quoted(t), " comes before {", std::string(1, char('A' + steps_seen)),
                                    "}; step slots appear in the order {A} {B} {C}"}));
            order_reported = true;
          }
          steps_seen = std::max(steps_seen, piece.step + 1);
        } else if (name == "STEPS") {
          piece.kind = TemplatePiece::Kind::Steps;
        } else if (name == "N") {
          piece.kind = TemplatePiece::Kind::Count;
        } else if (name == "R") {
          piece.kind = TemplatePiece::Kind::Routine;
        } else {
          diagnostics_.error(range(line_number, token),
                             cat({"unknown slot ", quoted(t), "; expected {A} {B} {C} {STEPS} {N} or {R}"}));
          continue;
        }
        if (!slots_seen.emplace(std::string(name), &token).second) {
          diagnostics_.error(range(line_number, token), cat({"slot ", quoted(t), " appears twice"}));
          continue;
        }
        if (piece.kind != TemplatePiece::Kind::Count) {
          if (previous_unit != nullptr) {
            diagnostics_.error(range(line_number, token), cat({"slots ", quoted(previous_unit->text), " and ", quoted(t), " need words between them"}));
          }
          previous_unit = &token;
        }
      } else if (is_lower_word(t)) {
        piece.word = std::string(t);
        has_word = true;
        previous_unit = nullptr;
      } else {
        diagnostics_.error(range(line_number, token),
                           cat({"pattern words are lower-case letters (a-z) or slots, found ", quoted(t)}));
        continue;
      }
      phrase.pieces.push_back(std::move(piece));
    }
    // Slot rules only make sense once every slot was read; a bad slot already said why.
    if (diagnostics_.error_count() == errors_before) check_slots(line_number, tokens, kind, slots_seen);
    if (!has_word) diagnostics_.error(range(line_number, tokens.front()), "a pattern needs at least one word");
    if (diagnostics_.error_count() > errors_before) return;

    const std::size_t text_begin = tokens.front().offset;
    const std::size_t text_end = tokens.back().offset + tokens.back().text.size();
    // Normalise inner spacing so "a  b" and "a b" count as the same phrase.
    std::string normalised;
    for (const Token& token : tokens) {
      if (!normalised.empty()) normalised += ' ';
      normalised += token.text;
    }
    phrase.text = normalised;
    const auto last = phrase.pieces.back().kind;
    phrase.ends_utterance = (kind == ConstructKind::Repeat || kind == ConstructKind::Retry) &&
                            (last == TemplatePiece::Kind::Step || last == TemplatePiece::Kind::Steps);

    const std::string key = cat({std::to_string(static_cast<int>(kind)), ":", normalised});
    const auto [it, inserted] = first_line_.emplace(key, std::make_pair(line_number, split));
    if (!inserted) {
      const SourceRange where = range(line_number, text_begin, text_end - text_begin);
      if (it->second.second != split) {
        diagnostics_.error(where, cat({"phrase is both 'train' and 'heldout' (other at line ", std::to_string(it->second.first),
                                       "); a held-out phrase must never be trained on"}));
      } else {
        diagnostics_.error(where, cat({"duplicate phrase (first at line ", std::to_string(it->second.first), ")"}));
      }
      return;
    }
    set_.phrases.push_back(std::move(phrase));
  }

  void check_slots(int line_number, const std::vector<Token>& tokens, ConstructKind kind,
                   const std::map<std::string, const Token*>& slots) {
    const auto has = [&](const char* name) { return slots.count(name) > 0; };
    const auto forbid = [&](const char* name, const char* why) {
      const auto it = slots.find(name);
      if (it != slots.end()) diagnostics_.error(range(line_number, *it->second), why);
    };
    const SourceRange whole = range(line_number, tokens.front().offset,
                                    tokens.back().offset + tokens.back().text.size() - tokens.front().offset);
    switch (kind) {
      case ConstructKind::Fallback:
        forbid("N", "a fallback phrase has no count {N}");
        forbid("STEPS", "a fallback phrase takes single steps {A} {B} {C}, not {STEPS}");
        forbid("R", "a fallback phrase takes steps {A} {B} {C}; a routine call fills a step slot by itself");
        if (!has("A") || !has("B")) diagnostics_.error(whole, "a fallback phrase needs the slots {A} and {B}");
        break;
      case ConstructKind::Repeat:
      case ConstructKind::Retry: {
        const char* what = kind == ConstructKind::Repeat ? "a repeat phrase" : "a retry phrase";
        if (!has("N")) diagnostics_.error(whole, cat({what, " needs a count {N}"}));
        forbid("B", "only one body slot is allowed: {A}, {STEPS} or {R}");
        forbid("C", "only one body slot is allowed: {A}, {STEPS} or {R}");
        const int bodies = int(has("A")) + int(has("STEPS")) + int(has("R"));
        if (bodies != 1) {
          diagnostics_.error(whole, cat({what, " needs exactly one body slot: {A}, {STEPS} or {R}"}));
        }
        break;
      }
      case ConstructKind::Run:
        forbid("A", "a run phrase has only the routine slot {R}");
        forbid("B", "a run phrase has only the routine slot {R}");
        forbid("C", "a run phrase has only the routine slot {R}");
        forbid("STEPS", "a run phrase has only the routine slot {R}");
        forbid("N", "a run phrase has no count; write it as 'repeat train: run {R} {N} times'");
        if (!has("R")) diagnostics_.error(whole, "a run phrase needs the routine slot {R}");
        break;
    }
  }

  const SourceFile& source_;
  DiagnosticList& diagnostics_;
  TemplateSet set_;
  std::map<std::string, std::pair<int, Split>> first_line_;
  std::map<std::string, std::pair<int, bool>> combination_lines_;  // key -> line, listed as train
};

}  // namespace

std::optional<TemplateSet> parse_templates(const SourceFile& source, DiagnosticList& diagnostics) {
  return TemplateReader(source, diagnostics).read();
}

}  // namespace nlbtc::gen
