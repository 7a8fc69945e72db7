// `nlbtc gen`: writes the generated training and held-out corpora for the
// fallback / repeat / retry / routine-call constructs (see include/nlbtc/gen.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace nlbtc::cli {

struct GenCommand {
  std::string seed_data;    // seed pairs, e.g. data/seed/train_data.txt (never the test file)
  std::string corrections;  // optional label corrections for the seed pairs
  std::string templates;    // data/templates/constructs.txt
  std::string out_train;
  std::string out_heldout;
  std::size_t count = 2000;
  std::size_t heldout_count = 300;
  std::uint64_t seed = 1;
  int heldout_combination_percent = 25;
  // Write utterances as the text stage normalises them (text::normalize_anonymized:
  // "or else" -> "otherwise", "and then" -> "then" ...), i.e. what the model reads.
  bool normalize = false;
};

// Adds the "gen" subcommand to `app`, its flags bound to `command`.
void add_gen_command(CLI::App& app, GenCommand& command);

// Returns 0 on success, 1 when an input had errors (all reported on stderr),
// 2 on I/O failures or when fewer pairs than asked could be generated.
int run_gen(const GenCommand& command);

}  // namespace nlbtc::cli
