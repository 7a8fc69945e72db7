// Every table here was checked against the 1249 seed utterances
// (data/seed/{train,test}_data.txt); counts in comments are seed occurrences.
#include "lexicon.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <string>
#include <vector>

#include "nlbtc/text.hpp"

namespace nlbtc::text::lexicon {
namespace {

struct Rewrite {
  std::string_view from;
  std::string_view to;
};

// Spelling noise. Direction: what people type -> what the seed spells.
// The seed's own misspellings ("foward" 9, "ay" 8, "aquire" 8) are kept as
// they are; where the seed has ONLY the misspelled form, the correct spelling
// is mapped to it ("acquire" -> "aquire", "sentence" -> "senetence"). Rare seed
// typos whose correct form the seed also has are fixed ("taks" 1 -> "task" 366,
// "degreess" 1, "witth" 1, "pelase" 1), so normalize_anonymized() of the seed
// and anonymize() of typed text agree.
constexpr std::array spelling = {
    Rewrite{"acquire", "aquire"},     Rewrite{"sentence", "senetence"}, Rewrite{"taks", "task"},
    Rewrite{"tsak", "task"},          Rewrite{"degreess", "degrees"},   Rewrite{"degree", "degrees"},
    Rewrite{"degress", "degrees"},    Rewrite{"degres", "degrees"},     Rewrite{"witth", "with"},
    Rewrite{"pelase", "please"},      Rewrite{"plz", "please"},         Rewrite{"pls", "please"},
    Rewrite{"forwards", "forward"},   Rewrite{"foreward", "forward"},   Rewrite{"fwd", "forward"},
    Rewrite{"upward", "upwards"},     Rewrite{"downward", "downwards"}, Rewrite{"backward", "backwards"},
    Rewrite{"unit", "units"},         Rewrite{"untis", "units"},        Rewrite{"meter", "meters"},
    Rewrite{"metre", "meters"},       Rewrite{"metres", "meters"},      Rewrite{"inch", "inches"},
    Rewrite{"directon", "direction"}, Rewrite{"dirction", "direction"}, Rewrite{"drection", "direction"},
    Rewrite{"axis", "direction"},     Rewrite{"flaten", "flatten"},     Rewrite{"teh", "the"},
    Rewrite{"thne", "then"},          Rewrite{"u", "you"},              Rewrite{"thx", "thanks"},
    Rewrite{"ty", "thanks"},          Rewrite{"thn", "then"},           Rewrite{"sya", "say"},
    Rewrite{"fnd", "find"},           Rewrite{"grb", "grab"},           Rewrite{"mve", "move"},
    Rewrite{"trn", "turn"},           Rewrite{"lft", "left"},          Rewrite{"ara", "area"},          Rewrite{"manoeuvre", "maneuver"}, Rewrite{"afterward", "afterwards"},
};

// Short unit forms, only right after a number ("3 m", "3m"): "m" alone is no word.
constexpr std::array units_after_number = {
    Rewrite{"ft", "feet"},     Rewrite{"foot", "feet"},   Rewrite{"m", "meters"},
    Rewrite{"deg", "degrees"}, Rewrite{"degs", "degrees"}, Rewrite{"time", "times"},
};

// THE verb table of the text stage and the front end. Every verb here starts a
// command: a comma or "and" before one ends a phrase value, and a comma before
// one reads as "then". `names_action`: the verb says something the robot's
// schema does (the seed's verbs for move, flatten, say, clean, bring, find,
// grab and the tasks, and the constructs' run/repeat/retry/keep trying); the
// front end wants one of these (or an action's LF name, or a routine) in every
// clause it decodes, and suggests them for a misspelt word. The others are
// verbs people chain that no action of the default schema does ("find the buoy
// and touch it", "open the claw"): they end a phrase, and the clause is refused.
struct Verb {
  std::string_view word;
  bool names_action;
};
constexpr Verb verb_table[] = {
    Verb{"advance", true}, Verb{"ascend", true}, Verb{"announce", true}, Verb{"aquire", true}, Verb{"ay", true},
    Verb{"bring", true}, Verb{"carry", true}, Verb{"clean", true}, Verb{"collect", true}, Verb{"communicate", true},
    Verb{"conclude", true}, Verb{"declutter", true}, Verb{"deliver", true}, Verb{"descend", true},
    Verb{"detect", true}, Verb{"dive", true}, Verb{"do", true}, Verb{"escort", true}, Verb{"execute", true},
    Verb{"fetch", true}, Verb{"find", true}, Verb{"flatten", true}, Verb{"get", true}, Verb{"give", true},
    Verb{"go", true}, Verb{"grab", true}, Verb{"greet", true}, Verb{"guide", true}, Verb{"head", true},
    Verb{"keep", true}, Verb{"locate", true}, Verb{"look", true}, Verb{"maneuver", true}, Verb{"mention", true},
    Verb{"move", true}, Verb{"perform", true}, Verb{"pick", true}, Verb{"pitch", true}, Verb{"pivot", true},
    Verb{"prance", true}, Verb{"proceed", true}, Verb{"repeat", true}, Verb{"retrieve", true}, Verb{"retry", true},
    Verb{"rise", true}, Verb{"roll", true}, Verb{"rotate", true}, Verb{"run", true}, Verb{"say", true},
    Verb{"scrub", true}, Verb{"search", true}, Verb{"seek", true}, Verb{"shout", true}, Verb{"sink", true},
    Verb{"skidaddle", true}, Verb{"speak", true}, Verb{"spin", true}, Verb{"spot", true}, Verb{"stroll", true},
    Verb{"surface", true}, Verb{"swerve", true}, Verb{"swim", true}, Verb{"talk", true}, Verb{"tell", true},
    Verb{"tidy", true}, Verb{"tip", true}, Verb{"try", true}, Verb{"turn", true}, Verb{"utter", true},
    Verb{"veer", true}, Verb{"vocalize", true}, Verb{"walk", true}, Verb{"wash", true}, Verb{"weave", true},
    Verb{"yaw", true}, Verb{"zigzag", true}, Verb{"complete", true}, Verb{"climb", true}, Verb{"return", true},
    Verb{"level", true}, Verb{"saying", true}, Verb{"finish", true}, Verb{"pass", true}, Verb{"navigate", true},
    Verb{"yell", true}, Verb{"grasp", true},
    // verbs no action of the default schema does
    Verb{"take", false}, Verb{"call", false}, Verb{"touch", false}, Verb{"hit", false}, Verb{"bump", false},
    Verb{"ram", false}, Verb{"follow", false}, Verb{"track", false}, Verb{"approach", false}, Verb{"circle", false},
    Verb{"hold", false}, Verb{"wait", false}, Verb{"stop", false}, Verb{"hover", false}, Verb{"face", false},
    Verb{"push", false}, Verb{"pull", false}, Verb{"release", false}, Verb{"lift", false}, Verb{"raise", false},
    Verb{"lower", false}, Verb{"inspect", false}, Verb{"check", false}, Verb{"scan", false}, Verb{"come", false},
    Verb{"stay", false}, Verb{"open", false}, Verb{"close", false},
};

// Connectors, longest first so "and then" wins over "and". "then" 3004,
// "next" 134, "subsequently" 88, "afterwards" 34, "after" 8, "in addition" 4
// are in the seed and stay; other ways of saying them map onto those. The
// fallback words come from issue 5 and all read as "otherwise".
constexpr std::array connector_table = {
    Connector{"and if that fails", "otherwise", ConnectorStrength::Strong, true},
    // "before you X, Y" / "X after you Y": clause order, decided by the segmentation.
    Connector{"as soon as you", "once you", ConnectorStrength::Strong, false},
    Connector{"before you", "before you", ConnectorStrength::Strong, false},
    Connector{"after you", "after you", ConnectorStrength::Strong, false},
    Connector{"once you", "once you", ConnectorStrength::Strong, false},
    Connector{"when you", "when you", ConnectorStrength::Strong, false},
    Connector{"if that doesn't work", "otherwise", ConnectorStrength::Strong, true},
    Connector{"if that does not work", "otherwise", ConnectorStrength::Strong, true},
    Connector{"and after that", "afterwards", ConnectorStrength::Strong, false},
    Connector{"if that fails", "otherwise", ConnectorStrength::Strong, true},
    Connector{"if this fails", "otherwise", ConnectorStrength::Strong, true},
    Connector{"if it fails", "otherwise", ConnectorStrength::Strong, true},
    Connector{"if unsuccessful", "otherwise", ConnectorStrength::Strong, true},
    Connector{"failing that", "otherwise", ConnectorStrength::Strong, true},
    Connector{"and finally", "then", ConnectorStrength::Strong, false},
    Connector{"after that", "afterwards", ConnectorStrength::Strong, false},
    Connector{"after which", "then", ConnectorStrength::Strong, false},
    Connector{"followed by", "then", ConnectorStrength::Strong, false},
    Connector{"in addition", "in addition", ConnectorStrength::Weak, false},
    Connector{"and then", "then", ConnectorStrength::Strong, false},
    Connector{"or else", "otherwise", ConnectorStrength::Strong, true},
    Connector{"if not", "otherwise", ConnectorStrength::Strong, true},
    Connector{"then", "then", ConnectorStrength::Strong, false},
    Connector{"subsequently", "subsequently", ConnectorStrength::Strong, false},
    Connector{"afterwards", "afterwards", ConnectorStrength::Strong, false},
    Connector{"otherwise", "otherwise", ConnectorStrength::Strong, false},
    Connector{"else", "otherwise", ConnectorStrength::Strong, true},
    Connector{"finally", "then", ConnectorStrength::Strong, false},
    Connector{"lastly", "then", ConnectorStrength::Strong, false},
    Connector{"next", "next", ConnectorStrength::Weak, false},
    Connector{"after", "after", ConnectorStrength::Weak, false},
    Connector{"and", "and", ConnectorStrength::Weak, false},
    Connector{"or", "otherwise", ConnectorStrength::Weak, true},
};

// Dropped at the start of a clause, longest first. "please" 3, "could you" 8,
// "can you" 7, "may you" 4 and "robot" 3 are in the seed, but only before a
// few verbs (kept_openings); everywhere else the model never saw them.
constexpr std::string_view polite_table[] = {
    "i would like you to", "i'd like you to", "would you please", "could you please", "can you please",
    "will you please",     "would you kindly", "i want you to",   "i need you to",    "go ahead and",
    "may you please",      "robot please",     "hey robot",       "ok robot",         "okay robot",
    "could you",           "can you",          "would you",       "will you",         "may you",
    "you should",          "please",           "kindly",          "robot",            "hey",
    "okay",                "ok",               "first",           "yo",               "go and",
    "come and",
};

// polite prefix + next word exactly as in the seed: these stay untouched.
constexpr std::string_view kept_openings[] = {
    "can you bring",  "can you clean",  "can you speak",      "could you deliver", "could you give",
    "may you give",   "may you please clean", "robot please utter", "please rotate",
};

// "if you can't find the buoy, say lost" is "find the buoy otherwise say lost".
constexpr std::string_view failure_conditions[] = {
    "if you are unable to", "if you can not", "if you cannot", "if you can't", "if you fail to", "if unable to",
};

// "bring it back": a pronoun is no value.
constexpr std::string_view pronoun_words[] = {"it", "them", "that", "those", "these", "this", "one"};

// Adverbs that change nothing the robot is told: dropped like "please".
constexpr std::string_view fillers[] = {"please",   "kindly",     "thanks",     "thank you", "quickly", "slowly",
                                        "carefully", "gently",    "immediately", "right away", "asap",  "safely",
                                        "smoothly", "also",       "right now",  "now",        "real quick",
                                        // hesitations and chat openers typed or said around a command
                                        "uh",       "uhh",        "um",         "umm",        "er",      "hmm",
                                        "just",
                                        // "find the red buoy first, then grab it": an order word, not a name
                                        "first"};

// Longest first. "carry" is no trigger: the seed says "carry out the gate task" (5).
// Seed counts: say 739, speak 85, detect 106, locate 32, utter 13,
// tell me 10, aquire 8, look for 7, ay 8, communicate 5, vocalize 2, saying 4.
constexpr std::array trigger_table = {
    Trigger{"look for", ValueKind::Object},  Trigger{"search for", ValueKind::Object},
    Trigger{"pick up", ValueKind::Object},   Trigger{"clean up", ValueKind::Clean},
    Trigger{"tidy up", ValueKind::Clean},    Trigger{"say", ValueKind::Words},
    Trigger{"speak", ValueKind::Words},      Trigger{"tell", ValueKind::Words},
    Trigger{"utter", ValueKind::Words},      Trigger{"vocalize", ValueKind::Words},
    Trigger{"communicate", ValueKind::Words}, Trigger{"announce", ValueKind::Words},
    Trigger{"shout", ValueKind::Words},      Trigger{"mention", ValueKind::Words},
    Trigger{"saying", ValueKind::Words},     Trigger{"ay", ValueKind::Words},
    Trigger{"find", ValueKind::Object},      Trigger{"locate", ValueKind::Object},
    Trigger{"detect", ValueKind::Object},    Trigger{"aquire", ValueKind::Object},
    Trigger{"seek", ValueKind::Object},      Trigger{"spot", ValueKind::Object},
    Trigger{"bring", ValueKind::Object},     Trigger{"give", ValueKind::Object},
    Trigger{"deliver", ValueKind::Object},   Trigger{"fetch", ValueKind::Object},
    Trigger{"grab", ValueKind::Object},      Trigger{"get", ValueKind::Object},
    Trigger{"escort", ValueKind::Object},
    Trigger{"guide", ValueKind::Object},     Trigger{"retrieve", ValueKind::Object},
    Trigger{"collect", ValueKind::Object},   Trigger{"clean", ValueKind::Clean},
    Trigger{"wash", ValueKind::Clean},       Trigger{"scrub", ValueKind::Clean},
    Trigger{"declutter", ValueKind::Clean},  Trigger{"tidy", ValueKind::Clean},
    Trigger{"pick", ValueKind::Object},
};

// "tell me s0", "utter this statement s0", "by saying the phrase s0".
constexpr std::string_view words_qualifiers[] = {
    "me", "us", "the phrase", "the words", "the word", "the message", "this statement", "this senetence",
};
// "grab item s2" 59, "the thing s5" 79, "give to me s0" 14, "bring me s0" 7,
// "declutter area s3" 8, "wash this object s0" 3, "scrub obj s3" 1 ...
constexpr std::string_view object_qualifiers[] = {
    "to me",      "the thing", "the object", "the item", "the area",    "the target", "this object", "this thing",
    "this area",  "this room", "this space", "thing",    "object",      "item",       "target",      "area",
    "obj",        "me",        "us",         "up",
};

// "go find the s0 in the pool", "go bring the s0 from the pool", "detect s0 in
// the x direction", "give s0 to me", "bring object s0 over to me"; and where
// people say where the object is: "find the buoy near the gate" -> "buoy".
constexpr std::string_view tails[] = {
    "in the",   "from the", "to the",   "at the",  "near the", "on the",  "under the", "behind the",
    "by the",   "beside the", "next to", "in front of", "over to me", "to me", "for me", "over there",
};

// "clean s3 up" 20, "guide s4 over" 14, "go grab the s0 object" 10, "clean up s3 units" 4 (all clean obj).
constexpr std::string_view final_words[] = {"up", "over", "object", "item", "thing", "units"};

// The seed addresses speech: "say s0 to the girl", "say s1 to that person over
// there", "mention s0 to the judges" -- the value is s0 alone.
constexpr std::string_view addressees[] = {"to the", "to that", "to those"};

constexpr std::string_view small_numbers[] = {
    "zero",    "one",     "two",       "three",    "four",     "five",    "six",
    "seven",   "eight",   "nine",      "ten",      "eleven",   "twelve",  "thirteen",
    "fourteen", "fifteen", "sixteen",  "seventeen", "eighteen", "nineteen",
};
constexpr std::string_view tens[] = {"twenty", "thirty", "forty",  "fifty",
                                                  "sixty",  "seventy", "eighty", "ninety"};

template <typename Table>
std::string_view lookup(const Table& table, std::string_view word) {
  for (const Rewrite& entry : table)
    if (entry.from == word) return entry.to;
  return {};
}

}  // namespace

std::string_view unit_suffix(std::string_view suffix) {
  if (auto unit = lookup(units_after_number, suffix); !unit.empty()) return unit;
  for (std::string_view full : {"feet", "meters", "degrees", "units", "inches", "cm", "mm", "km", "yd", "in", "rad",
                                "yards", "radians", "centimeters", "millimeters", "kilometers"})
    if (suffix == full) return full;
  if (auto unit = lookup(spelling, suffix); unit == "meters" || unit == "degrees" || unit == "units") return unit;
  return {};
}

std::string_view respell(std::string_view word, bool after_number) {
  if (after_number)
    if (auto unit = lookup(units_after_number, word); !unit.empty()) return unit;
  if (auto fixed = lookup(spelling, word); !fixed.empty()) return fixed;
  return word;
}

bool is_command_verb(std::string_view word) {
  return std::any_of(std::begin(verb_table), std::end(verb_table), [&](const Verb& verb) { return verb.word == word; });
}

bool names_action(std::string_view word) {
  return std::any_of(std::begin(verb_table), std::end(verb_table),
                     [&](const Verb& verb) { return verb.names_action && verb.word == word; });
}



bool is_article(std::string_view word) { return word == "the" || word == "a" || word == "an"; }

std::optional<int> small_number_word(std::string_view word) {
  for (std::size_t i = 0; i < std::size(small_numbers); ++i)
    if (small_numbers[i] == word) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> tens_word(std::string_view word) {
  for (std::size_t i = 0; i < std::size(tens); ++i)
    if (tens[i] == word) return static_cast<int>(20 + 10 * i);
  return std::nullopt;
}

std::span<const Connector> connectors() { return connector_table; }
std::span<const std::string_view> polite_prefixes() { return polite_table; }
std::span<const std::string_view> kept_polite_openings() { return kept_openings; }
std::span<const std::string_view> filler_words() { return fillers; }
std::span<const std::string_view> failure_condition_prefixes() { return failure_conditions; }
bool is_pronoun(std::string_view word) {
  return std::find(std::begin(pronoun_words), std::end(pronoun_words), word) != std::end(pronoun_words);
}
std::span<const Trigger> triggers() { return trigger_table; }

std::span<const std::string_view> qualifiers(ValueKind kind) {
  if (kind == ValueKind::Words) return words_qualifiers;
  return object_qualifiers;
}

std::span<const std::string_view> object_tails() { return tails; }
std::span<const std::string_view> object_final_words() { return final_words; }
std::span<const std::string_view> speech_tails() { return addressees; }

}  // namespace nlbtc::text::lexicon

namespace nlbtc::text {

bool is_action_verb(std::string_view word) { return lexicon::names_action(word); }

std::vector<std::string> action_verbs() {
  std::vector<std::string> out;
  for (const lexicon::Verb& verb : lexicon::verb_table)
    if (verb.names_action) out.emplace_back(verb.word);
  return out;
}

}  // namespace nlbtc::text
