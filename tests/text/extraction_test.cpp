// Value-extraction tables: each row is typed text, the exact token sequence the
// model must read, and the exact value table, each value with the text it was
// written as (which checks the byte ranges).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nlbtc/text.hpp"

namespace nlbtc::text {
namespace {

struct Expected {
  BoundValue value;
  std::string written;  // text.substr(range) of the value
};

Expected N(double value, std::string spelling, std::string written) {
  return {ast::Number{value, std::move(spelling)}, std::move(written)};
}
Expected N(double value, const std::string& spelling) { return N(value, spelling, spelling); }
Expected S(std::string text, std::string written) { return {ast::String{std::move(text)}, std::move(written)}; }
Expected S(const std::string& text) { return S(text, text); }

struct Row {
  std::string typed;
  std::string tokens;
  std::vector<Expected> values;
  std::vector<long long> counts = {};
};

std::string describe(const BoundValue& value) {
  if (const auto* number = std::get_if<ast::Number>(&value))
    return "Number{" + std::to_string(number->value) + ", \"" + number->spelling + "\"}";
  return "String{\"" + std::get<ast::String>(value).text + "\"}";
}

// These tables are about which values are taken out; the unit each number
// carries is checked in canonical_test.cpp.
BoundValue without_unit(BoundValue value) {
  if (auto* number = std::get_if<ast::Number>(&value)) number->unit.clear();
  return value;
}

void check_rows(const std::vector<Row>& rows, const AnonymizeOptions& options = {}) {
  for (const Row& row : rows) {
    SCOPED_TRACE("typed: " + row.typed);
    const AnonymizeResult result = anonymize(row.typed, options);
    EXPECT_TRUE(result.ok()) << (result.errors.empty() ? "" : result.errors.front().message);
    EXPECT_EQ(result.utterance.joined(), row.tokens);
    ASSERT_EQ(result.utterance.values.size(), row.values.size());
    for (std::size_t k = 0; k < row.values.size(); ++k) {
      const ExtractedValue& got = result.utterance.values[k];
      EXPECT_EQ(without_unit(got.value), row.values[k].value) << "s" << k << ": got " << describe(got.value);
      ASSERT_LE(got.source.end, row.typed.size());
      EXPECT_EQ(row.typed.substr(got.source.begin, got.source.end - got.source.begin), row.values[k].written)
          << "s" << k;
    }
    std::vector<long long> counts;
    for (const RepeatCount& count : result.utterance.counts) counts.push_back(count.count);
    EXPECT_EQ(counts, row.counts);
  }
}

TEST(Extraction, TheBriefsExamples) {
  check_rows({
      {"Please move 2.5 feet in the X direction, then say \"gate passed\"!",
       "move s0 feet in the x direction then say s1",
       {N(2.5, "2.5"), S("gate passed", "\"gate passed\"")}},
      {"roll thirty degrees then say at depth then find the orange buoy, otherwise say lost",
       "roll s0 degrees then say s1 then find the s2 otherwise say s3",
       {N(30, "30", "thirty"), S("at depth"), S("orange buoy"), S("lost")}},
      {"could you bring object wrench and pitch -3 units", "bring object s0 and pitch s1 units",
       {S("wrench"), N(-3, "-3")}},
      {"yaw twenty five units", "yaw s0 units", {N(25, "25", "twenty five")}},
      {"say 'then we go' then flatten 0.75", "say s0 then flatten s1",
       {S("then we go", "'then we go'"), N(0.75, "0.75")}},
  });
}

TEST(Extraction, Numbers) {
  check_rows({
      {"move 2 feet in the x direction", "move s0 feet in the x direction", {N(2, "2")}},
      {"pitch -3 units", "pitch s0 units", {N(-3, "-3")}},
      {"flatten 0.75", "flatten s0", {N(0.75, "0.75")}},
      {"roll +4 degrees", "roll s0 degrees", {N(4, "4", "+4")}},
      {"flatten .5", "flatten s0", {N(0.5, "0.5", ".5")}},
      {"yaw -.5 units", "yaw s0 units", {N(-0.5, "-0.5", "-.5")}},
      {"move 007 in the x direction", "move s0 in the x direction", {N(7, "007")}},
      {"move 3ft in the z direction", "move s0 feet in the z direction", {N(3, "3")}},
      {"move 2.5m in the y direction", "move s0 meters in the y direction", {N(2.5, "2.5")}},
      {"move 4 ft in the y direction", "move s0 feet in the y direction", {N(4, "4")}},
      {"move 1 foot in the y direction", "move s0 feet in the y direction", {N(1, "1")}},
      {"roll 30\u00B0 then flatten 2", "roll s0 degrees then flatten s1", {N(30, "30"), N(2, "2")}},
      {"move 2. then flatten 3", "move s0 in the x direction then flatten s1", {N(2, "2"), N(3, "3")}},
      {"move upwards 3 4 in the z direction", "move upwards s0 s1 in the z direction", {N(3, "3"), N(4, "4")}},
      {"pitch 5 - 2 units", "pitch s0 s1 units", {N(5, "5"), N(2, "2")}},
      {"go to the 2nd gate", "go to the 2nd gate", {}},
  });
}

TEST(Extraction, NumberWords) {
  check_rows({
      {"yaw twenty-five units", "yaw s0 units", {N(25, "25", "twenty-five")}},
      {"flatten a hundred", "flatten s0", {N(100, "100", "a hundred")}},
      {"flatten one hundred", "flatten s0", {N(100, "100", "one hundred")}},
      {"roll zero degrees", "roll s0 degrees", {N(0, "0", "zero")}},
      {"roll Ninety degrees", "roll s0 degrees", {N(90, "90", "Ninety")}},
      {"move nineteen in the x direction", "move s0 in the x direction", {N(19, "19", "nineteen")}},
      {"pitch minus three units", "pitch s0 units", {N(-3, "-3", "minus three")}},
      {"pitch negative 3 units", "pitch s0 units", {N(-3, "-3", "negative 3")}},
      {"flatten half", "flatten s0", {N(0.5, "0.5", "half")}},
      {"flatten a half", "flatten s0", {N(0.5, "0.5", "a half")}},
      {"move two point five feet in the x direction", "move s0 feet in the x direction",
       {N(2.5, "2.5", "two point five")}},
      {"move two and a half feet in the x direction", "move s0 feet in the x direction",
       {N(2.5, "2.5", "two and a half")}},
      {"move twenty two then roll seven", "move s0 in the x direction then roll s1", {N(22, "22", "twenty two"), N(7, "7", "seven")}},
      {"move ten twenty in the x direction", "move s0 s1 in the x direction",
       {N(10, "10", "ten"), N(20, "20", "twenty")}},
  });
}

TEST(Extraction, QuotedStrings) {
  check_rows({
      {"say \"gate passed\"", "say s0", {S("gate passed", "\"gate passed\"")}},
      {"say \"Move 3 feet AND then stop\" then pitch 2 units", "say s0 then pitch s1 units",
       {S("Move 3 feet AND then stop", "\"Move 3 feet AND then stop\""), N(2, "2")}},
      {"say '3, 2, 1, go!' then flatten twenty", "say s0 then flatten s1",
       {S("3, 2, 1, go!", "'3, 2, 1, go!'"), N(20, "20", "twenty")}},
      {"say \"\" then flatten 1", "say s0 then flatten s1", {S("", "\"\""), N(1, "1")}},
      {"say '' then flatten 1", "say s0 then flatten s1", {S("", "''"), N(1, "1")}},
      {"say 'don't stop'", "say s0", {S("don't stop", "'don't stop'")}},
      {"say \u201Ccurly quotes\u201D", "say s0", {S("curly quotes", "\u201Ccurly quotes\u201D")}},
      {"say \u2018single curly\u2019 then flatten 1", "say s0 then flatten s1",
       {S("single curly", "\u2018single curly\u2019"), N(1, "1")}},
      {"find \"Orange Buoy\"", "find s0", {S("Orange Buoy", "\"Orange Buoy\"")}},
      {"find the 'green buoy' in the pool", "find the s0 in the pool", {S("green buoy", "'green buoy'")}},
      {"say   \"  two  spaces \"", "say s0", {S("  two  spaces ", "\"  two  spaces \"")}},
      {"say hello 'world'", "say s0 s1", {S("hello"), S("world", "'world'")}},
  });
}

TEST(Extraction, ApostrophesAreNoQuotes) {
  check_rows({
      {"say don't panic then flatten 2", "say s0 then flatten s1", {S("don't panic"), N(2, "2")}},
      {"find the robot's arm", "find the s0", {S("robot's arm")}},
      {"say the divers' signal", "say s0", {S("the divers' signal")}},
  });
}

TEST(Extraction, ObjectPhrasesAndArticles) {
  check_rows({
      {"find the orange buoy", "find the s0", {S("orange buoy")}},
      {"find an orange buoy", "find the s0", {S("orange buoy")}},
      {"Find A Red Flare", "find the s0", {S("Red Flare")}},
      {"locate orange buoy", "locate s0", {S("orange buoy")}},
      {"bring object wrench", "bring object s0", {S("wrench")}},
      {"bring the thing wrench", "bring the thing s0", {S("wrench")}},
      {"grab item net then say done", "grab item s0 then say s1", {S("net"), S("done")}},
      {"go find the red flare in the pool", "go find the s0 in the pool", {S("red flare")}},
      {"go bring the net from the pool", "go bring the s0 from the pool", {S("net")}},
      {"look for the gate marker", "look for the s0", {S("gate marker")}},
      {"give the wrench to me", "give the s0 to me", {S("wrench")}},
      {"give to me the wrench", "give to me the s0", {S("wrench")}},
      {"bring object rope over to me", "bring object s0 over to me", {S("rope")}},
      {"clean the tools up then yaw 3 units", "clean the s0 up then yaw s1 units", {S("tools"), N(3, "3")}},
      {"go grab the orange buoy object and say got it", "go grab the s0 object and say s1",
       {S("orange buoy"), S("got it")}},
      {"detect the flare in the x direction", "detect the s0 in the x direction", {S("flare")}},
      {"pick up thing rope", "pick up thing s0", {S("rope")}},
      {"clean up item hull", "clean up item s0", {S("hull")}},
      {"acquire the flare", "aquire the s0", {S("flare")}},
      {"find the red one", "find the s0", {S("red one")}},
      {"find buoy 3 then flatten 2", "find s0 then flatten s1", {S("buoy 3"), N(2, "2")}},
      {"wash this thing", "wash this thing", {}},
      {"scrub this object then flatten 2", "scrub this object then flatten s0", {N(2, "2")}},
      {"declutter this area", "declutter this area", {}},
      {"wash this object hull", "wash this object s0", {S("hull")}},
      {"do the gate task", "do the gate task", {}},
      {"find", "find", {}},
      {"find the", "find the", {}},
      {"grab the net and bring it back", "grab the s0 and bring s1", {S("net"), S("net", "it")}},
      {"find the buoy near the gate", "find the s0 near the gate", {S("buoy")}},
      {"bring the wrench to the surface", "bring the s0 to the surface", {S("wrench")}},
      {"find the red buoy and touch it", "find the s0 and touch it", {S("red buoy")}},
  });
}

TEST(Extraction, SpeechPhrases) {
  check_rows({
      {"tell me good morning", "tell me s0", {S("good morning")}},
      {"say the end", "say s0", {S("the end")}},
      {"Say Hello World", "say s0", {S("Hello World")}},
      {"say   lots   of   space  ", "say s0", {S("lots of space", "lots   of   space")}},
      {"utter this statement all clear", "utter this statement s0", {S("all clear")}},
      {"greet the judge by saying the phrase welcome", "greet the judge by saying the phrase s0", {S("welcome")}},
      {"say 3 cheers", "say s0", {S("3 cheers")}},
      {"say twenty five", "say s0", {S("twenty five")}},
      {"say hi to the judges", "say s0 to the judges", {S("hi")}},
      {"say hello please", "say s0", {S("hello")}},
  });
}

// A speech verb with nothing after it used to reach the model, which then
// guessed another action (a bare "say" became the gate task). It is an error
// at the verb; the rest of the command is still read.
TEST(Extraction, SpeechVerbWithNothingToSayIsAnError) {
  for (const auto& [typed, offset] : std::vector<std::pair<std::string, std::size_t>>{
           {"say", 0}, {"say then flatten 2", 0}, {"flatten 2 then say", 15}, {"say please", 0}}) {
    SCOPED_TRACE("typed: " + typed);
    const AnonymizeResult result = anonymize(typed);
    ASSERT_EQ(result.errors.size(), 1u);
    EXPECT_EQ(result.errors.front().offset, offset);
    EXPECT_EQ(result.errors.front().message, "nothing to say: put the words after it, e.g. say \"ready\"");
  }
  EXPECT_TRUE(anonymize("say \"\"").ok());  // an empty quote is something to say: silence, on purpose
  EXPECT_TRUE(anonymize("say 3").ok());
}

TEST(Extraction, PhrasesEndAtEachConnector) {
  check_rows({
      {"say hello then flatten 2", "say s0 then flatten s1", {S("hello"), N(2, "2")}},
      {"say hello and then flatten 2", "say s0 then flatten s1", {S("hello"), N(2, "2")}},
      {"say hello and flatten 2", "say s0 and flatten s1", {S("hello"), N(2, "2")}},
      {"say hello next flatten 2", "say s0 next flatten s1", {S("hello"), N(2, "2")}},
      {"say hello afterwards flatten 2", "say s0 afterwards flatten s1", {S("hello"), N(2, "2")}},
      {"say hello after that flatten 2", "say s0 afterwards flatten s1", {S("hello"), N(2, "2")}},
      {"say hello subsequently flatten 2", "say s0 subsequently flatten s1", {S("hello"), N(2, "2")}},
      {"say hello after flatten 2", "say s0 after flatten s1", {S("hello"), N(2, "2")}},
      {"say hello followed by flatten 2", "say s0 then flatten s1", {S("hello"), N(2, "2")}},
      {"find the buoy otherwise say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"find the buoy or else say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"find the buoy if that fails say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"find the buoy, else say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"say hello or say goodbye", "say s0 otherwise say s1", {S("hello"), S("goodbye")}},
      {"find the buoy; if that fails roll 30 degrees", "find the s0 otherwise roll s1 degrees",
       {S("buoy"), N(30, "30")}},
      {"find the buoy, say lost", "find the s0 then say s1", {S("buoy"), S("lost")}},
      {"say hello, flatten 2", "say s0 then flatten s1", {S("hello"), N(2, "2")}},
      {"say hello. Flatten 2!", "say s0 then flatten s1", {S("hello"), N(2, "2")}},
      {"say hello.", "say s0", {S("hello")}},
      {"say hello 3 times", "say s0 3 times", {S("hello")}, {3}},
      {"say ping twice", "say s0 2 times", {S("ping")}, {2}},
      {"say hello do the gate task", "say s0 do the gate task", {S("hello")}},
      {"say hello move 3 feet in the x direction", "say s0 move s1 feet in the x direction",
       {S("hello"), N(3, "3")}},
      {"say hello bring thing rope", "say s0 bring thing s1", {S("hello"), S("rope")}},
      // "and" / "or" / a comma end a phrase only before a command.
      {"say salt and pepper then flatten 2", "say s0 then flatten s1", {S("salt and pepper"), N(2, "2")}},
      {"say black or white", "say s0", {S("black or white")}},
      {"say hello, world then flatten 2", "say s0 then flatten s1", {S("hello, world"), N(2, "2")}},
      {"find the salt and pepper, then say found", "find the s0 then say s1", {S("salt and pepper"), S("found")}},
  });
}

TEST(Extraction, Normalization) {
  check_rows({
      {"  MOVE   2\tfeet  in the X   direction  ", "move s0 feet in the x direction", {N(2, "2")}},
      {"Please move 2 feet in the x direction", "move s0 feet in the x direction", {N(2, "2")}},
      {"kindly flatten 2 please", "flatten s0", {N(2, "2")}},
      {"would you please yaw 3 units, thanks", "yaw s0 units", {N(3, "3")}},
      {"Robot, please flatten 2", "flatten s0", {N(2, "2")}},
      {"first move 2 in the x direction then say done", "move s0 in the x direction then say s1",
       {N(2, "2"), S("done")}},
      {"flatten 2 and please say done", "flatten s0 and say s1", {N(2, "2"), S("done")}},
      // polite openings the seed has stay as they are
      {"could you deliver me the wrench", "could you deliver me the s0", {S("wrench")}},
      {"may you give me the wrench and move 2 in the x direction", "may you give me the s0 and move s1 in the x direction",
       {S("wrench"), N(2, "2")}},
      {"can you speak hello", "can you speak s0", {S("hello")}},
      {"please rotate 30 degrees", "yaw s0 degrees", {N(30, "30")}},
      {"can you clean this object", "can you clean this object", {}},
      // spelling: to the seed's vocabulary, and the seed's own noise still passes
      {"move foward 2 in the x direction", "move forward s0 in the x direction", {N(2, "2")}},
      {"move forwards 2 in the x direction", "move forward s0 in the x direction", {N(2, "2")}},
      {"pitch 3 degreess", "pitch s0 degrees", {N(3, "3")}},
      {"roll 1 degree", "roll s0 degrees", {N(1, "1")}},
      {"do the competition taks", "do the competition task", {}},
      {"ay hello then flatten 2", "ay s0 then flatten s1", {S("hello"), N(2, "2")}},
      // "along" is no word of the seed (nor of the model): the seed's "in the x direction"
      {"move 2 along the x axis", "move s0 in the x direction", {N(2, "2")}},
      {"move 2 in the x-direction", "move s0 in the x direction", {N(2, "2")}},
      {"move 2 (slowly) in the x direction", "move s0 in the x direction", {N(2, "2")}},
      {"move 2 & flatten 3", "move s0 in the x direction and flatten s1", {N(2, "2"), N(3, "3")}},
      {"move 1.5 feet in the x direction, 2 feet in the y direction",
       "move s0 feet in the x direction and s1 feet in the y direction", {N(1.5, "1.5"), N(2, "2")}},
      {"", "", {}},
      {"   \t ", "", {}},
      {"!!! ,,, ...", "", {}},
  });
}

TEST(Extraction, RepeatRetryFallbackAndLabels) {
  check_rows({
      {"pitch 10 units 3 times", "pitch s0 units 3 times", {N(10, "10")}, {3}},
      {"repeat 2 times: say ping then flatten 1", "repeat 2 times say s0 then flatten s1", {S("ping"), N(1, "1")}, {2}},
      {"repeat three times: say ping", "repeat 3 times say s0", {S("ping")}, {3}},
      {"keep trying to find the gate up to 4 times", "keep trying to find the s0 up to 4 times", {S("gate")}, {4}},
      {"retry 2 times to grab object net", "retry 2 times to grab object s0", {S("net")}, {2}},
      {"run patrol twice", "run patrol 2 times", {}, {2}},
      {"flatten 2 thrice", "flatten s0 3 times", {N(2, "2")}, {3}},
      {"bring object wrench or else say missing", "bring object s0 otherwise say s1", {S("wrench"), S("missing")}},
      {"say start then detect the flare otherwise do the gate task",
       "say s0 then detect the s1 otherwise do the gate task", {S("start"), S("flare")}},
      {"find the green buoy, otherwise perform the goal task", "find the s0 otherwise perform the goal task",
       {S("green buoy")}},
      {"move 2.5 times in the x direction", "move s0 times in the x direction", {N(2.5, "2.5")}},
      // the phrasings of data/templates/constructs.txt
      {"find the buoy if that fails then say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"find the buoy and if that does not work say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"find the buoy and if it fails say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"find the buoy failing that say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"try to find the flare otherwise say lost", "try to find the s0 otherwise say s1", {S("flare"), S("lost")}},
      {"keep trying to find the gate at most 4 times", "keep trying to find the s0 at most 4 times", {S("gate")}, {4}},
      {"try up to 3 times to grab object net", "try up to 3 times to grab object s0", {S("net")}, {3}},
      {"retry find the buoy up to 3 times", "retry find the s0 up to 3 times", {S("buoy")}, {3}},
      {"say ping 3 times in a row", "say s0 3 times in a row", {S("ping")}, {3}},
      {"flatten 2 once", "flatten s0 once", {N(2, "2")}},
      {"If you can't find the buoy, say lost", "find the s0 otherwise say s1", {S("buoy"), S("lost")}},
      {"if you cannot grab object net then say missing", "grab object s0 otherwise say s1", {S("net"), S("missing")}},
  });
}

TEST(Extraction, RoutineNamesBecomeR) {
  AnonymizeOptions options;
  options.routines = {"patrol", "sweep"};
  const std::string typed = "do patrol then run Sweep twice then do patrol, then say patrol";
  const AnonymizeResult result = anonymize(typed, options);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.utterance.joined(), "do r0 then run r1 2 times then do r0 then say s0");
  ASSERT_EQ(result.utterance.routines.size(), 2u);
  EXPECT_EQ(result.utterance.routines[0].name, "patrol");
  EXPECT_EQ(result.utterance.routines[0].source, (ByteRange{3, 9}));
  EXPECT_EQ(result.utterance.routines[1].name, "sweep");
  EXPECT_EQ(result.utterance.routines[1].source, (ByteRange{19, 24}));
  EXPECT_EQ(result.utterance.bound_values(), std::vector<BoundValue>{ast::String{"patrol"}});  // speech stays speech
  EXPECT_EQ(anonymize("do patrol").utterance.joined(), "do patrol");  // unknown routine: a plain word
}

TEST(Extraction, LabelsNameARoutine) {
  const std::string typed = "patrol: move 5 feet in the x direction then yaw 180 units";
  const AnonymizeResult result = anonymize(typed);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.utterance.joined(), "move s0 feet in the x direction then yaw s1 units");
  ASSERT_TRUE(result.utterance.label.has_value());
  EXPECT_EQ(*result.utterance.label, "patrol");
  EXPECT_EQ(result.utterance.label_source, (ByteRange{0, 6}));
  // A speech verb before a colon is no label; other words may name a routine.
  const AnonymizeResult not_label = anonymize("say: hello");
  EXPECT_FALSE(not_label.utterance.label.has_value());
  EXPECT_EQ(not_label.utterance.joined(), "say s0");
  const AnonymizeResult search = anonymize("Search: find the buoy then say found");
  EXPECT_EQ(search.utterance.label.value_or("<none>"), "search");
  EXPECT_EQ(search.utterance.joined(), "find the s0 then say s1");
  EXPECT_FALSE(anonymize("patrol:").utterance.label.has_value());  // nothing to define
}

TEST(Extraction, CountsAsPlaceholders) {
  AnonymizeOptions options;
  options.counts = CountStyle::Placeholder;
  check_rows(
      {
          {"pitch 10 units 3 times", "pitch s0 units s1 times", {N(10, "10"), N(3, "3")}, {3}},
          {"run patrol twice", "run patrol s0 times", {N(2, "2", "twice")}, {2}},
      },
      options);
}

TEST(Extraction, OptionsForFallbackAndArticles) {
  AnonymizeOptions literal_fallback;
  literal_fallback.canonical_fallback = false;
  check_rows({{"find the buoy or else say lost", "find the s0 or else say s1", {S("buoy"), S("lost")}}},
             literal_fallback);
  AnonymizeOptions no_articles;
  no_articles.keep_articles = false;
  check_rows({{"find the orange buoy in the pool", "find s0 in the pool", {S("orange buoy")}}}, no_articles);
}

TEST(Extraction, BoundValuesFeedBindPlaceholders) {
  const AnonymizeResult result = anonymize("move 2.5 feet in the x direction then say \"gate passed\"");
  const std::vector<BoundValue> expected = {ast::Number{2.5, "2.5", "ft"}, ast::String{"gate passed"}};
  EXPECT_EQ(result.utterance.bound_values(), expected);
}

TEST(Extraction, NormalizeAnonymizedKeepsPlaceholders) {
  EXPECT_EQ(normalize_anonymized("Please move s0 feet in the X direction, then say s1!"),
            "move s0 feet in the x direction then say s1");
  EXPECT_EQ(normalize_anonymized("find the thing s5 or else say s6"), "find the thing s5 otherwise say s6");
  EXPECT_EQ(normalize_anonymized("acquire s0 and pitch s1 units twice"), "aquire s0 and pitch s1 units 2 times");
  EXPECT_EQ(normalize_anonymized("locate five of s0 in the pool"), "locate five of s0 in the pool");
}

}  // namespace
}  // namespace nlbtc::text
