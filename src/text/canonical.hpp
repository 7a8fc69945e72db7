// The canonical pass of the text stage: operator wording -> the small wording
// the model was trained on (the seed's), with what the words say about a number
// (its unit, its direction) attached to the number instead of left to the model.
//
//   go forward 3 meters        -> move <3 m, forward> in the x direction
//   dive 2 m                   -> move <2 m, down> in the z direction
//   turn left 90 degrees       -> yaw <90 deg, turn_left> degrees
//   turn around                -> yaw <180> degrees
//   pass through the gate      -> do the gate task
//   trun / mvoe / degres       -> turn / move / degrees (with a note)
//
// Decisions are documented in src/text/README.md.
#pragma once

#include <vector>

#include "lexer.hpp"

namespace nlbtc::text::detail {

// Misspelt structural words (verbs, directions, units, connectors) of 4+
// letters, one edit or one transposition away from exactly one known word, are
// replaced; each replacement adds a note. Words after an article or after a
// word the stage does not know are taken to be part of a name and left alone.
void fix_typos(std::vector<Item>& items, std::vector<TextError>& notes);

// Rewrites motion phrases, task phrases and fillers in place (see above).
// `placeholders_are_numbers`: already anonymized text, where s<k> stands for a
// number the way a Number item does.
void canonicalize(std::vector<Item>& items, bool placeholders_are_numbers);

// The canonical unit of a unit word ("meters" -> "m", "units" -> ""), or
// nullopt when the word is no unit.
std::optional<std::string_view> unit_of(std::string_view word);

}  // namespace nlbtc::text::detail
