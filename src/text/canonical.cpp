// Operator wording -> the seed's wording, with units and directions attached to
// the numbers (canonical.hpp). Every rewrite keeps the byte range of the words
// it replaces, so diagnostics still point at what the user typed.
#include "canonical.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <optional>
#include <string>

#include "lexicon.hpp"

namespace nlbtc::text::detail {
namespace {

enum class Motion { Translate, Yaw, Pitch, Roll };

struct Verb {
  std::string_view words;
  Motion motion;
  std::string_view implied;  // a translation direction the verb itself says ("dive": down)
  bool needs_direction;      // "pivot" is the seed's roll word; only "pivot left" is a turn
};

// Longest first within a first word.
constexpr std::array verbs = {
    Verb{"back up", Motion::Translate, "back", false},    Verb{"come up", Motion::Translate, "up", false},
    Verb{"go deeper", Motion::Translate, "down", false},  Verb{"move", Motion::Translate, "", false},
    Verb{"go", Motion::Translate, "", false},             Verb{"drive", Motion::Translate, "", false},
    Verb{"travel", Motion::Translate, "", false},         Verb{"swim", Motion::Translate, "", false},
    Verb{"head", Motion::Translate, "", false},           Verb{"proceed", Motion::Translate, "", false},
    Verb{"walk", Motion::Translate, "", false},           Verb{"stroll", Motion::Translate, "", false},
    Verb{"cruise", Motion::Translate, "", false},         Verb{"navigate", Motion::Translate, "", false},
    Verb{"shift", Motion::Translate, "", false},          Verb{"slide", Motion::Translate, "", false},
    Verb{"strafe", Motion::Translate, "", false},         Verb{"translate", Motion::Translate, "", false},
    Verb{"continue", Motion::Translate, "", false},       Verb{"sail", Motion::Translate, "", false},
    Verb{"glide", Motion::Translate, "", false},          Verb{"maneuver", Motion::Translate, "", false},
    Verb{"motor", Motion::Translate, "", false},          Verb{"thrust", Motion::Translate, "", false},
    Verb{"advance", Motion::Translate, "forward", false}, Verb{"dive", Motion::Translate, "down", false},
    Verb{"descend", Motion::Translate, "down", false},    Verb{"sink", Motion::Translate, "down", false},
    Verb{"submerge", Motion::Translate, "down", false},   Verb{"drop", Motion::Translate, "down", false},
    Verb{"ascend", Motion::Translate, "up", false},       Verb{"rise", Motion::Translate, "up", false},
    Verb{"climb", Motion::Translate, "up", false},        Verb{"surface", Motion::Translate, "up", false},
    Verb{"reverse", Motion::Translate, "back", false},    Verb{"retreat", Motion::Translate, "back", false},
    Verb{"turn", Motion::Yaw, "", false},                 Verb{"rotate", Motion::Yaw, "", false},
    Verb{"spin", Motion::Yaw, "", false},                 Verb{"veer", Motion::Yaw, "", true},
    Verb{"yaw", Motion::Yaw, "", false},                  Verb{"swing", Motion::Yaw, "", false},
    Verb{"swivel", Motion::Yaw, "", false},               Verb{"pivot", Motion::Yaw, "", true},
    Verb{"steer", Motion::Yaw, "", true},                 Verb{"pitch", Motion::Pitch, "", false},
    Verb{"tilt", Motion::Pitch, "", true},                Verb{"nose", Motion::Pitch, "", true},
    Verb{"roll", Motion::Roll, "", false},                Verb{"bank", Motion::Roll, "", true},
};

struct Direction {
  std::string_view words;
  std::string_view translation;  // forward back left right up down, or "" (rotation only)
  std::string_view sense;        // left right up down for a rotation
};

constexpr std::array directions = {
    // longest first
    Direction{"to the port side", "left", "left"},  Direction{"to the starboard side", "right", "right"},
    Direction{"to port side", "left", "left"},      Direction{"to starboard side", "right", "right"},
    Direction{"to the left side", "left", "left"},  Direction{"to the right side", "right", "right"},
    Direction{"to the left", "left", "left"},       Direction{"to the right", "right", "right"},
    Direction{"to your left", "left", "left"},      Direction{"to your right", "right", "right"},
    Direction{"to port", "left", "left"},           Direction{"to starboard", "right", "right"},
    Direction{"to left", "left", "left"},           Direction{"to right", "right", "right"},
    Direction{"straight ahead", "forward", ""},     Direction{"counter clockwise", "", "left"},
    Direction{"anti clockwise", "", "left"},        Direction{"counterclockwise", "", "left"},
    Direction{"anticlockwise", "", "left"},         Direction{"ccw", "", "left"},
    Direction{"clockwise", "", "right"},            Direction{"cw", "", "right"},
    Direction{"in reverse", "back", ""},            Direction{"forward", "forward", ""},
    Direction{"ahead", "forward", ""},              Direction{"straight", "forward", ""},
    Direction{"onward", "forward", ""},             Direction{"onwards", "forward", ""},
    Direction{"back", "back", ""},                  Direction{"backwards", "back", ""},
    Direction{"reverse", "back", ""},               Direction{"left", "left", "left"},
    Direction{"port", "left", "left"},              Direction{"right", "right", "right"},
    Direction{"starboard", "right", "right"},       Direction{"up", "up", "up"},
    Direction{"upwards", "up", "up"},               Direction{"down", "down", "down"},
    Direction{"downwards", "down", "down"},         Direction{"deeper", "down", ""},
    Direction{"further down", "down", ""},
};

struct UnitWord {
  std::string_view word;
  std::string_view unit;   // canonical, "" for "units"
  std::string_view token;  // what the model reads (a unit word of the seed)
};

constexpr std::array unit_words = {
    UnitWord{"meters", "m", "meters"},       UnitWord{"m", "m", "meters"},
    UnitWord{"cm", "cm", "meters"},          UnitWord{"centimeters", "cm", "meters"},
    UnitWord{"centimeter", "cm", "meters"},  UnitWord{"centimetres", "cm", "meters"},
    UnitWord{"centimetre", "cm", "meters"},  UnitWord{"mm", "mm", "meters"},
    UnitWord{"millimeters", "mm", "meters"}, UnitWord{"millimeter", "mm", "meters"},
    UnitWord{"millimetres", "mm", "meters"}, UnitWord{"millimetre", "mm", "meters"},
    UnitWord{"km", "km", "meters"},          UnitWord{"kilometers", "km", "meters"},
    UnitWord{"kilometer", "km", "meters"},   UnitWord{"kilometres", "km", "meters"},
    UnitWord{"kilometre", "km", "meters"},   UnitWord{"feet", "ft", "feet"},
    UnitWord{"inches", "in", "inches"},      UnitWord{"yd", "yd", "meters"},
    UnitWord{"yards", "yd", "meters"},       UnitWord{"yard", "yd", "meters"},
    UnitWord{"degrees", "deg", "degrees"},   UnitWord{"radians", "rad", "degrees"},
    UnitWord{"radian", "rad", "degrees"},    UnitWord{"rad", "rad", "degrees"},
    UnitWord{"rads", "rad", "degrees"},      UnitWord{"units", "", "units"},
};

// The seed's verbs and direction words in "VERB [DIR] s0 in the x direction"
// (move 786, advance 141, walk 27, proceed 12; forward 37, backwards 14, downwards 13,
// foward 9, upwards 8, back 7, up 5): kept there; any other verb reads "move", any other
// direction word is dropped (its sense is on the number).
constexpr std::string_view seed_translation_verbs[] = {"move", "advance", "walk", "proceed", "go", "stroll",
                                                       "maneuver"};
constexpr std::string_view seed_axis_directions[] = {"forward", "foward", "backwards", "back",
                                                     "up",      "upwards", "downwards"};

// Verbs operators use that the seed (so the model) never says, read as the
// seed's verb for the same action. None of them occurs in the seed; "carry" does
// only as "carry out the gate task", which stays.
struct Synonym {
  std::string_view words;
  std::string_view seed_verb;
};
constexpr std::array verb_synonyms = {
    Synonym{"search for", "find"}, Synonym{"hunt for", "find"},   Synonym{"look around for", "find"},
    Synonym{"scan for", "find"},   Synonym{"seek", "find"},       Synonym{"spot", "find"},
    Synonym{"fetch", "bring"},     Synonym{"retrieve", "bring"},  Synonym{"carry", "bring"},
    Synonym{"return", "bring"},    Synonym{"collect", "grab"},    Synonym{"grasp", "grab"},
    Synonym{"grip", "grab"},       Synonym{"announce", "say"},    Synonym{"shout", "say"},
    Synonym{"yell", "say"},        Synonym{"declare", "say"},     Synonym{"broadcast", "say"},
    Synonym{"get", "grab"},
};

// Dropped right before a number said with a motion: "like 2 meters", "about 90 degrees".
constexpr std::string_view approximations[] = {"like",   "about",  "around", "roughly", "approximately",
                                                "approx", "some",   "maybe",  "just",    "exactly",
                                                "precisely", "by", "for", "another", "an extra", "a further",
                                                // "move sideways 2 m to the left": the direction comes after
                                                "sideways"};

// Structural words a typo may be fixed to (4+ letters, so "go" or "up" never are).
constexpr std::string_view typo_targets[] = {
    "move",     "turn",      "rotate",     "forward",   "backwards", "back",      "left",       "right",     "down",
    "dive",     "descend",   "ascend",     "rise",      "climb",     "surface",    "submerge",  "degrees",
    "meters",   "feet",      "inches",     "radians",   "centimeters", "yards",    "direction", "then",
    "otherwise", "afterwards", "find",     "locate",    "detect",    "grab",       "bring",     "deliver",
    "fetch",    "clean",     "wash",       "scrub",     "flatten",   "pitch",      "roll",      "spin",
    "advance",  "proceed",   "gate",       "goal",      "task",      "repeat",     "retry",     "times",
    "twice",    "search",    "look",       "pick",      "collect",   "retrieve",   "speak",     "tell",
    "announce", "around",    "quarter",    "half",      "clockwise", "counterclockwise", "reverse", "ahead",
    "straight", "starboard", "swim",       "drive",     "head",      "through",    "after",     "first",
    "please",   "again",     "declutter",  "tidy",      "keep",      "trying",     "until",     "succeeds",
};

// Ordinary words near a target ("when" / "then", "fine" / "find"): never "fixed".
constexpr std::string_view common_words[] = {
    "when",  "than",  "thin",  "them",  "they",  "there", "here",  "where", "were",  "what",  "with",  "will",
    "would", "could", "should", "have", "hold",  "some",  "same",  "more",  "most",  "fine",  "kind",  "mind",
    "wind",  "five",  "nine",  "hand",  "land",  "sand",  "band",  "bond",  "fund",  "found", "sound", "round",
    "tight", "light", "night", "sight", "might", "fight", "eight", "lift",  "loft",  "soft",  "gift",  "dove",
    "drove", "dime",  "time",  "tame",  "came",  "game",  "name",  "same",  "late",  "rate",  "date",  "mate",
    "hate",  "gale",  "goat",  "coal",  "foal",  "role",  "poll",  "toll",  "doll",  "bull",  "tell",  "bell",
    "well",  "sell",  "fell",  "cell",  "tall",  "ball",  "wall",  "call",  "fall",  "hall",  "mall",  "pall",
    "love",  "cove",  "stove", "mode",  "more",  "mote",  "rode",  "pinch", "patch", "batch", "catch", "watch",
    "switch", "stitch", "ditch", "itch", "speck", "sped",  "task",  "mask",  "cask",  "bask",  "tusk",  "desk",
    "lock",  "rock",  "sock",  "dock",  "lick",  "pack",  "back",  "rack",  "tack",  "lack",  "sack",  "deck",
    "neck",  "peck",  "tick",  "kick",  "pick",  "seek",  "week",  "book",  "cook",  "hook",  "took",  "wash",
    "dish",  "fish",  "wish",  "cash",  "bash",  "mash",  "rash",  "lash",  "clear", "clan",  "clam",  "clap",
    "gates", "goals", "grub",  "crab",  "drab",  "grad",  "bread", "breed", "brink", "bridge", "ring",  "bring",
    "fresh", "flash", "flesh", "lean",  "bean",  "mean",  "dean",  "seen",  "teen",  "keen",  "seed",  "feed",
    "need",  "deed",  "reed",  "weed",  "feel",  "heel",  "peel",  "reel",  "steel", "wheel", "foot",  "boot",
    "hoot",  "loot",  "root",  "soot",  "halt",  "malt",  "salt",  "calf",  "hall",  "hale",  "hole",  "pole",
    "mole",  "sole",  "dole",  "tube",  "cube",  "lube",  "dune",  "tune",  "june",  "lune",  "rune",  "prune",
    "this",  "that",  "these", "those", "then",  "into",  "onto",  "unto",  "upon",  "over",  "under", "left",
    "right", "down",  "move",  "turn",  "roll",  "head",  "heat",  "beat",  "meat",  "neat",  "seat",  "feat",
};

std::size_t edit_distance_at_most_one(std::string_view a, std::string_view b) {
  // 0: equal, 1: one substitution, insertion, deletion or adjacent transposition, 2: more.
  if (a == b) return 0;
  if (a.size() == b.size()) {
    std::size_t first = 0;
    while (a[first] == b[first]) ++first;
    if (a.substr(first + 1) == b.substr(first + 1)) return 1;
    if (first + 1 < a.size() && a[first] == b[first + 1] && a[first + 1] == b[first] &&
        a.substr(first + 2) == b.substr(first + 2))
      return 1;
    return 2;
  }
  if (a.size() + 1 == b.size()) std::swap(a, b);
  if (b.size() + 1 != a.size()) return 2;
  std::size_t first = 0;
  while (first < b.size() && a[first] == b[first]) ++first;
  return a.substr(first + 1) == b.substr(first) ? 1 : 2;
}

bool in(std::string_view word, const auto& table) {
  return std::find(std::begin(table), std::end(table), word) != std::end(table);
}

bool is_placeholder_text(std::string_view word) {
  return word.size() >= 2 && word[0] == 's' &&
         std::all_of(word.begin() + 1, word.end(), [](char c) { return c >= '0' && c <= '9'; });
}

Item word_item(std::string text, ByteRange source) {
  Item item;
  item.kind = ItemKind::Word;
  item.text = std::move(text);
  item.source = source;
  return item;
}

class Canonicalizer {
 public:
  Canonicalizer(std::vector<Item>& items, bool placeholders_are_numbers)
      : items_(items), placeholders_are_numbers_(placeholders_are_numbers) {}

  void run() {
    read_gerunds();
    attach_units();
    std::vector<Item> out;
    out.reserve(items_.size() + 8);
    std::size_t i = 0;
    while (i < items_.size()) {
      if (std::optional<std::size_t> next = rewrite_at(i, out)) {
        i = *next;
      } else {
        out.push_back(items_[i++]);  // a copy: clause_start() looks back at items_
      }
    }
    items_ = std::move(out);
  }

 private:
  bool word_is(std::size_t k, std::string_view word) const {
    return k < items_.size() && items_[k].kind == ItemKind::Word && items_[k].text == word;
  }
  bool is_number(std::size_t k) const {
    if (k >= items_.size()) return false;
    if (items_[k].kind == ItemKind::Number) return true;
    return placeholders_are_numbers_ && items_[k].kind == ItemKind::Word && is_placeholder_text(items_[k].text);
  }

  std::size_t match(std::size_t k, std::string_view pattern) const {
    std::size_t count = 0;
    while (!pattern.empty()) {
      const std::size_t space = pattern.find(' ');
      if (!word_is(k + count, pattern.substr(0, space))) return 0;
      ++count;
      pattern = space == std::string_view::npos ? std::string_view{} : pattern.substr(space + 1);
    }
    return count;
  }

  // "3 meters": the unit goes onto the number; its word stays for the model
  // unless a rewrite drops it. "3 in the x direction" is no unit.
  void attach_units() {
    for (std::size_t k = 0; k + 1 < items_.size(); ++k) {
      if (!is_number(k) || items_[k + 1].kind != ItemKind::Word) continue;
      const std::string& word = items_[k + 1].text;
      if (word == "in" || word == "inch") {
        if (!(k + 2 >= items_.size() || items_[k + 2].kind == ItemKind::Punct || clause_end(k + 2))) continue;
        items_[k].has_unit = true;
        items_[k].unit = "in";
        items_[k + 1].text = "inches";
        continue;
      }
      for (const UnitWord& unit : unit_words) {
        if (unit.word != word) continue;
        items_[k].has_unit = true;
        items_[k].unit = std::string(unit.unit);
        items_[k + 1].text = std::string(unit.token);
        break;
      }
    }
  }

  // The first entry of a table (longest first) whose words stand at k.
  template <typename Entry, std::size_t N>
  const Entry* first_entry(const std::array<Entry, N>& table, std::size_t k, std::size_t& length) const {
    for (const Entry& entry : table)
      if (std::size_t n = match(k, entry.words)) {
        length = n;
        return &entry;
      }
    return nullptr;
  }

  const Verb* verb_at(std::size_t k, std::size_t& length) const { return first_entry(verbs, k, length); }
  const Direction* direction_at(std::size_t k, std::size_t& length) const {
    return first_entry(directions, k, length);
  }

  std::size_t approximation_at(std::size_t k) const {
    std::size_t best = 0;
    for (std::string_view words : approximations) best = std::max(best, match(k, words));
    return best;
  }

  // "in the x direction", "along the z direction" (axis is respelled
  // direction), "in x direction": the axis letter, and how many items.
  std::optional<char> axis_at(std::size_t k, std::size_t& length) const {
    for (char axis : {'x', 'y', 'z'}) {  // the seed's "move s0 y", "move z s4"
      if (!word_is(k, std::string(1, axis))) continue;
      length = word_is(k + 1, "direction") ? 2 : 1;
      return axis;
    }
    if (!(word_is(k, "in") || word_is(k, "along") || word_is(k, "on"))) return std::nullopt;
    std::size_t j = k + 1;
    if (word_is(j, "the")) ++j;
    for (char axis : {'x', 'y', 'z'}) {
      if (word_is(j, std::string(1, axis)) && word_is(j + 1, "direction")) {
        length = j + 2 - k;
        return axis;
      }
    }
    return std::nullopt;
  }

  // Is a clause starting at k (start, punctuation, connector)?
  bool clause_start(std::size_t k) const {
    if (k == 0) return true;
    const Item& before = items_[k - 1];
    if (before.kind == ItemKind::Punct) return true;
    if (before.kind != ItemKind::Word) return false;
    for (std::string_view word : {"then", "and", "next", "afterwards", "after", "subsequently", "finally", "first",
                                  "please", "that"})
      if (before.text == word) return true;
    return false;
  }

  static std::string_view axis_of(std::string_view translation) {
    if (translation == "forward" || translation == "back") return "x";
    if (translation == "left" || translation == "right") return "y";
    return "z";
  }

  static std::string rotation_direction(Motion motion, std::string_view sense) {
    switch (motion) {
      case Motion::Yaw:
        if (sense == "left" || sense == "right") return "turn_" + std::string(sense);
        return {};
      case Motion::Pitch:
        if (sense == "up" || sense == "down") return "pitch_" + std::string(sense);
        return {};
      case Motion::Roll:
        if (sense == "left" || sense == "right") return "roll_" + std::string(sense);
        return {};
      case Motion::Translate:
        return {};
    }
    return {};
  }

  static std::string_view rotation_verb(Motion motion) {
    switch (motion) {
      case Motion::Pitch: return "pitch";
      case Motion::Roll: return "roll";
      default: return "yaw";
    }
  }

  ByteRange span(std::size_t begin, std::size_t end) const {
    return ByteRange{items_[begin].source.begin, items_[end - 1].source.end};
  }

  static Item synthesized_number(double value, std::string spelling, ByteRange source) {
    Item item;
    item.kind = ItemKind::Number;
    item.text = std::move(spelling);
    item.number = value;
    item.source = source;
    item.has_unit = true;
    item.unit = "deg";
    return item;
  }

  void emit_rotation(std::vector<Item>& out, Motion motion, Item number, ByteRange source) {
    out.push_back(word_item(std::string(rotation_verb(motion)), source));
    out.push_back(std::move(number));
    out.push_back(word_item("degrees", source));
  }

  void emit_translation(std::vector<Item>& out, std::string_view axis, Item number, ByteRange source) {
    out.push_back(word_item("move", source));
    out.push_back(std::move(number));
    for (std::string_view word : {"in", "the"}) out.push_back(word_item(std::string(word), source));
    out.push_back(word_item(std::string(axis), source));
    out.push_back(word_item("direction", source));
  }

  // A rewrite starting at i: appends its items to `out` and returns where
  // reading goes on, or nullopt to keep items_[i] as it is.
  std::optional<std::size_t> rewrite_at(std::size_t i, std::vector<Item>& out) {
    if (auto next = turn_phrase_at(i, out)) return next;  // may start at the number "half"
    if (auto next = bare_motion_at(i, out)) return next;  // may start at a number
    if (auto next = task_phrase_at(i, out)) return next;  // before the synonyms: "get to the goal"
    if (auto next = synonym_at(i, out)) return next;
    if (auto next = here_at(i, out)) return next;
    if (auto next = area_clean_at(i, out)) return next;
    if (auto next = level_off_at(i, out)) return next;
    if (auto next = motion_at(i, out)) return next;
    return std::nullopt;
  }

  // "turn around", "make a quarter turn to the left", "half turn", "turn left" (no number: 90).
  std::optional<std::size_t> turn_phrase_at(std::size_t i, std::vector<Item>& out) {
    std::size_t k = i;
    for (std::string_view verb : {"make", "do", "perform", "take", "execute", "hang"})
      if (word_is(k, verb)) {
        ++k;
        break;
      }
    if (word_is(k, "a") || word_is(k, "an")) ++k;
    // "do a u-turn" (its "u" already reads "you"), "make a uturn", "about face": a half turn.
    for (std::string_view words : {"u turn", "you turn", "uturn", "about face"}) {
      const std::size_t n = match(k, words);
      if (n == 0 || (n == 2 && words != "about face" && !(k > i && word_is(k - 1, "a")))) continue;  // "can you turn"
      const std::size_t end = k + n;
      const ByteRange source = span(i, end);
      emit_rotation(out, Motion::Yaw, synthesized_number(180, "180", source), source);
      return end;
    }
    // "make a left turn", "take a right", "hang a left": a right angle that way.
    if (k > i && k < items_.size() && (word_is(k, "left") || word_is(k, "right")) &&
        (word_is(i, "make") || word_is(i, "take") || word_is(i, "hang") || word_is(i, "do")) &&
        (word_is(k + 1, "turn") || clause_end(k + 1))) {
      const std::size_t end = k + 1 + (word_is(k + 1, "turn") ? 1 : 0);
      const ByteRange source = span(i, end);
      emit_rotation(out, Motion::Yaw, synthesized_number(90, "90", source), source);
      out[out.size() - 2].direction = "turn_" + items_[k].text;
      return end;
    }
    double degrees = 0;
    if (word_is(k, "quarter")) degrees = 90;
    // "half" and "a half" are already the number 0.5 here.
    if (word_is(k, "half") || (k < items_.size() && items_[k].kind == ItemKind::Number && items_[k].text == "0.5"))
      degrees = 180;
    if (degrees > 0 && (word_is(k + 1, "turn") || word_is(k + 1, "rotation") || word_is(k + 1, "spin"))) {
      std::size_t end = k + 2;
      std::size_t length = 0;
      std::string direction;
      if (const Direction* d = direction_at(end, length)) {
        direction = rotation_direction(Motion::Yaw, d->sense);
        if (!direction.empty()) end += length;
      }
      const ByteRange source = span(i, end);
      emit_rotation(out, Motion::Yaw, synthesized_number(degrees, degrees == 90 ? "90" : "180", source), source);
      out[out.size() - 2].direction = direction;
      return end;
    }
    // "turn around" / "spin around" / "turn 180": with no number after "around".
    for (std::string_view verb : {"turn", "spin", "rotate", "swing"}) {
      if (!word_is(i, verb)) continue;
      if (word_is(i + 1, "around") && !is_number(i + 2)) {
        const ByteRange source = span(i, i + 2);
        emit_rotation(out, Motion::Yaw, synthesized_number(180, "180", source), source);
        return i + 2;
      }
      // "turn left" with no number: a right angle.
      std::size_t length = 0;
      const Direction* d = direction_at(i + 1, length);
      if (d == nullptr) continue;
      const std::string direction = rotation_direction(Motion::Yaw, d->sense);
      const std::size_t end = i + 1 + length;
      if (direction.empty() || is_number(end) || approximation_at(end) > 0) continue;
      const ByteRange source = span(i, end);
      emit_rotation(out, Motion::Yaw, synthesized_number(90, "90", source), source);
      out[out.size() - 2].direction = direction;
      return end;
    }
    return std::nullopt;
  }

  // "fetch the net" -> "bring the net", "search for the buoy" -> "find the buoy";
  // not after an article ("find the spot") nor in "carry out" / "return to".
  std::optional<std::size_t> synonym_at(std::size_t i, std::vector<Item>& out) {
    if (i > 0 && items_[i - 1].kind == ItemKind::Word && lexicon::is_article(items_[i - 1].text)) return std::nullopt;
    for (const Synonym& synonym : verb_synonyms) {
      const std::size_t n = match(i, synonym.words);
      if (n == 0) continue;
      if (word_is(i, "carry") && word_is(i + 1, "out")) return std::nullopt;
      if (word_is(i, "return") && (word_is(i + 1, "to") || word_is(i + 1, "home") || clause_end(i + 1)))
        return std::nullopt;  // "return to base": no action of the schema
      out.push_back(word_item(std::string(synonym.seed_verb), span(i, i + n)));
      return i + n;
    }
    return std::nullopt;
  }

  // "after grabbing the net, say got it" -> "after you grab the net ...", and
  // "before diving 2 m"; the segmentation orders the clauses. In place, before
  // the rewrites, so "you dive 2 m" is read as a motion like any other.
  void read_gerunds() {
    for (std::size_t i = 1; i < items_.size(); ++i) {
      if (!(word_is(i - 1, "after") || word_is(i - 1, "before"))) continue;
      const std::string& word = items_[i].text;
      if (items_[i].kind != ItemKind::Word || word.size() < 6 || !word.ends_with("ing")) continue;
      const std::string stem = word.substr(0, word.size() - 3);
      for (const std::string& candidate : {stem, stem + "e", stem.substr(0, stem.size() - 1)}) {
        bool verb = lexicon::is_command_verb(candidate) || in(candidate, std::array<std::string_view, 5>{
                                                                              "pass", "cross", "enter", "reach", "navigate"});
        for (const Verb& v : verbs) verb = verb || v.words == candidate;
        if (!verb) continue;
        items_[i].text = candidate;
        items_.insert(items_.begin() + static_cast<std::ptrdiff_t>(i), word_item("you", items_[i].source));
        ++i;
        break;
      }
    }
  }

  // "bring it here", "bring the bag back here": the seed says "bring s0 to me".
  std::optional<std::size_t> here_at(std::size_t i, std::vector<Item>& out) {
    std::size_t n = 0;
    for (std::string_view words : {"here", "over here", "back here", "back to me", "back over here"})
      n = std::max(n, match(i, words));
    if (n == 0 || !clause_end(i + n) || word_is(i, "to")) return std::nullopt;
    for (std::size_t j = i; j-- > 0 && !clause_start(j + 1);) {
      for (std::string_view verb : {"bring", "give", "deliver", "fetch", "retrieve", "carry", "return"})
        if (word_is(j, verb)) {
          out.push_back(word_item("to", span(i, i + n)));
          out.push_back(word_item("me", span(i, i + n)));
          return i + n;
        }
    }
    return std::nullopt;
  }

  // "pass through the gate", "go to the goal", "do the gate", "complete the gate task" -> "do the gate task".
  std::optional<std::size_t> task_phrase_at(std::size_t i, std::vector<Item>& out) {
    static constexpr std::string_view movers[] = {"go",   "head",     "swim",   "move",  "pass",  "navigate",
                                                  "drive", "get",     "proceed", "travel", "cross", "make your way",
                                                  "reach", "approach", "enter",  "hit",   "score"};
    static constexpr std::string_view doers[] = {"do", "perform", "complete", "execute", "attempt", "finish",
                                                 "carry out", "tackle", "accomplish"};
    static constexpr std::string_view prepositions[] = {"through", "to", "past", "into", "toward", "towards",
                                                        "for", "across", "under", "at", "over", "thru"};
    std::size_t k = i;
    bool mover = false;
    std::size_t n = 0;
    for (std::string_view verb : movers)
      if ((n = match(k, verb)) > 0) {
        mover = true;
        break;
      }
    if (!mover)
      for (std::string_view verb : doers)
        if ((n = match(k, verb)) > 0) break;
    if (n == 0) return std::nullopt;
    k += n;
    if (mover)
      for (std::string_view preposition : prepositions)
        if (word_is(k, preposition)) {
          ++k;
          break;
        }
    if (word_is(k, "the") || word_is(k, "a")) ++k;
    std::string_view task;
    if (word_is(k, "gate")) task = "gate";
    if (word_is(k, "goal")) task = "goal";
    if (mover && k > i + n && word_is(k, "it")) {
      // "find the gate and then pass through it": the task named last.
      for (std::size_t j = i; j-- > 0 && task.empty();) {
        if (word_is(j, "gate")) task = "gate";
        if (word_is(j, "goal")) task = "goal";
      }
    }
    if (task.empty()) return std::nullopt;
    ++k;
    bool named_task = false;
    for (std::string_view word : {"task", "test", "challenge", "mission", "chore", "duty", "job", "one"})
      if (word_is(k, word)) {
        ++k;
        named_task = true;
        break;
      }
    // "do/perform/execute/carry out the gate task": the seed's own wording stays.
    const bool seed_doer = word_is(i, "do") || word_is(i, "perform") || word_is(i, "execute") || word_is(i, "carry");
    if (!mover && seed_doer && named_task && (word_is(k - 1, "task") || word_is(k - 1, "test"))) return std::nullopt;
    const ByteRange source = span(i, k);
    for (std::string_view word : {std::string_view("do"), std::string_view("the"), task, std::string_view("task")})
      out.push_back(word_item(std::string(word), source));
    return k;
  }

  bool clause_end(std::size_t k) const {
    if (k >= items_.size()) return true;
    if (items_[k].kind == ItemKind::Punct) return true;
    if (items_[k].kind != ItemKind::Word) return false;
    for (const lexicon::Connector& connector : lexicon::connectors())
      if (match(k, connector.words) > 0) return true;
    for (std::string_view word : {"if", "before", "once", "when", "please", "thanks", "failing"})
      if (items_[k].text == word) return true;
    return false;
  }

  // "tidy up", "clean the area", "declutter": clean with no object, which the
  // seed (and the model) says as "clean up".
  std::optional<std::size_t> area_clean_at(std::size_t i, std::vector<Item>& out) {
    static constexpr std::string_view cleaners[] = {"clean", "tidy", "declutter", "wash", "scrub", "neaten"};
    static constexpr std::string_view area_words[] = {"up", "the", "this", "area", "place", "everything", "all",
                                                      "room", "space", "around", "here", "pool", "surroundings"};
    if (items_[i].kind != ItemKind::Word || !in(items_[i].text, cleaners)) return std::nullopt;
    for (std::string_view seed_words : {"this area", "this thing", "this space", "this room", "this object", "area"})
      if (match(i + 1, seed_words) > 0 && clause_end(i + 1 + match(i + 1, seed_words))) return std::nullopt;
    std::size_t k = i + 1;
    while (k < items_.size() && items_[k].kind == ItemKind::Word && in(items_[k].text, area_words)) ++k;
    if (!clause_end(k)) return std::nullopt;
    if (k == i + 2 && word_is(i + 1, "up") && word_is(i, "clean")) return std::nullopt;  // already canonical
    const ByteRange source = span(i, k);
    out.push_back(word_item("clean", source));
    out.push_back(word_item("up", source));
    return k;
  }

  // "level off at 2 meters", "hold a depth of 3 m" -> "flatten 2".
  std::optional<std::size_t> level_off_at(std::size_t i, std::vector<Item>& out) {
    static constexpr std::string_view phrases[] = {"level off", "level out", "stabilize", "stabilise",
                                                   "hold depth", "hold a depth", "maintain depth", "maintain a depth",
                                                   "hold your depth", "stay level", "flatten out", "flatten",
                                                   // an absolute depth: "go to depth 3 m", "stay at 2 meters depth"
                                                   "go to depth", "go to a depth", "stay at", "hover at", "hold at",
                                                   "stay", "hover"};
    std::size_t n = 0;
    for (std::string_view phrase : phrases)
      if ((n = match(i, phrase)) > 0) break;
    if (n == 0) return std::nullopt;
    std::size_t k = i + n;
    while (word_is(k, "at") || word_is(k, "to") || word_is(k, "of") || word_is(k, "a") || word_is(k, "depth") ||
           approximation_at(k) > 0)
      k += std::max<std::size_t>(approximation_at(k), 1);
    if (!is_number(k)) return std::nullopt;
    if (k == i + 1 && word_is(i, "flatten")) return std::nullopt;  // "flatten 2": the seed's own
    const ByteRange source = span(i, k);
    out.push_back(word_item("flatten", source));
    out.push_back(std::move(items_[k]));
    std::size_t end = k + 1;
    if (out.back().has_unit && end < items_.size() && items_[end].kind == ItemKind::Word && unit_of(items_[end].text))
      ++end;
    if (word_is(end, "depth") || (word_is(end, "of") && word_is(end + 1, "depth"))) end += word_is(end, "depth") ? 1 : 2;
    return end;
  }

  // VERB [DIR] [about] NUMBER [UNIT] [DIR] [in the X direction]
  std::optional<std::size_t> motion_at(std::size_t i, std::vector<Item>& out) {
    std::size_t length = 0;
    const Verb* verb = verb_at(i, length);
    if (verb == nullptr) return std::nullopt;
    std::size_t k = i + length;
    std::string_view translation = verb->implied;
    std::string_view sense;
    bool said_direction = false;
    const Direction* taken = nullptr;
    auto take_direction = [&](std::size_t at) -> std::size_t {
      std::size_t n = 0;
      const Direction* d = direction_at(at, n);
      if (d == nullptr) return 0;
      if (verb->motion == Motion::Translate && d->translation.empty()) return 0;
      if (verb->motion != Motion::Translate && rotation_direction(verb->motion, d->sense).empty()) return 0;
      translation = d->translation.empty() ? translation : d->translation;
      sense = d->sense;
      said_direction = true;
      taken = d;
      return n;
    };
    k += take_direction(k);
    if ((!verb->implied.empty() || said_direction) && word_is(k, "to")) {
      // "dive to 3 meters", "go down to a depth of 3 m"; not "... back up to 4 times" (a retry's limit)
      std::size_t at = k + 1;
      for (std::string_view words : {"a depth of", "depth of", "a depth", "depth"})
        if (std::size_t n = match(at, words)) {
          at += n;
          break;
        }
      if (is_number(at) && !word_is(at + 1, "times")) k = at;
    }  // "dive to 3 meters"
    std::size_t axis_length = 0;
    std::optional<char> axis = axis_at(k, axis_length);  // "move in the x direction 3 meters"
    if (axis) k += axis_length;
    while (std::size_t n = approximation_at(k)) k += n;
    if (!is_number(k) || word_is(k + 1, "times")) return std::nullopt;  // "pitch up 3 times": a count
    const std::size_t number = k++;
    const bool has_unit_word = items_[number].has_unit && k < items_.size() && items_[k].kind == ItemKind::Word;
    if (has_unit_word) ++k;
    if (!said_direction) k += take_direction(k);
    // "roll right 20 degrees right right": the same direction again says nothing
    // more. All of it is read here; leaving one for the next normalization to
    // take would make normalizing twice differ from once.
    for (std::size_t n = 0; taken != nullptr && direction_at(k, n) == taken;) k += n;
    if (!axis) {
      axis = axis_at(k, axis_length);
      if (axis) k += axis_length;
    }
    if (verb->needs_direction && !said_direction) return std::nullopt;
    if (!axis && verb->motion == Motion::Translate) {
      // "move 3 4 in the z direction", "move 2 (slowly) in the x direction":
      // the axis is named further on; the seed's wording stays.
      for (std::size_t j = k; !clause_end(j); ++j)
        if (axis_at(j, axis_length)) {
          items_[number].direction = std::string(translation);
          items_[number].axis_named = true;
          return std::nullopt;
        }
    }

    Item value = std::move(items_[number]);
    value.axis_named = axis.has_value();
    const ByteRange source = span(i, k);
    if (verb->motion == Motion::Translate) {
      value.direction = std::string(translation);
      if (axis) {
        // The seed's own wording ("move backwards s2 in the x direction"): its
        // verb and direction words stay, the direction only gives the sign.
        // Words the seed never says there ("slide", "right", "along the x
        // axis") become the seed's ("move", nothing, "in the x direction"), so
        // the model reads only the wording it was trained on.
        auto copy_without_directions = [&](std::size_t from, std::size_t to) {
          for (std::size_t j = from; j < to;) {
            std::size_t n = 0;
            if (word_is(j, "along") || word_is(j, "on")) {
              out.push_back(word_item("in", items_[j++].source));
            } else if (direction_at(j, n) != nullptr && !in(items_[j].text, seed_axis_directions)) {
              j += n;
            } else {
              out.push_back(items_[j++]);
            }
          }
        };
        out.push_back(in(items_[i].text, seed_translation_verbs) ? items_[i] : word_item("move", items_[i].source));
        copy_without_directions(i + length, number);
        out.push_back(std::move(value));
        copy_without_directions(number + 1, k);
        return k;
      }
      emit_translation(out, translation.empty() ? "x" : axis_of(translation), std::move(value), source);
      return k;
    }
    value.direction = rotation_direction(verb->motion, sense);
    if (!said_direction && verb->words == rotation_verb(verb->motion)) {
      // "roll 30 degrees", "yaw s2": already the seed's wording.
      for (std::size_t j = i; j < number; ++j) out.push_back(items_[j]);
      out.push_back(std::move(value));
      for (std::size_t j = number + 1; j < k; ++j) out.push_back(items_[j]);
      return k;
    }
    emit_rotation(out, verb->motion, std::move(value), source);
    return k;
  }

  // "..., then 2 meters to the left", "and forward 3": a motion with no verb.
  std::optional<std::size_t> bare_motion_at(std::size_t i, std::vector<Item>& out) {
    if (!clause_start(i)) return std::nullopt;
    std::size_t length = 0;
    const Direction* before = direction_at(i, length);
    std::size_t k = i;
    std::string_view translation;
    if (before != nullptr && !before->translation.empty()) {
      translation = before->translation;
      k += length;
    }
    if (translation.empty()) {
      // "..., and 2 meters to the left": number, unit, direction.
      if (!is_number(i) || !items_[i].has_unit || items_[i].unit.empty()) return std::nullopt;
      const Direction* after = direction_at(i + 2, length);
      if (after == nullptr || after->translation.empty()) return std::nullopt;
      Item value = std::move(items_[i]);
      value.direction = std::string(after->translation);
      const ByteRange source = span(i, i + 2 + length);
      emit_translation(out, axis_of(after->translation), std::move(value), source);
      return i + 2 + length;
    }
    while (std::size_t n = approximation_at(k)) k += n;
    if (!is_number(k)) return std::nullopt;
    const std::size_t number = k++;
    if (items_[number].has_unit && k < items_.size() && items_[k].kind == ItemKind::Word) ++k;
    Item value = std::move(items_[number]);
    value.direction = std::string(translation);
    const ByteRange source = span(i, k);
    emit_translation(out, axis_of(translation), std::move(value), source);
    return k;
  }

  std::vector<Item>& items_;
  bool placeholders_are_numbers_;
};

bool is_known_word(std::string_view word) {
  if (in(word, typo_targets) || in(word, common_words)) return true;
  if (lexicon::is_command_verb(word) || lexicon::is_article(word)) return true;
  for (const Verb& verb : verbs)
    if (verb.words == word) return true;
  for (const Direction& direction : directions)
    if (direction.words == word) return true;
  for (const UnitWord& unit : unit_words)
    if (unit.word == word) return true;
  return false;
}

}  // namespace

std::optional<std::string_view> unit_of(std::string_view word) {
  for (const UnitWord& unit : unit_words)
    if (unit.word == word) return unit.unit;
  return std::nullopt;
}

void fix_typos(std::vector<Item>& items, std::vector<TextError>& notes) {
  // A value (number, quoted text, placeholder) counts as structural context, as
  // the start of the line does: canonicalize() may insert words such as "in the
  // x direction" right after a value, and the next word's fix must not depend on
  // whether that has happened yet, or normalizing twice would differ from once.
  bool previous_structural = true;
  for (Item& item : items) {
    if (item.kind != ItemKind::Word || is_placeholder_text(item.text)) {
      previous_structural = true;
      continue;
    }
    const std::string& word = item.text;
    const bool known = is_known_word(word);
    if (!known && previous_structural && word.size() >= 4 &&
        std::all_of(word.begin(), word.end(), [](char c) { return c >= 'a' && c <= 'z'; })) {
      std::string_view fix;
      int candidates = 0;
      for (std::string_view target : typo_targets)
        if (edit_distance_at_most_one(word, target) == 1 && target != fix) {
          fix = target;
          ++candidates;
        }
      if (candidates == 1) {
        notes.push_back(TextError{item.source.begin, "read \"" + word + "\" as \"" + std::string(fix) + "\""});
        item.text = std::string(fix);
      }
    }
    previous_structural = is_known_word(item.text) && !lexicon::is_article(item.text);
  }
}

void canonicalize(std::vector<Item>& items, bool placeholders_are_numbers) {
  Canonicalizer(items, placeholders_are_numbers).run();
}

}  // namespace nlbtc::text::detail

namespace nlbtc::text {

bool is_unit_token(std::string_view token) {
  return std::any_of(detail::unit_words.begin(), detail::unit_words.end(),
                     [token](const detail::UnitWord& unit) { return unit.token == token; });
}

std::optional<std::string> motion_example(std::string_view verb, std::string_view said) {
  for (const detail::Verb& known : detail::verbs) {
    if (known.words != verb) continue;
    const bool translate = known.motion == detail::Motion::Translate;
    const std::string amount = translate ? " 2 meters" : " 30 degrees";
    if (said.size() > verb.size()) return std::string(said) + amount;
    std::string direction;
    if (translate && known.implied.empty()) direction = " forward";
    else if (!translate && known.needs_direction) direction = known.motion == detail::Motion::Pitch ? " up" : " left";
    return std::string(said) + direction + amount;
  }
  return std::nullopt;
}

}  // namespace nlbtc::text
