// The speech LM generator: Witten-Bell n-grams, numbers in words, spoken forms,
// pronunciations, and the training text built from corpora, phrases and values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "nlbtc/io.hpp"
#include "nlbtc/schema.hpp"
#include "nlbtc/speech_model.hpp"

namespace nlbtc::speech {
namespace {

std::vector<WeightedSentence> sentences(std::initializer_list<const char*> lines) {
  std::vector<WeightedSentence> out;
  for (const char* line : lines) {
    WeightedSentence s;
    std::istringstream in(line);
    for (std::string w; in >> w;) s.words.push_back(w);
    out.push_back(s);
  }
  return out;
}

TEST(WittenBell, BigramModelByHand) {
  // Unigrams: (c + T/V) / (N + T) with N = 6 predicted tokens, T = V = 4: a .3, b .2, c .2, </s> .3.
  // Sorted by word ids in byte order of the words ("</s>" < "<s>" < "a").
  // P(a | <s>) = (2 + 1 * .3) / (2 + 1); bow(<s>) = 1/3. P(b | a) = (1 + 2 * .2) / (2 + 2); bow(a) = 2/4.
  EXPECT_EQ(witten_bell_arpa(sentences({"a b", "a c"}), 2),
            "\\data\\\nngram 1=5\nngram 2=5\n\n"
            "\\1-grams:\n"
            "-0.522879\t</s>\n"
            "-99.000000\t<s>\t-0.477121\n"
            "-0.522879\ta\t-0.301030\n"
            "-0.698970\tb\t-0.301030\n"
            "-0.698970\tc\t-0.301030\n"
            "\n\\2-grams:\n"
            "-0.115393\t<s> a\n"
            "-0.455932\ta b\n"
            "-0.455932\ta c\n"
            "-0.187087\tb </s>\n"
            "-0.187087\tc </s>\n"
            "\n\\end\\\n");
}

// P(w | h) of an ARPA model by back-off, for checking that it is a distribution.
struct Arpa {
  std::map<std::string, std::pair<double, double>> grams;  // "w1 w2" -> (log10 p, log10 bow)
  std::vector<std::string> words;
  double log_probability(std::vector<std::string> context, const std::string& word) const {
    std::string key;
    for (const std::string& c : context) key += c + " ";
    if (const auto found = grams.find(key + word); found != grams.end()) return found->second.first;
    double bow = 0;
    if (!context.empty()) {
      std::string h;
      for (std::size_t i = 0; i < context.size(); ++i) h += (i ? " " : "") + context[i];
      if (const auto found = grams.find(h); found != grams.end()) bow = found->second.second;
      context.erase(context.begin());
      return bow + log_probability(context, word);
    }
    return -99;
  }
};

Arpa parse(const std::string& text) {
  Arpa arpa;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '\\' || line.rfind("ngram", 0) == 0) continue;
    std::istringstream fields(line);
    std::string logp, gram, bow;
    std::getline(fields, logp, '\t');
    std::getline(fields, gram, '\t');
    std::getline(fields, bow, '\t');
    arpa.grams[gram] = {std::stod(logp), bow.empty() ? 0.0 : std::stod(bow)};
    if (gram.find(' ') == std::string::npos && gram != "<s>") arpa.words.push_back(gram);
  }
  return arpa;
}

TEST(WittenBell, EveryTrigramContextIsADistribution) {
  const std::string text = witten_bell_arpa(
      sentences({"go forward two meters", "go back two meters then turn left", "turn left ninety degrees",
                 "go forward then turn right", "find the red buoy then grab it", "grab it"}),
      3);
  const Arpa arpa = parse(text);
  for (const std::vector<std::string>& context : std::vector<std::vector<std::string>>{
           {"<s>", "go"}, {"go", "forward"}, {"two", "meters"}, {"then", "turn"}, {"red", "buoy"}, {"grab", "it"},
           {"<s>", "find"}, {"meters", "left"} /* never seen together */}) {
    double total = 0;
    for (const std::string& w : arpa.words) total += std::pow(10.0, arpa.log_probability(context, w));
    EXPECT_NEAR(total, 1.0, 1e-4) << context[0] << " " << context[1];
  }
}

TEST(WittenBell, RejectsAnOrderOutsideOneToFour) {
  EXPECT_THROW(witten_bell_arpa(sentences({"a"}), 0), std::invalid_argument);
  EXPECT_THROW(witten_bell_arpa(sentences({"a"}), 5), std::invalid_argument);
}

TEST(Numbers, DigitsToWords) {
  EXPECT_EQ(number_to_words("0"), "zero");
  EXPECT_EQ(number_to_words("3"), "three");
  EXPECT_EQ(number_to_words("25"), "twenty five");
  EXPECT_EQ(number_to_words("90"), "ninety");
  EXPECT_EQ(number_to_words("250"), "two hundred fifty");
  EXPECT_EQ(number_to_words("1000"), "one thousand");
  EXPECT_EQ(number_to_words("2.5"), "two point five");
  EXPECT_EQ(number_to_words(".5"), "point five");
  EXPECT_EQ(number_to_words("-3"), "minus three");
  EXPECT_EQ(number_to_words("12345678"), "one two three four five six seven eight");
  EXPECT_EQ(number_to_words("3ft"), "3ft");  // not a number: unchanged
}

TEST(Numbers, WordsToDigits) {
  EXPECT_EQ(words_to_numbers("dive two point five meters"), "dive 2.5 meters");
  EXPECT_EQ(words_to_numbers("turn left ninety degrees"), "turn left 90 degrees");
  EXPECT_EQ(words_to_numbers("yaw twenty five units"), "yaw 25 units");
  EXPECT_EQ(words_to_numbers("go two hundred and fifty millimeters"), "go 250 millimeters");
  EXPECT_EQ(words_to_numbers("rotate a hundred eighty degrees"), "rotate 180 degrees");
  EXPECT_EQ(words_to_numbers("pitch minus ten degrees"), "pitch -10 degrees");
  EXPECT_EQ(words_to_numbers("level off at point five"), "level off at 0.5");
  EXPECT_EQ(words_to_numbers("find the buoy and say done"), "find the buoy and say done");
  EXPECT_EQ(words_to_numbers("repeat three times"), "repeat 3 times");
  EXPECT_EQ(words_to_numbers("go forward two , turn around"), "go forward 2 , turn around");
}

TEST(Numbers, SpokenFormOfTypedCommands) {
  EXPECT_EQ(spoken_form("Move 2.5 feet in the X direction, then say \"gate passed\"!"),
            "move two point five feet in the x direction then say gate passed");
  EXPECT_EQ(spoken_form("go forward 250mm"), "go forward two hundred fifty millimeters");
  EXPECT_EQ(spoken_form("dive 2 m"), "dive two meters");
  EXPECT_EQ(spoken_form("turn 30° left"), "turn thirty degrees left");
  EXPECT_EQ(spoken_form("move 4 in the z direction"), "move four in the z direction");
  EXPECT_EQ(spoken_form("pitch -10 deg"), "pitch minus ten degrees");
  EXPECT_EQ(spoken_form("find the buoy & grab it"), "find the buoy and grab it");
  EXPECT_EQ(spoken_form("go forward 2 m, turn around; dive 1.5 m", true),
            "go forward two meters , turn around , dive one point five meters");
  EXPECT_EQ(spoken_form("go forward 2 m, turn around", false), "go forward two meters turn around");
}

TEST(Pronunciation, DictionaryVariantsAndStress) {
  PronouncingDictionary d;
  d.add_entries(";;; comment\n# comment\nbuoy B UW1 IY0\nbuoy(2) B OY1\nbuoy B OY1\ngate G EY1 T # note\n");
  ASSERT_NE(d.find("buoy"), nullptr);
  EXPECT_EQ(*d.find("buoy"), (std::vector<std::string>{"B UW IY", "B OY"}));
  EXPECT_EQ(*d.find("gate"), (std::vector<std::string>{"G EY T"}));
  EXPECT_EQ(d.find("octagon"), nullptr);
}

TEST(Pronunciation, GuessSplitsIntoDictionaryWordsElseSpells) {
  PronouncingDictionary d;
  d.add_entries("de D IY\nclutter K L AH T ER\nsub S AH B\nrobo R OW B OW\n");
  EXPECT_EQ(guess_pronunciation("declutter", d), "D IY K L AH T ER");
  EXPECT_EQ(guess_pronunciation("robosub", d), "R OW B OW S AH B");
  EXPECT_EQ(guess_pronunciation("shtick", d), "SH T IH K");
  EXPECT_EQ(guess_pronunciation("gate", d), "G AE T");  // rough, silent final e
}

TEST(Pronunciation, BritishVariantDropsRAfterAVowelAndMovesTheVowelsOfLotAndBath) {
  EXPECT_EQ(british_pronunciation("forward", "F AO R W ER D"), "F AO W AH D");
  EXPECT_EQ(british_pronunciation("four", "F AO R"), "F AO");
  EXPECT_EQ(british_pronunciation("starboard", "S T AA R B ER D"), "S T AA B AH D");  // START keeps AA
  EXPECT_EQ(british_pronunciation("near", "N IH R"), "N IH AH");
  EXPECT_EQ(british_pronunciation("very", "V EH R IY"), "V EH R IY");  // an R before a vowel stays
  EXPECT_EQ(british_pronunciation("meters", "M IY T ER Z"), "M IY T AH Z");
  EXPECT_EQ(british_pronunciation("stop", "S T AA P"), "S T AO P");
  EXPECT_EQ(british_pronunciation("after", "AE F T ER"), "AA F T AH");
  EXPECT_EQ(british_pronunciation("back", "B AE K"), "B AE K");  // not a BATH word
  EXPECT_EQ(british_pronunciation("dive", "D AY V"), "D AY V");
}

Schema shipped_schema();

TEST(Pronunciation, TheBritishVariantFollowsEveryListedPronunciation) {
  SpeechModelSources sources;
  sources.phrases = SourceFile("phrases.txt", "go forward\nstop after it\n");
  sources.values = SourceFile("values.txt", "MESSAGE: hi\nOBJECT: it\nROUTINE: hi\n");
  sources.samples_per_phrase = 1;
  sources.dictionaries.emplace_back("team.dict", "go G OW\nforward F AO R W ER D\nforward(2) F ER W ER D\n"
                                                 "stop S T AA P\nafter AE F T ER\nit IH T\nhi HH AY\n");
  const Schema schema = shipped_schema();
  EXPECT_EQ(build_speech_model(sources, schema).dictionary,
            "after AE F T ER\nafter(2) AA F T AH\n"
            "forward F AO R W ER D\nforward(2) F ER W ER D\nforward(3) F AO W AH D\nforward(4) F AH W AH D\n"
            "go G OW\nit IH T\nstop S T AA P\nstop(2) S T AO P\n");
  sources.british_variants = false;
  EXPECT_EQ(build_speech_model(sources, schema).dictionary,
            "after AE F T ER\nforward F AO R W ER D\nforward(2) F ER W ER D\ngo G OW\nit IH T\nstop S T AA P\n");
}

Schema shipped_schema() {
  DiagnosticList diagnostics;
  const SourceFile file("robot.xml", read_file(NLBTC_SOURCE_DIR "/data/schema/robot.xml"));
  std::optional<Schema> schema = load_schema(file, diagnostics);
  EXPECT_TRUE(schema && !diagnostics.has_errors());
  return schema ? *schema : Schema{};
}

// A corpus as the caller reads it (nlbtc speech-model: read_corpus, then the corrections).
Corpus corpus_of(const std::string& name, const std::string& text) {
  DiagnosticList diagnostics;
  Corpus corpus = read_corpus(SourceFile(name, text), diagnostics);
  EXPECT_FALSE(diagnostics.has_errors()) << render_all(diagnostics);
  return corpus;
}

SpeechModelSources tiny_sources() {
  SpeechModelSources sources;
  sources.corpora.push_back(corpus_of("corpus.tsv",
                                      "move s0 feet in the x direction\t( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )\n"
                                      "say s0 then find s1\t( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) ( find ( val lambda ( $1 ( s1 ) ) ) ) )\n"
                                      "run r0 3 times\t( seq ( repeat 3 ( run r0 ) ) )\n"));
  sources.phrases = SourceFile("phrases.txt", "# comment\n$VERB the $OBJECT\n");
  sources.values = SourceFile("values.txt",
                              "MESSAGE: hello there\nOBJECT: red box\nROUTINE: patrol\nVERB: grab | clean\n");
  sources.samples_per_corpus_line = 2;
  sources.samples_per_phrase = 3;
  return sources;
}

std::string joined(const WeightedSentence& sentence) {
  std::string line;
  for (const std::string& w : sentence.words) line += (line.empty() ? "" : " ") + w;
  return line;
}

TEST(TrainingText, PlaceholdersFilledByTheirPortsKind) {
  std::vector<std::string> lines;
  for (const WeightedSentence& s : speech_training_text(tiny_sources(), shipped_schema()))
    lines.push_back(joined(s) + " x" + std::to_string(s.count));
  ASSERT_EQ(lines.size(), 2u + 2u + 2u + 3u) << ::testing::PrintToString(lines);
  // The move's number is said as words, then the unit the corpus gives.
  EXPECT_TRUE(lines[0].rfind("move ", 0) == 0 && lines[0].find(" feet in the x direction x1") != std::string::npos)
      << lines[0];
  EXPECT_EQ(lines[2], "say hello there then find red box x1");
  EXPECT_EQ(lines[4], "run patrol three times x1");  // r0 is a routine name; the count is said as a word
  for (std::size_t i = 6; i < 9; ++i)
    EXPECT_TRUE(lines[i] == "grab the red box x1" || lines[i] == "clean the red box x1") << lines[i];
}

TEST(TrainingText, AnObjectPlaceholderIsSaidWithAnArticleUnlessAWordLeadsIt) {
  SpeechModelSources sources = tiny_sources();
  sources.corpora = {corpus_of("corpus.tsv",
                               "grab s0\t( seq ( grab ( val lambda ( $0 ( s0 ) ) ) ) )\n"
                               "grab item s0\t( seq ( grab ( val lambda ( $0 ( s0 ) ) ) ) )\n"
                               "say s0\t( seq ( say ( words lambda ( $0 ( s0 ) ) ) ) )\n")};
  sources.phrases = SourceFile("phrases.txt", "");
  sources.samples_per_corpus_line = 1;
  auto lines_of = [&] {
    std::vector<std::string> lines;
    for (const WeightedSentence& s : speech_training_text(sources, shipped_schema())) lines.push_back(joined(s));
    return lines;
  };
  // Without OBJECT_SAID, as before.
  EXPECT_EQ(lines_of(), (std::vector<std::string>{"grab red box", "grab item red box", "say hello there"}));
  sources.values = SourceFile("values.txt", sources.values.text() + "OBJECT_SAID: the $OBJECT\nOBJECT_LEAD: item\n");
  EXPECT_EQ(lines_of(), (std::vector<std::string>{"grab the red box", "grab item red box", "say hello there"}));
}

TEST(TrainingText, Deterministic) {
  const Schema schema = shipped_schema();
  EXPECT_EQ(build_speech_model(tiny_sources(), schema).arpa, build_speech_model(tiny_sources(), schema).arpa);
}

TEST(TrainingText, CorpusUtterancesWithUnknownWordsAreLeftOut) {
  SpeechModelSources sources = tiny_sources();
  sources.corpora.push_back(corpus_of("typos.tsv", "mvoe the box\t( seq ( move ( x lambda ( $0 ( s0 ) ) ) ) )\n"));
  sources.dictionaries.emplace_back("d.dict", "move M UW V\n");
  const SpeechModel model = build_speech_model(sources, shipped_schema());
  EXPECT_EQ(model.dropped_utterances, 4u);  // every corpus line has a word d.dict lacks
  EXPECT_EQ(model.arpa.find("mvoe"), std::string::npos);
  // Phrase and value words are kept and guessed.
  EXPECT_NE(std::find(model.guessed_words.begin(), model.guessed_words.end(), "grab"), model.guessed_words.end());
}

TEST(TrainingText, MalformedValuesAndPhrasesAreLocatedErrors) {
  const Schema schema = shipped_schema();
  SpeechModelSources sources = tiny_sources();
  sources.values = SourceFile("values.txt", "MESSAGE: hi\nnot a class line\n");
  try {
    (void)speech_training_text(sources, schema);
    ADD_FAILURE() << "no error";
  } catch (const SpeechModelError& e) {
    EXPECT_STREQ(e.what(), "values.txt:2:1: error: expected 'CLASS: value | value' with CLASS in capitals, found 'not a class line'");
  }
  sources = tiny_sources();
  sources.phrases = SourceFile("phrases.txt", "grab the $THING\n");
  try {
    (void)speech_training_text(sources, schema);
    ADD_FAILURE() << "no error";
  } catch (const SpeechModelError& e) {
    EXPECT_STREQ(e.what(), "phrases.txt:1:10: error: the value class $THING is not defined in values.txt");
  }
  sources = tiny_sources();
  sources.phrases = SourceFile("phrases.txt", "grab 3 boxes\n");
  try {
    (void)speech_training_text(sources, schema);
    ADD_FAILURE() << "no error";
  } catch (const SpeechModelError& e) {
    EXPECT_STREQ(e.what(), "phrases.txt:1:6: error: expected a lower-case word or $CLASS, found '3'");
  }
  sources = tiny_sources();
  sources.values = SourceFile("values.txt", "OBJECT: box\nROUTINE: patrol\n");
  EXPECT_THROW((void)speech_training_text(sources, schema), SpeechModelError);  // MESSAGE missing
  for (const char* weight : {"*0", "*x", "*101", "*"}) {
    sources = tiny_sources();
    sources.values = SourceFile("values.txt", "MESSAGE: hi\nVERB: grab | clean " + std::string(weight) + "\n");
    try {
      (void)speech_training_text(sources, schema);
      ADD_FAILURE() << "no error for " << weight;
    } catch (const SpeechModelError& e) {
      EXPECT_EQ(std::string(e.what()),
                "values.txt:2:20: error: expected a weight *N with N from 1 to 100, found '" + std::string(weight) + "'");
    }
  }
}

// The operators' common words are drawn more often than their rarer synonyms ("go *4 | strafe"): "go" was 1 of 13
// motion verbs, and the LM held "roll left" 20 times likelier than "go left" (bench/speech/README.md).
TEST(TrainingText, AWeightedValueIsDrawnAsIfListedThatManyTimes) {
  const Schema schema = shipped_schema();
  SpeechModelSources weighted = tiny_sources();
  weighted.values = SourceFile("values.txt", "MESSAGE: hello there\nOBJECT: red box\nROUTINE: patrol\nVERB: grab *3 | clean\n");
  weighted.samples_per_phrase = 400;
  SpeechModelSources listed = weighted;
  listed.values = SourceFile("values.txt", "MESSAGE: hello there\nOBJECT: red box\nROUTINE: patrol\nVERB: grab | grab | grab | clean\n");
  const std::vector<WeightedSentence> text = speech_training_text(weighted, schema);
  const std::vector<WeightedSentence> expected = speech_training_text(listed, schema);
  ASSERT_EQ(text.size(), expected.size());
  std::size_t grabs = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    EXPECT_EQ(joined(text[i]), joined(expected[i]));
    grabs += joined(text[i]) == "grab the red box";
  }
  EXPECT_GT(grabs, 250u);  // about 300 of the 400 fillings of "$VERB the $OBJECT"
  EXPECT_LT(grabs, 350u);
}

TEST(SpeechModelPaths, BesideTheModel) {
  EXPECT_EQ(speech_model_paths("model/robot.nlbtc").language_model, "model/robot.lm");
  EXPECT_EQ(speech_model_paths("model/robot.nlbtc").dictionary, "model/robot.dic");
  EXPECT_EQ(speech_model_paths("/a.b/robot").language_model, "/a.b/robot.lm");
  EXPECT_EQ(speech_model_paths("model/robot.nlbtc").acoustic_means, "model/robot.means");
}

// The adapted means are optional: taken from beside the model where they exist, and "none" turns them off.
TEST(SpeechModelPaths, TheAdaptedMeansComeFromBesideTheModelOnlyWhereTheyExist) {
  const std::string shipped = std::string(NLBTC_SOURCE_DIR) + "/model/robot.nlbtc";
  EXPECT_EQ(speech_model_paths({"", "", ""}, shipped).acoustic_means, std::string(NLBTC_SOURCE_DIR) + "/model/robot.means");
  EXPECT_EQ(speech_model_paths({"", "", "none"}, shipped).acoustic_means, "");
  EXPECT_EQ(speech_model_paths({"", "", "mine.means"}, shipped).acoustic_means, "mine.means");
  EXPECT_EQ(speech_model_paths({"", "", ""}, "/nonexistent/robot.nlbtc").acoustic_means, "");
}

TEST(SpeechModelPaths, OnlyWhatWasNotGivenComesFromBesideTheModel) {
  const SpeechModelPaths lm_given = speech_model_paths({"my.lm", "", ""}, "model/robot.nlbtc");
  EXPECT_EQ(lm_given.language_model, "my.lm");
  EXPECT_EQ(lm_given.dictionary, "model/robot.dic");
  const SpeechModelPaths dict_given = speech_model_paths({"", "my.dic", ""}, "model/robot.nlbtc");
  EXPECT_EQ(dict_given.language_model, "model/robot.lm");
  EXPECT_EQ(dict_given.dictionary, "my.dic");
}

}  // namespace
}  // namespace nlbtc::speech
