// The output grammar learned from a corpus's targets (GeoQuery-style lambda
// calculus) and the decoding constraint it makes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nlbtc/nn.hpp"

namespace nlbtc::nn {
namespace {

const std::vector<TrainingPair> kGeo = {
    {"which states border s0", "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ) )"},
    {"what is the largest state",
     "( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<> $1 ) ) )"},
    {"how big is s0", "( size:<> s0 )"},
    {"what is the area of the country", "( area:<> co0 )"},
};

Vocabulary target_vocabulary(const std::vector<TrainingPair>& pairs) {
  std::vector<std::vector<std::string>> targets;
  for (const TrainingPair& pair : pairs) targets.push_back(tokenize(pair.target));
  return Vocabulary::build(targets, 1);
}

// The tokens the constraint allows after `prefix`, in vocabulary order ("</s>" for the end).
std::vector<std::string> allowed_after(const Constraint& constraint, const Vocabulary& vocabulary,
                                       const std::string& prefix) {
  std::unique_ptr<Constraint::State> state = constraint.start();
  for (const std::string& token : tokenize(prefix)) {
    std::vector<std::uint8_t> allowed(static_cast<std::size_t>(vocabulary.size()), 0);
    constraint.allow(*state, allowed);
    EXPECT_TRUE(allowed[static_cast<std::size_t>(vocabulary.id(token))]) << token << " after a prefix of " << prefix;
    constraint.advance(*state, vocabulary.id(token));
  }
  std::vector<std::uint8_t> allowed(static_cast<std::size_t>(vocabulary.size()), 0);
  constraint.allow(*state, allowed);
  std::vector<std::string> out;
  for (int id = 0; id < vocabulary.size(); ++id)
    if (allowed[static_cast<std::size_t>(id)]) out.push_back(vocabulary.token(id));
  std::sort(out.begin(), out.end());
  return out;
}

using Tokens = std::vector<std::string>;

TEST(OutputGrammar, LearnsHeadsArityKindsAndConstantsFromTheTargets) {
  const std::optional<OutputGrammar> grammar = OutputGrammar::learn(kGeo);
  ASSERT_TRUE(grammar);
  EXPECT_EQ(grammar->to_string(),
            "top AL in_order 1 bound 1 covers 1 lambda 1 1 A"
            " head and:<> 2 2 A A head area:<> 1 1 C head argmax:<> 2 2 L L head next_to:<> 2 2 V C"
            " head size:<> 1 1 VC head state:<> 1 1 V constant co0 constant s0 free co0");
  const std::optional<OutputGrammar> read = OutputGrammar::parse(grammar->to_string());
  ASSERT_TRUE(read);
  EXPECT_EQ(read->to_string(), grammar->to_string());
}

TEST(OutputGrammar, SeesVariablesOutOfOrderUnboundAndConstantsTheSourceLacks) {
  const std::vector<TrainingPair> pairs = {
      {"a", "( lambda $1 ( p:<> $1 ) )"},
      {"b s0", "( q:<> $0 )"},
  };
  const std::optional<OutputGrammar> grammar = OutputGrammar::learn(pairs);
  ASSERT_TRUE(grammar);
  EXPECT_FALSE(grammar->rules().variables_in_order);
  EXPECT_FALSE(grammar->rules().variables_bound);
  // s0 is a constant of no target, so the source's s0 does not break coverage.
  EXPECT_TRUE(grammar->rules().covers_source);
  const std::vector<TrainingPair> uncovered = {{"in s0", "( p:<> s0 )"}, {"s0 or s1", "( p:<> s0 )"},
                                               {"x", "( p:<> s1 )"}};
  EXPECT_FALSE(OutputGrammar::learn(uncovered)->rules().covers_source);
  EXPECT_EQ(OutputGrammar::learn(uncovered)->rules().free_constants, (std::set<std::string, std::less<>>{"s1"}));
}

TEST(OutputGrammar, LearnsALambdaWithATypeBeforeItsBody) {
  const std::vector<TrainingPair> atis = {
      {"rivers in s0", "( lambda $0 e ( and ( river:t $0 ) ( loc:t $0 s0 ) ) )"},
  };
  const std::optional<OutputGrammar> grammar = OutputGrammar::learn(atis);
  ASSERT_TRUE(grammar);
  EXPECT_EQ(grammar->to_string(),
            "top L in_order 1 bound 1 covers 1 lambda 2 2 C A head and 2 2 A A head loc:t 2 2 V C"
            " head river:t 1 1 V constant e constant s0 free e");
}

TEST(OutputGrammar, IsNotLearnedFromFormsThatAreNotSExpressions) {
  for (const char* target : {"( p:<> s0", "p:<> s0 )", "( p:<> s0 ) ( q:<> s0 )", "( )", "( ( p:<> ) )",
                             "( lambda s0 ( p:<> s0 ) )", "select name from city", "( $0 s0 )",
                             // found by fuzz_output_grammar: the vocabulary's reserved tokens are no constants
                             "( p:<> </s> )", "( <unk> s0 )"}) {
    const std::vector<TrainingPair> pairs = {{"x", "( p:<> s0 )"}, {"y", target}};
    EXPECT_FALSE(OutputGrammar::learn(pairs)) << target;
  }
}

// Found by fuzz_output_grammar: "$00" beside "$0" took $0's place, and the constraint refused a training form.
TEST(OutputGrammar, AVariableHasOneSpelling) {
  const std::vector<TrainingPair> pairs = {{"x", "( lambda $0 ( p:<> $0 $00 ) )"}};
  const OutputGrammar grammar = *OutputGrammar::learn(pairs);
  EXPECT_EQ(grammar.to_string(), "top L in_order 1 bound 1 covers 1 lambda 1 1 A head p:<> 2 2 V C constant $00 free $00");
  const Vocabulary vocabulary = target_vocabulary(pairs);
  EXPECT_EQ(allowed_after(*grammar.constraint(vocabulary, tokenize("x")), vocabulary, pairs[0].target),
            (Tokens{"</s>"}));
}

TEST(OutputGrammar, RefusesAMalformedDescription) {
  const std::string good = OutputGrammar::learn(kGeo)->to_string();
  ASSERT_TRUE(OutputGrammar::parse(good));
  for (const char* bad : {"", "top", "top AQ lambda 1 1 A", "top AL", "top AL lambda 1", "top AL lambda 2 1 A",
                          "top AL lambda 1 1 A head p:<> 1 2 V", "top AL lambda 1 1 A in_order 2",
                          "top AL lambda 1 1 A colour blue", "top AL lambda 1 1 A constant"}) {
    EXPECT_FALSE(OutputGrammar::parse(bad)) << bad;
  }
}

TEST(OutputGrammar, ConstraintAllowsOnlyWhatTheGrammarHolds) {
  const OutputGrammar grammar = *OutputGrammar::learn(kGeo);
  const Vocabulary vocabulary = target_vocabulary(kGeo);
  const Tokens source = tokenize("which states border s0");
  const std::shared_ptr<const Constraint> c = grammar.constraint(vocabulary, source);
  // The shape alone: a constraint without a source requires no constant.
  const std::shared_ptr<const Constraint> shape = grammar.constraint(vocabulary);
  EXPECT_EQ(allowed_after(*c, vocabulary, ""), (Tokens{"("}));
  EXPECT_EQ(allowed_after(*shape, vocabulary, "("),
            (Tokens{"and:<>", "area:<>", "argmax:<>", "lambda", "next_to:<>", "size:<>", "state:<>"}));
  // ( state:<> $0 ) as the whole form would have no room for the source's s0.
  EXPECT_EQ(allowed_after(*c, vocabulary, "("),
            (Tokens{"and:<>", "area:<>", "argmax:<>", "lambda", "next_to:<>", "size:<>"}));
  // The first lambda binds $0, and nothing else.
  EXPECT_EQ(allowed_after(*c, vocabulary, "( lambda"), (Tokens{"$0"}));
  // argmax's arguments are lambda terms; the second lambda binds $1.
  EXPECT_EQ(allowed_after(*c, vocabulary, "( argmax:<>"), (Tokens{"("}));
  EXPECT_EQ(allowed_after(*c, vocabulary, "( argmax:<> ("), (Tokens{"lambda"}));
  EXPECT_EQ(allowed_after(*c, vocabulary, "( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda"), (Tokens{"$1"}));
  // Inside the second lambda only $1 is bound.
  EXPECT_EQ(allowed_after(*shape, vocabulary, "( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<>"),
            (Tokens{"$1", "co0", "s0"}));
  // With the source, that slot is s0's last chance.
  EXPECT_EQ(allowed_after(*c, vocabulary, "( argmax:<> ( lambda $0 ( state:<> $0 ) ) ( lambda $1 ( size:<>"),
            (Tokens{"s0"}));
  // size:<> takes one argument: then only ")".
  EXPECT_EQ(allowed_after(*shape, vocabulary, "( lambda $0 ( size:<> $0"), (Tokens{")"}));
  // The source's s0 must find a place: no head whose slots cannot hold it
  // where nothing after it could (state:<> as the lambda's whole body), and
  // the last ")" waits for it; once the form is whole, only the end.
  EXPECT_EQ(allowed_after(*c, vocabulary, "( lambda $0 ("),
            (Tokens{"and:<>", "area:<>", "argmax:<>", "next_to:<>", "size:<>"}));
  EXPECT_EQ(allowed_after(*c, vocabulary, "( lambda $0 ( and:<> ( state:<> $0 )"), (Tokens{"("}));
  EXPECT_EQ(allowed_after(*c, vocabulary, "( lambda $0 ( and:<> ( state:<> $0 ) ("),
            (Tokens{"and:<>", "area:<>", "argmax:<>", "next_to:<>", "size:<>"}));
  EXPECT_EQ(allowed_after(*c, vocabulary, "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0"), (Tokens{"s0"}));
  EXPECT_EQ(allowed_after(*c, vocabulary, "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) )"),
            (Tokens{")"}));
  EXPECT_EQ(allowed_after(*c, vocabulary, "( lambda $0 ( and:<> ( state:<> $0 ) ( next_to:<> $0 s0 ) ) )"),
            (Tokens{"</s>"}));
}

TEST(OutputGrammar, ConstantsComeFromTheSourceUnlessSeenWithoutIt) {
  const OutputGrammar grammar = *OutputGrammar::learn(kGeo);
  const Vocabulary vocabulary = target_vocabulary(kGeo);
  // No s0 in this utterance: only co0, which training shows without its source having it.
  const std::shared_ptr<const Constraint> without = grammar.constraint(vocabulary, tokenize("how big is it"));
  EXPECT_EQ(allowed_after(*without, vocabulary, "( size:<>"), (Tokens{"co0"}));
  // Without the source every constant is allowed and none is required.
  const std::shared_ptr<const Constraint> any = grammar.constraint(vocabulary);
  EXPECT_EQ(allowed_after(*any, vocabulary, "( size:<>"), (Tokens{"co0", "s0"}));
  EXPECT_EQ(allowed_after(*any, vocabulary, "( lambda $0 ( state:<> $0 )"), (Tokens{")"}));
}

// The constraint in beam search: a model trained for a few epochs on the
// corpus decodes its training utterances, and every form it gives is one
// the grammar accepts (learnable again together with the corpus).
TEST(OutputGrammar, EveryDecodedFormFitsTheGrammar) {
  TrainOptions options;
  options.model.hidden = options.model.embedding = 16;
  options.epochs = 3;
  options.threads = 1;
  const Model model = train(kGeo, {}, options);
  const OutputGrammar grammar = *OutputGrammar::learn(kGeo);
  for (const TrainingPair& pair : kGeo) {
    DecodeOptions decode;
    decode.beam_size = 3;
    decode.constraint = grammar.constraint(model.target_vocabulary(), tokenize(pair.source));
    const std::string form = model.translate(pair.source, decode);
    ASSERT_FALSE(form.empty()) << pair.source;
    std::vector<TrainingPair> with = kGeo;
    with.push_back({pair.source, form});
    const std::optional<OutputGrammar> again = OutputGrammar::learn(with);
    ASSERT_TRUE(again) << form;
    EXPECT_EQ(again->to_string(), grammar.to_string()) << form;
  }
}

}  // namespace
}  // namespace nlbtc::nn
