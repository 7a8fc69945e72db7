// The shape of a corpus's logical forms, learned from its training targets,
// and the decoding constraint that keeps every hypothesis inside it.
#include <algorithm>
#include <charconv>
#include <sstream>

#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

using Head = OutputGrammar::Head;
using Rules = OutputGrammar::Rules;
constexpr std::string_view kOpen = "(", kClose = ")", kLambda = "lambda";

// "$0", "$12": one spelling per number ("$01" is not a variable), so a number has one token.
bool is_variable(std::string_view token) {
  if (token.size() < 2 || token.size() > 6 || token[0] != '$' || (token[1] == '0' && token.size() > 2)) return false;
  return std::all_of(token.begin() + 1, token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

int variable_number(std::string_view token) {
  int n = -1;
  std::from_chars(token.data() + 1, token.data() + token.size(), n);
  return n;
}

void record_arity(Head& head, int arity) {
  if (head.min_arity < 0 || arity < head.min_arity) head.min_arity = arity;
  head.max_arity = std::max(head.max_arity, arity);
}

// Reads one target, recording what it sees in the rules; false when the
// tokens are not one well-formed s-expression.
class Learner {
 public:
  Learner(Rules& rules, std::span<const std::string> tokens) : rules_(rules), tokens_(tokens) {}

  bool target() {
    std::uint8_t kind = 0;
    if (!expression(kind)) return false;
    rules_.top_kinds |= kind;
    return at_ == tokens_.size();
  }

 private:
  bool expression(std::uint8_t& kind) {
    if (at_ >= tokens_.size()) return false;
    const std::string& token = tokens_[at_++];
    if (token == kClose || token == kLambda || is_special(token)) return false;
    if (token != kOpen) {
      if (is_variable(token)) {
        kind = OutputGrammar::kVariable;
        if (std::find(bound_.begin(), bound_.end(), variable_number(token)) == bound_.end())
          rules_.variables_bound = false;
      } else {
        kind = OutputGrammar::kConstant;
        rules_.constants.insert(token);
      }
      return true;
    }
    if (at_ >= tokens_.size()) return false;
    const std::string& head = tokens_[at_++];
    if (head == kOpen || head == kClose || is_variable(head) || is_special(head)) return false;
    Head* rule = nullptr;
    if (head == kLambda) {
      kind = OutputGrammar::kLambdaTerm;
      if (at_ >= tokens_.size() || !is_variable(tokens_[at_])) return false;
      const int number = variable_number(tokens_[at_++]);
      if (number != next_variable_) rules_.variables_in_order = false;
      next_variable_ = std::max(next_variable_, number + 1);
      bound_.push_back(number);
      rule = &rules_.lambda;
    } else {
      kind = OutputGrammar::kApplication;
      rule = &rules_.heads[head];
    }
    int arity = 0;
    while (at_ < tokens_.size() && tokens_[at_] != kClose) {
      std::uint8_t argument = 0;
      if (!expression(argument)) return false;
      if (rule->argument_kinds.size() <= static_cast<std::size_t>(arity)) rule->argument_kinds.resize(arity + 1, 0);
      rule->argument_kinds[static_cast<std::size_t>(arity)] |= argument;
      ++arity;
    }
    if (at_ >= tokens_.size()) return false;
    ++at_;  // ")"
    record_arity(*rule, arity);
    if (head == kLambda) bound_.pop_back();
    return true;
  }

  // <pad>, <unk>, <s>, </s>: the vocabulary reserves their ids, so no form may spell them.
  bool is_special(std::string_view token) const { return reserved_.contains(token); }

  Rules& rules_;
  std::span<const std::string> tokens_;
  const Vocabulary reserved_;
  std::size_t at_ = 0;
  int next_variable_ = 0;
  std::vector<int> bound_;
};

std::string kinds_text(std::uint8_t kinds) {
  std::string out;
  if (kinds & OutputGrammar::kVariable) out += 'V';
  if (kinds & OutputGrammar::kConstant) out += 'C';
  if (kinds & OutputGrammar::kApplication) out += 'A';
  if (kinds & OutputGrammar::kLambdaTerm) out += 'L';
  return out.empty() ? "-" : out;
}

std::optional<std::uint8_t> parse_kinds(std::string_view text) {
  if (text == "-") return 0;
  std::uint8_t kinds = 0;
  for (char c : text) {
    switch (c) {
      case 'V': kinds |= OutputGrammar::kVariable; break;
      case 'C': kinds |= OutputGrammar::kConstant; break;
      case 'A': kinds |= OutputGrammar::kApplication; break;
      case 'L': kinds |= OutputGrammar::kLambdaTerm; break;
      default: return std::nullopt;
    }
  }
  return kinds;
}

void write_head(std::ostream& out, const Head& head) {
  out << ' ' << std::max(0, head.min_arity) << ' ' << head.max_arity;  // -1: never seen (no lambda in the corpus)
  for (std::uint8_t kinds : head.argument_kinds) out << ' ' << kinds_text(kinds);
}

// Where a hypothesis is in one open "(": its head still to come, a lambda's
// variable still to come, or the arguments.
struct Frame {
  enum class Wants { head, variable, arguments } wants = Wants::head;
  std::uint8_t slot_kinds = 0;  // what the slot this "(" fills may hold
  const Head* rule = nullptr;   // once the head is read
  bool lambda = false;
  int arguments = 0;            // written so far (a lambda's variable not counted)
};

class GrammarConstraint final : public Constraint {
 public:
  struct Position final : State {
    std::vector<Frame> frames;
    std::vector<int> bound;      // variables of the open lambda terms, outermost first
    std::vector<int> uncovered;  // ids of the source's constants the form has yet to use
    int next_variable = 0;
    bool done = false;
    std::unique_ptr<State> clone() const override { return std::make_unique<Position>(*this); }
  };

  // rule pointers point into rules_, this object's own copy: it is never copied or moved.
  GrammarConstraint(const Rules& rules, const Vocabulary& target, std::span<const std::string> source)
      : rules_(rules) {
    const auto id_of = [&](std::string_view token) { return target.contains(token) ? target.id(token) : -1; };
    open_ = id_of(kOpen);
    close_ = id_of(kClose);
    lambda_ = id_of(kLambda);
    rule_of_id_.assign(static_cast<std::size_t>(target.size()), nullptr);
    variable_of_id_.assign(static_cast<std::size_t>(target.size()), -1);
    for (int id = Vocabulary::kEnd + 1; id < target.size(); ++id) {
      const std::string& token = target.token(id);
      if (is_variable(token)) {
        const int number = variable_number(token);
        variable_of_id_[static_cast<std::size_t>(id)] = number;
        if (id_of_variable_.size() <= static_cast<std::size_t>(number)) id_of_variable_.resize(number + 1, -1);
        id_of_variable_[static_cast<std::size_t>(number)] = id;
        variables_.push_back(id);
        continue;
      }
      if (auto head = rules_.heads.find(token); head != rules_.heads.end()) {
        rule_of_id_[static_cast<std::size_t>(id)] = &head->second;
        heads_.push_back(id);
      }
      if (!rules_.constants.count(token)) continue;
      const bool in_source = std::find(source.begin(), source.end(), token) != source.end();
      if (source.empty() || in_source || rules_.free_constants.count(token)) constants_.push_back(id);
      if (in_source && rules_.covers_source) to_cover_.push_back(id);
    }
  }
  GrammarConstraint(const GrammarConstraint&) = delete;
  GrammarConstraint& operator=(const GrammarConstraint&) = delete;

  std::unique_ptr<State> start() const override {
    auto start = std::make_unique<Position>();
    start->uncovered = to_cover_;
    return start;
  }

  // A token keeps the hypothesis a prefix of a form of the grammar's shape
  // only if the slots still open can hold the source's constants yet to come:
  // without that look-ahead, "( count:<> ( lambda $0 ( and:<> ( state:<> $0 )
  // ( next_to:<> $0 s0 ) ) )" for "how many states border s0 and s1" could
  // close the and:<> and leave s1 nowhere to go, a dead end the beam only
  // finds when every hypothesis has died (an empty prediction).
  void allow(const State& state, std::vector<std::uint8_t>& allowed) const override {
    const auto& p = static_cast<const Position&>(state);
    allow_shape(p, allowed);
    if (p.uncovered.empty()) return;
    Position next;
    for (std::size_t id = 0; id < allowed.size(); ++id) {
      if (!allowed[id]) continue;
      next = p;
      advance(next, static_cast<int>(id));
      if (!room_for_uncovered(next)) allowed[id] = 0;
    }
  }

  void allow_shape(const Position& p, std::vector<std::uint8_t>& allowed) const {
    if (p.done) {
      allowed[Vocabulary::kEnd] = 1;
      return;
    }
    if (p.frames.empty()) {
      allow_slot(p, rules_.top_kinds, allowed);
      // A lone constant is the whole form only if it is all the source asks for.
      if (!p.uncovered.empty())
        for (int id : constants_)
          if (!(p.uncovered.size() == 1 && p.uncovered.front() == id)) allowed[static_cast<std::size_t>(id)] = 0;
      return;
    }
    const Frame& f = p.frames.back();
    switch (f.wants) {
      case Frame::Wants::head:
        if ((f.slot_kinds & OutputGrammar::kLambdaTerm) && lambda_ >= 0) allowed[static_cast<std::size_t>(lambda_)] = 1;
        if (f.slot_kinds & OutputGrammar::kApplication)
          for (int id : heads_) allowed[static_cast<std::size_t>(id)] = 1;
        return;
      case Frame::Wants::variable:
        if (!rules_.variables_in_order) {
          for (int id : variables_) allowed[static_cast<std::size_t>(id)] = 1;
        } else if (const int id = variable_id(p.next_variable); id >= 0) {
          allowed[static_cast<std::size_t>(id)] = 1;
        }
        return;
      case Frame::Wants::arguments:
        if (f.arguments < f.rule->max_arity)
          allow_slot(p, f.rule->argument_kinds[static_cast<std::size_t>(f.arguments)], allowed);
        // The last ")" only once the form holds every constant of the source.
        if (f.arguments >= f.rule->min_arity && close_ >= 0 && (p.frames.size() > 1 || p.uncovered.empty()))
          allowed[static_cast<std::size_t>(close_)] = 1;
        return;
    }
  }

  void advance(State& state, int id) const override {
    auto& p = static_cast<Position&>(state);
    std::erase(p.uncovered, id);
    if (id == open_) {
      Frame f;
      f.slot_kinds = slot_kinds(p);
      if (!p.frames.empty()) ++p.frames.back().arguments;
      p.frames.push_back(f);
      return;
    }
    if (p.frames.empty()) {  // a lone constant as the whole form
      p.done = true;
      return;
    }
    Frame& f = p.frames.back();
    switch (f.wants) {
      case Frame::Wants::head:
        f.lambda = id == lambda_;
        f.rule = f.lambda ? &rules_.lambda : rule_of_id_[static_cast<std::size_t>(id)];
        f.wants = f.lambda ? Frame::Wants::variable : Frame::Wants::arguments;
        return;
      case Frame::Wants::variable: {
        const int number = variable_of_id_[static_cast<std::size_t>(id)];
        p.bound.push_back(number);
        p.next_variable = std::max(p.next_variable, number + 1);
        f.wants = Frame::Wants::arguments;
        return;
      }
      case Frame::Wants::arguments:
        if (id != close_) {
          ++f.arguments;  // an atom
          return;
        }
        if (f.lambda) p.bound.pop_back();
        p.frames.pop_back();
        p.done = p.frames.empty();
        return;
    }
  }

 private:
  int variable_id(int number) const {
    return number >= 0 && static_cast<std::size_t>(number) < id_of_variable_.size()
               ? id_of_variable_[static_cast<std::size_t>(number)]
               : -1;
  }

  // Whether the open slots of `p` can still take every constant it has yet
  // to use: a slot that may hold an application or a lambda term can take any
  // number, one that may hold only atoms takes one.
  bool room_for_uncovered(const Position& p) const {
    if (p.uncovered.empty()) return true;
    if (p.done) return false;
    if (p.frames.empty()) return true;
    constexpr std::uint8_t kNested = OutputGrammar::kApplication | OutputGrammar::kLambdaTerm;
    std::size_t room = 0;
    for (const Frame& f : p.frames) {
      if (f.wants == Frame::Wants::head) {
        if (f.slot_kinds & kNested) return true;
        continue;
      }
      // A lambda's body comes after its variable, in the lambda rule's slots.
      const Head& rule = *f.rule;
      for (int slot = f.arguments; slot < rule.max_arity; ++slot) {
        const std::uint8_t kinds = rule.argument_kinds[static_cast<std::size_t>(slot)];
        if (kinds & kNested) return true;
        if (kinds & OutputGrammar::kConstant) ++room;
      }
    }
    return room >= p.uncovered.size();
  }

  // What the next argument of the innermost open frame may be.
  std::uint8_t slot_kinds(const Position& p) const {
    if (p.frames.empty()) return rules_.top_kinds;
    const Frame& f = p.frames.back();
    if (f.wants != Frame::Wants::arguments || f.arguments >= f.rule->max_arity) return 0;
    return f.rule->argument_kinds[static_cast<std::size_t>(f.arguments)];
  }

  void allow_slot(const Position& p, std::uint8_t kinds, std::vector<std::uint8_t>& allowed) const {
    if ((kinds & (OutputGrammar::kApplication | OutputGrammar::kLambdaTerm)) && open_ >= 0)
      allowed[static_cast<std::size_t>(open_)] = 1;
    if (kinds & OutputGrammar::kConstant)
      for (int id : constants_) allowed[static_cast<std::size_t>(id)] = 1;
    if (!(kinds & OutputGrammar::kVariable)) return;
    if (!rules_.variables_bound) {
      for (int id : variables_) allowed[static_cast<std::size_t>(id)] = 1;
      return;
    }
    for (int number : p.bound)
      if (const int id = variable_id(number); id >= 0) allowed[static_cast<std::size_t>(id)] = 1;
  }

  const Rules rules_;
  int open_ = -1, close_ = -1, lambda_ = -1;
  std::vector<const Head*> rule_of_id_;
  std::vector<int> variable_of_id_, id_of_variable_;
  std::vector<int> heads_, constants_, variables_;
  std::vector<int> to_cover_;  // ids of the source's constants, when the grammar covers the source
};

}  // namespace

std::optional<OutputGrammar> OutputGrammar::learn(std::span<const TrainingPair> pairs) {
  OutputGrammar grammar;
  Rules& r = grammar.rules_;
  std::vector<std::vector<std::string>> sources, targets;
  for (const TrainingPair& pair : pairs) {
    targets.push_back(tokenize(pair.target));
    sources.push_back(tokenize(pair.source));
    if (!Learner(r, targets.back()).target()) return std::nullopt;
  }
  if (r.top_kinds == 0) return std::nullopt;
  // Only now is every constant known: a source word is one if any target has it as one.
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::set<std::string, std::less<>> source(sources[i].begin(), sources[i].end());
    const std::set<std::string, std::less<>> target(targets[i].begin(), targets[i].end());
    for (const std::string& token : targets[i])
      if (r.constants.count(token) && !source.count(token)) r.free_constants.insert(token);
    for (const std::string& token : source)
      if (r.constants.count(token) && !target.count(token)) r.covers_source = false;
  }
  return grammar;
}

std::string OutputGrammar::to_string() const {
  std::ostringstream out;
  out << "top " << kinds_text(rules_.top_kinds) << " in_order " << rules_.variables_in_order << " bound "
      << rules_.variables_bound << " covers " << rules_.covers_source << " lambda";
  write_head(out, rules_.lambda);
  for (const auto& [token, head] : rules_.heads) {
    out << " head " << token;
    write_head(out, head);
  }
  for (const std::string& constant : rules_.constants) out << " constant " << constant;
  for (const std::string& constant : rules_.free_constants) out << " free " << constant;
  return out.str();
}

std::optional<OutputGrammar> OutputGrammar::parse(std::string_view text) {
  const std::vector<std::string> words = tokenize(text);
  OutputGrammar grammar;
  Rules& r = grammar.rules_;
  std::size_t i = 0;
  const auto next = [&]() -> const std::string* { return i < words.size() ? &words[i++] : nullptr; };
  const auto number = [&]() -> std::optional<int> {
    const std::string* word = next();
    int n = 0;
    if (!word) return std::nullopt;
    const auto [end, error] = std::from_chars(word->data(), word->data() + word->size(), n);
    if (error != std::errc() || end != word->data() + word->size()) return std::nullopt;
    return n;
  };
  const auto head = [&](Head& out) {
    const auto min = number(), max = number();
    if (!min || !max || *min < 0 || *max < *min || *max > 1000) return false;
    out.min_arity = *min;
    out.max_arity = *max;
    out.argument_kinds.clear();
    for (int k = 0; k < *max; ++k) {
      const std::string* word = next();
      const auto kinds = word ? parse_kinds(*word) : std::nullopt;
      if (!kinds) return false;
      out.argument_kinds.push_back(*kinds);
    }
    return true;
  };
  bool has_lambda = false;
  while (i < words.size()) {
    const std::string key = words[i++];
    if (key == "top") {
      const std::string* word = next();
      const auto kinds = word ? parse_kinds(*word) : std::nullopt;
      if (!kinds) return std::nullopt;
      r.top_kinds = *kinds;
    } else if (key == "in_order" || key == "bound" || key == "covers") {
      const auto n = number();
      if (!n || (*n != 0 && *n != 1)) return std::nullopt;
      (key == "in_order" ? r.variables_in_order : key == "bound" ? r.variables_bound : r.covers_source) = *n == 1;
    } else if (key == "lambda") {
      if (!head(r.lambda)) return std::nullopt;
      has_lambda = true;
    } else if (key == "head") {
      const std::string* token = next();
      if (!token || !head(r.heads[*token])) return std::nullopt;
    } else if (key == "constant" || key == "free") {
      const std::string* token = next();
      if (!token) return std::nullopt;
      (key == "constant" ? r.constants : r.free_constants).insert(*token);
    } else {
      return std::nullopt;
    }
  }
  if (r.top_kinds == 0 || !has_lambda) return std::nullopt;
  return grammar;
}

std::shared_ptr<const Constraint> OutputGrammar::constraint(const Vocabulary& target,
                                                           std::span<const std::string> source) const {
  return std::make_shared<GrammarConstraint>(rules_, target, source);
}

}  // namespace nlbtc::nn
