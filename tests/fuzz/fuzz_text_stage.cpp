// libFuzzer target for the text stage (see README.md in this folder): any bytes
// as an operator's line. anonymize() promises never to throw and to point every
// error, note and token source inside the line it was given; a line it accepts
// must come back the same when its anonymized form is normalized again.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "nlbtc/text.hpp"

namespace {

void check(bool condition) {
  if (!condition) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const nlbtc::text::AnonymizeResult result = nlbtc::text::anonymize(line);
  for (const nlbtc::text::TextError& e : result.errors) check(e.offset <= line.size() && !e.message.empty());
  for (const nlbtc::text::TextError& n : result.notes) check(n.offset <= line.size() && !n.message.empty());
  if (!result.ok()) return 0;
  const nlbtc::text::Utterance& u = result.utterance;
  check(u.token_sources.size() == u.tokens.size());
  for (const nlbtc::text::ByteRange& source : u.token_sources) check(source.begin <= source.end && source.end <= line.size());
  for (const std::string& token : u.tokens) check(!token.empty() && token.find(' ') == std::string::npos);
  // Not normalize(joined) == joined: a typed "s05" is a string value where a
  // number would be rewritten ("go forward s05 meters"), by design.
  const std::string once = nlbtc::text::normalize_anonymized(u.joined());
  check(nlbtc::text::normalize_anonymized(once) == once);
  return 0;
}
