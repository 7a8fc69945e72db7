// Control flow in an operator's words (issue 11, notes/control.md): a rule-based
// clause-structure layer over the text stage. It finds the control connectives of
// a command ("if ..., ... otherwise ...", "unless", "while", "within 30 seconds",
// "wait 5 seconds", "after 3 seconds", "until you find it", "only once", "even if it
// fails", "forever", "keep ...ing" ...), builds the skeleton of control nodes with
// plain action clauses as its leaves, and lets the text stage and the model read
// each leaf clause exactly as they read a command without control words. The model
// was never trained on control words, so none of them ever reaches it.
//
// Flow: structure(line) tokenises the raw line, parses the skeleton and writes the
// leaves out as one plain command ("find the orange buoy then grab it then say
// lost"), anonymised in one go so that pronouns still find the object named before
// them; every byte range of that utterance is mapped back onto the line. The front
// end decodes its clause groups as usual and assemble() puts the groups' steps into
// the skeleton.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nlbtc/text.hpp"

namespace nlbtc::frontend::control {

// One leaf word as the text stage will read it, with the bytes of the line it
// stands for (a rewritten word, "see" -> "find", keeps the bytes of the original).
struct Piece {
  std::string text;
  std::size_t begin = 0;
  std::size_t end = 0;
};

// A node of the skeleton: a leaf clause (head empty) or a control form
// `( head args... children... )`; args are written as they are ("-1", "( 5 s )").
struct Node {
  std::string head;
  std::vector<std::string> args;
  std::vector<Node> children;
  std::vector<Piece> leaf;
  std::size_t leaf_index = 0;  // leaves numbered in the order they are written out
  text::ByteRange source;      // leaf: the words it came from
  bool with_previous = false;  // "..., and meanwhile say grabbing": runs beside the step before it
};

struct Structure {
  Node root;                                // a "seq" node
  text::Utterance utterance;                // the leaves anonymised, ranges in line bytes
  std::vector<std::size_t> leaf_of_group;   // utterance.groups[g] belongs to this leaf
};

struct Result {
  // Empty when the command has no control word: the front end reads it as before.
  std::optional<Structure> structure;
  std::vector<text::TextError> errors;  // byte offsets into the line
};

// `line` is one command line; `options` the text stage's options for it.
Result structure(std::string_view line, const text::AnonymizeOptions& options);

// A label "forever:" or "only once:" is a control word, not the name of a routine.
bool is_control_label(std::string_view label);

// The LF tokens of the whole command: `( seq ... )` with each leaf replaced by the
// steps decoded from its clause groups (group_steps[g]: the steps of group g, as a
// flat token list of one or more forms).
std::vector<std::string> assemble(const Structure& structure,
                                  const std::vector<std::vector<std::string>>& group_steps);

// The skeleton with each leaf shown as the clause groups the model will read,
// "[find the s0] [grab s1]" (for tests and debugging; no model needed).
std::string describe(const Structure& structure);

}  // namespace nlbtc::frontend::control
