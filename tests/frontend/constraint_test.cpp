// The decoder constraint: exact allowed-token sets after given prefixes.
#include <gtest/gtest.h>

#include <algorithm>

#include "nlbtc/frontend.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc::frontend {
namespace {

class ConstraintTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SourceFile source("robot.xml", read_file(std::string(NLBTC_SOURCE_DIR) + "/data/schema/robot.xml"));
    DiagnosticList diagnostics;
    auto loaded = load_schema(source, diagnostics);
    ASSERT_TRUE(loaded.has_value());
    schema_ = std::move(*loaded);
  }

  // Every token the LF vocabulary of a model would have, plus distractors.
  nn::Vocabulary vocabulary() const {
    return nn::Vocabulary::from_tokens({"<pad>", "<unk>", "<s>", "</s>", "(", ")", "seq", "fallback", "repeat",
                                        "retry", "run", "subtree", "lambda", "move", "say", "gate", "x", "roll",
                                        "words", "num", "$0", "$1", "s0", "s1", "3", "4", "r0", "rotate", "\"hi\""});
  }

  // Allowed tokens after `prefix`, in vocabulary order.
  std::vector<std::string> allowed_after(const std::string& prefix, const DecodeContext& context) const {
    return allowed_after(vocabulary(), prefix, context);
  }
  std::vector<std::string> allowed_after(const nn::Vocabulary& vocab, const std::string& prefix,
                                         const DecodeContext& context) const {
    const auto constraint = make_constraint(vocab, schema_, context);
    const auto state = constraint->start();
    advance(*constraint, *state, vocab, prefix);
    return allowed(*constraint, *state, vocab);
  }

  static void advance(const nn::Constraint& constraint, nn::Constraint::State& state, const nn::Vocabulary& vocab,
                      const std::string& tokens) {
    for (const std::string& token : nn::tokenize(tokens)) constraint.advance(state, vocab.id(token));
  }

  static std::vector<std::string> allowed(const nn::Constraint& constraint, const nn::Constraint::State& state,
                                          const nn::Vocabulary& vocab) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(vocab.size()), 0);
    constraint.allow(state, mask);
    std::vector<std::string> out;
    for (int id = 0; id < vocab.size(); ++id) {
      if (mask[static_cast<std::size_t>(id)]) out.push_back(vocab.token(id));
    }
    return out;
  }

  Schema schema_;
};

using Tokens = std::vector<std::string>;

TEST_F(ConstraintTest, StartsWithAParenthesis) {
  EXPECT_EQ(allowed_after("", {}), Tokens({"("}));
}

TEST_F(ConstraintTest, ActionSlotOffersSchemaActionsAndControlNodes) {
  // No counts and no routines in the utterance: no repeat, retry or run.
  EXPECT_EQ(allowed_after("(", {}), Tokens({"seq", "fallback", "move", "say", "gate"}));
  EXPECT_EQ(allowed_after("( seq (", {}), Tokens({"fallback", "move", "say", "gate"}));
  DecodeContext with_count;
  with_count.counts = {3};
  with_count.routines = 1;
  EXPECT_EQ(allowed_after("( seq (", with_count), Tokens({"fallback", "repeat", "retry", "run", "move", "say", "gate"}));
}

TEST_F(ConstraintTest, ParameterSlotOffersOnlyUnusedPortsOfTheAction) {
  DecodeContext two_numbers;
  two_numbers.value_is_number = {true, true};
  EXPECT_EQ(allowed_after("( seq ( move (", two_numbers), Tokens({"x", "roll"}));
  EXPECT_EQ(allowed_after("( seq ( move ( x lambda ( $0 ( s0 ) ) ) (", two_numbers), Tokens({"roll"}));
}

TEST_F(ConstraintTest, LambdaVariableMustNameAnUnusedValueOfThePortsType) {
  DecodeContext mixed;
  mixed.value_is_number = {false, true};  // s0 "hello", s1 2.5
  EXPECT_EQ(allowed_after("( seq ( move ( x lambda (", mixed), Tokens({"$1"}));
  EXPECT_EQ(allowed_after("( seq ( say ( words lambda (", mixed), Tokens({"$0", "$1"}));
  EXPECT_EQ(allowed_after("( seq ( say ( words lambda ( $0 (", mixed), Tokens({"s0"}));
  EXPECT_EQ(allowed_after("( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( move ( x lambda (", mixed),
            Tokens({"$1"}));
}

// "do loop 20 degrees" (a misheard "turn left 90 degrees") once came out as a search for a thing named
// "20 deg": a number said with its unit never fills a string port, a bare number still may.
TEST_F(ConstraintTest, AMeasurementNeverFillsAStringPort) {
  DecodeContext measured;
  measured.value_is_number = {true, true};
  measured.value_is_measurement = {true, false};  // s0 20 degrees, s1 3
  EXPECT_EQ(allowed_after("( seq ( say ( words lambda (", measured), Tokens({"$1"}));
  EXPECT_EQ(allowed_after("( seq ( move ( roll lambda (", measured), Tokens({"$0", "$1"}));
}

TEST_F(ConstraintTest, ActionClosesOnlyWhenComplete) {
  DecodeContext one_number;
  one_number.value_is_number = {true};
  // move needs at least one axis; say needs words; gate needs nothing.
  EXPECT_EQ(allowed_after("( seq ( move", one_number), Tokens({"("}));
  EXPECT_EQ(allowed_after("( seq ( gate", one_number), Tokens({")"}));
}

TEST_F(ConstraintTest, EndOnlyAfterOneFormThatUsesEveryValue) {
  DecodeContext two_numbers;
  two_numbers.value_is_number = {true, true};
  EXPECT_EQ(allowed_after("( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )", two_numbers), Tokens({}));
  EXPECT_EQ(allowed_after("( seq ( move ( x lambda ( $0 ( s0 ) ) ) ( roll lambda ( $1 ( s1 ) ) ) ) )", two_numbers),
            Tokens({"</s>"}));
  EXPECT_EQ(allowed_after("( seq ( gate ) )", {}), Tokens({"</s>"}));
}

TEST_F(ConstraintTest, CountsComeFromTheUtterance) {
  DecodeContext context;
  context.counts = {3};
  EXPECT_EQ(allowed_after("( seq ( repeat", context), Tokens({"3"}));
  EXPECT_EQ(allowed_after("( seq ( repeat 3 ( gate ) ) (", context), Tokens({"fallback", "move", "say", "gate"}));
}

TEST_F(ConstraintTest, NoSequenceDirectlyInsideASequence) {
  DecodeContext with_count;
  with_count.counts = {3};
  EXPECT_EQ(allowed_after("( seq ( fallback (", {}), Tokens({"seq", "fallback", "move", "say", "gate"}));
  EXPECT_EQ(allowed_after("( seq ( repeat 3 (", with_count), Tokens({"seq", "fallback", "move", "say", "gate"}));
}

TEST_F(ConstraintTest, EmptySequenceCannotClose) {
  EXPECT_EQ(allowed_after("( seq", {}), Tokens({"("}));
  EXPECT_EQ(allowed_after("( seq ( fallback", {}), Tokens({"("}));
}

TEST_F(ConstraintTest, RunNamesOnlyRoutinesOfTheUtterance) {
  DecodeContext context;
  context.routines = 1;
  EXPECT_EQ(allowed_after("( seq ( run", context), Tokens({"r0"}));
}

TEST_F(ConstraintTest, UngrammaticalPrefixAllowsNothing) {
  EXPECT_EQ(allowed_after("( seq ) )", {}), Tokens({}));
  EXPECT_EQ(allowed_after("( seq ( move ( x ( ", {}), Tokens({}));
}

// The direction parameters of issue 10 (forward, down, turn_left, ...): an
// action with a port on the direction's axis takes them, one parameter per
// axis, and the value is a number as the axis port's is.
TEST_F(ConstraintTest, ParameterSlotOffersTheDirectionNamesOfTheActionsAxes) {
  const nn::Vocabulary vocab = nn::Vocabulary::from_tokens(
      {"<pad>", "<unk>", "<s>", "</s>", "(", ")", "seq", "lambda", "move", "say", "x", "z", "yaw", "forward", "back",
       "down", "turn_left", "pitch_up", "sideways", "words", "$0", "$1", "s0", "s1"});
  DecodeContext two_numbers;
  two_numbers.value_is_number = {true, true};
  EXPECT_EQ(allowed_after(vocab, "( seq ( move (", two_numbers),
            Tokens({"x", "z", "yaw", "forward", "back", "down", "turn_left", "pitch_up"}));
  EXPECT_EQ(allowed_after(vocab, "( seq ( say (", two_numbers), Tokens({"words"}));  // say has no axis
  // forward is the x axis: neither x nor back may follow it in the same action.
  EXPECT_EQ(allowed_after(vocab, "( seq ( move ( forward lambda ( $0 ( s0 ) ) ) (", two_numbers),
            Tokens({"z", "yaw", "down", "turn_left", "pitch_up"}));
  EXPECT_EQ(allowed_after(vocab, "( seq ( move ( z lambda ( $0 ( s0 ) ) ) (", two_numbers),
            Tokens({"x", "yaw", "forward", "back", "turn_left", "pitch_up"}));
  DecodeContext mixed;
  mixed.value_is_number = {false, true};  // s0 "hello", s1 2
  EXPECT_EQ(allowed_after(vocab, "( seq ( move ( down lambda (", mixed), Tokens({"$1"}));
  EXPECT_EQ(allowed_after(vocab, "( seq ( move ( down lambda ( $1 (", mixed), Tokens({"s1"}));
}

// Beam search clones a hypothesis's state when it branches: each clone goes
// on alone, and answers as a state built from scratch for its own prefix.
TEST_F(ConstraintTest, ClonedStatesBranchIndependently) {
  const nn::Vocabulary vocab = vocabulary();
  const DecodeContext context{{true, false}, true, {3}, 0, {}};
  const auto constraint = make_constraint(vocab, schema_, context);
  const auto trunk = constraint->start();
  advance(*constraint, *trunk, vocab, "( seq ( move ( x lambda ( $0 ( s0 ) ) ) )");
  const auto say = trunk->clone();
  const auto repeat = trunk->clone();
  advance(*constraint, *say, vocab, "( say ( words lambda ( $1 (");
  advance(*constraint, *repeat, vocab, "( repeat");
  EXPECT_EQ(allowed(*constraint, *say, vocab), (Tokens{"s1"}));
  EXPECT_EQ(allowed(*constraint, *repeat, vocab), (Tokens{"3"}));
  EXPECT_EQ(allowed(*constraint, *trunk, vocab), (Tokens{"(", ")"}));
  for (const auto& [state, prefix] :
       {std::pair{say.get(), "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( say ( words lambda ( $1 ("},
        std::pair{repeat.get(), "( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) ( repeat"}}) {
    EXPECT_EQ(allowed(*constraint, *state, vocab), allowed_after(prefix, context)) << prefix;
  }
}

}  // namespace
}  // namespace nlbtc::frontend
