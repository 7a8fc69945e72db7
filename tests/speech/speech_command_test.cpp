// The compiler as a judge of the recognizer's N best hypotheses
// (nlbtc::speech::choose_command), on transcripts written by hand: which
// hypothesis is chosen, its confidence, and what is never compiled.
#include "nlbtc/speech_command.hpp"

#include <gtest/gtest.h>

namespace nlbtc::speech {
namespace {

const Compiler& shipped() {
  static const Compiler compiler = Compiler::load();
  return compiler;
}

// A transcript as Recognizer::transcribe makes it: alternatives best first, the best one chosen.
Transcript heard(std::vector<Hypothesis> alternatives, double min_confidence = 0.2) {
  Transcript t;
  t.alternatives = std::move(alternatives);
  return choose(t, 0, min_confidence);
}

// choose_command on two hypotheses (words, command, confidence), at the default 0.2.
HeardCommand judged(Hypothesis best, Hypothesis second) {
  return choose_command(shipped(), heard({std::move(best), std::move(second)}), 0.2, "said.wav");
}

TEST(Choose, TakesTheWordsAndJudgesTheConfidence) {
  Transcript t;
  t.alternatives = {{"go forward two meters", "go forward 2 meters", 0.9}, {"go forward to meters", "go forward to meters", 0.05}};
  const Transcript first = choose(t, 0, 0.2);
  EXPECT_EQ(first.hearing, Hearing::Command);
  EXPECT_EQ(first.words, "go forward two meters");
  EXPECT_EQ(first.command, "go forward 2 meters");
  EXPECT_DOUBLE_EQ(first.confidence, 0.9);
  EXPECT_EQ(first.problem, "");
  const Transcript second = choose(t, 1, 0.2);
  EXPECT_EQ(second.hearing, Hearing::LowConfidence);
  EXPECT_EQ(second.words, "go forward to meters");
  EXPECT_EQ(second.problem, "not sure what was said (confidence 5%, below 20%); say it again");
  EXPECT_EQ(second.alternatives.size(), 2u);
}

TEST(ChooseCommand, TheBestHypothesisThatCompilesWins) {
  // "roll left 2 meters" is a located error (a length on the roll port); the second hypothesis compiles.
  const HeardCommand h = judged({"roll left two meters", "roll left 2 meters", 0.9},
                                 {"go left two meters", "go left 2 meters", 0.3});
  EXPECT_EQ(h.chosen, 1u);
  EXPECT_EQ(h.heard.hearing, Hearing::Command);
  EXPECT_EQ(h.heard.words, "go left two meters");
  EXPECT_DOUBLE_EQ(h.heard.confidence, 0.3);
  ASSERT_TRUE(h.result.has_value());
  EXPECT_TRUE(h.result->ok()) << h.result->rendered_diagnostics();
  EXPECT_EQ(h.result->lf, "( seq ( move ( left lambda ( $0 ( 2 m ) ) ) ) )\n");
}

TEST(ChooseCommand, TheBestIsKeptWhenItCompiles) {
  const HeardCommand h = judged({"go left two meters", "go left 2 meters", 0.6},
                                 {"roll left two meters", "roll left 2 meters", 0.3});
  EXPECT_EQ(h.chosen, 0u);
  EXPECT_EQ(h.heard.words, "go left two meters");
  ASSERT_TRUE(h.result.has_value());
  EXPECT_TRUE(h.result->ok());
}

TEST(ChooseCommand, AnUnsureHypothesisIsNeverACandidate) {
  // The one that compiles is below the confidence asked for: the best is shown with its errors.
  const HeardCommand h = judged({"roll left two meters", "roll left 2 meters", 0.9},
                                 {"go left two meters", "go left 2 meters", 0.1});
  EXPECT_EQ(h.chosen, 0u);
  EXPECT_EQ(h.heard.hearing, Hearing::Command);
  ASSERT_TRUE(h.result.has_value());
  EXPECT_FALSE(h.result->ok());
  EXPECT_NE(h.result->rendered_diagnostics().find("said.wav (heard):1:1: error: unit \"m\" (length) does not fit port roll"),
            std::string::npos)
      << h.result->rendered_diagnostics();
}

TEST(ChooseCommand, NoSureHypothesisIsLowConfidenceAndNothingIsCompiled) {
  const HeardCommand h = judged({"go left two meters", "go left 2 meters", 0.1},
                                 {"go left to meters", "go left to meters", 0.05});
  EXPECT_EQ(h.chosen, 0u);
  EXPECT_EQ(h.heard.hearing, Hearing::LowConfidence);
  EXPECT_EQ(h.heard.words, "go left two meters");
  EXPECT_FALSE(h.result.has_value());
}

TEST(ChooseCommand, HypothesesThatGiveTheSameTreeAddTheirConfidence) {
  // Each reading alone is too unsure; the words they differ in do not change the tree, so the tree is
  // 0.12 + 0.1 sure and is compiled from the best of them.
  const HeardCommand h = judged({"move one meter to the right", "move 1 meter to the right", 0.12},
                                 {"move one meters to the right", "move 1 meters to the right", 0.1});
  EXPECT_EQ(h.chosen, 0u);
  EXPECT_EQ(h.heard.hearing, Hearing::Command);
  EXPECT_EQ(h.heard.words, "move one meter to the right");
  EXPECT_DOUBLE_EQ(h.heard.confidence, 0.22);
  EXPECT_DOUBLE_EQ(h.heard.alternatives[0].confidence, 0.12);
  ASSERT_TRUE(h.result.has_value());
  EXPECT_EQ(h.result->lf, "( seq ( move ( right lambda ( $0 ( 1 m ) ) ) ) )\n");
}

TEST(ChooseCommand, DifferentTreesDoNotAddUp) {
  // 0.12 + 0.1 again, but "left" and "right" are two trees: neither is sure, and nothing is compiled.
  const HeardCommand h = judged({"move one meter to the right", "move 1 meter to the right", 0.12},
                                 {"move one meter to the left", "move 1 meter to the left", 0.1});
  EXPECT_EQ(h.chosen, 0u);
  EXPECT_EQ(h.heard.hearing, Hearing::LowConfidence);
  EXPECT_EQ(h.heard.words, "move one meter to the right");
  EXPECT_EQ(h.heard.problem, "not sure what was said (confidence 12%, below 20%); say it again");
  EXPECT_EQ(h.heard.alternatives.size(), 2u);
  EXPECT_FALSE(h.result.has_value());
}

TEST(ChooseCommand, AnUnsureTreeIsNotPassedOverForALaterSureOne) {
  // The best compiles to a tree 10% sure; a different tree further down the list is not taken instead:
  // the recording is heard two ways, and the surer words are the less likely sentence.
  const HeardCommand h = judged({"dive two meters", "dive 2 meters", 0.1}, {"drive two meters", "drive 2 meters", 0.5});
  EXPECT_EQ(h.heard.hearing, Hearing::LowConfidence);
  EXPECT_EQ(h.heard.words, "dive two meters");
  EXPECT_FALSE(h.result.has_value());
}

TEST(ChooseCommand, SilenceAndNothingHeardAreReturnedAsTheyAre) {
  Transcript silence;
  silence.hearing = Hearing::Silence;
  silence.problem = "no speech heard: the recording is silent";
  const HeardCommand s = choose_command(shipped(), silence, 0.2, "quiet.wav");
  EXPECT_EQ(s.heard.hearing, Hearing::Silence);
  EXPECT_EQ(s.heard.problem, "no speech heard: the recording is silent");
  EXPECT_FALSE(s.result.has_value());
  Transcript nothing;
  nothing.problem = "no command heard (the audio has sound but no words the robot knows)";
  const HeardCommand n = choose_command(shipped(), nothing, 0.2, "noise.wav");
  EXPECT_EQ(n.heard.hearing, Hearing::NothingHeard);
  EXPECT_FALSE(n.result.has_value());
}

}  // namespace
}  // namespace nlbtc::speech
