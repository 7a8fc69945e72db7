// The PocketSphinx decoder behind Recognizer (built only when PocketSphinx is found).
#include <pocketsphinx.h>
#include <sphinxbase/cmd_ln.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fe.h>
#include <sphinxbase/fsg_model.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <type_traits>
#include <string>
#include <vector>

#include "nlbtc/speech.hpp"
#include "nlbtc/speech_model.hpp"
#include "cepstral_spread.hpp"
#include "silence.hpp"

namespace nlbtc::speech {

bool recognizer_available() { return true; }

struct Recognizer::Decoder {
  std::mutex mutex;  // a ps_decoder_t is not reentrant
  ps_decoder_t* ps = nullptr;
  // Front ends like the decoder's own but with a vocal-tract-length warp (RecognizerOptions::warps), in order.
  std::vector<fe_t*> warped;
  // The same for RecognizerOptions::vtln_warps (null for 1: the decoder's own front end), in order.
  std::vector<fe_t*> vtln;
  std::string lm_search;  // the name of the decoder's n-gram search, to return to after an alignment
  // The acoustic model's cepstral spread, to which a recording's wider one is narrowed (RecognizerOptions).
  std::optional<CepstralSpread> spread;
  ~Decoder() {
    for (fe_t* fe : warped) fe_free(fe);
    for (fe_t* fe : vtln)
      if (fe) fe_free(fe);
    if (ps) ps_free(ps);
  }
};

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

void require_file(const std::string& path, const std::string& what, const std::string& hint) {
  std::error_code ec;
  if (path.empty()) throw SpeechError("no " + what + " given");
  if (!std::filesystem::exists(path, ec))
    throw SpeechError(path + ": cannot open the " + what + " (no such file" + (hint.empty() ? "" : "; " + hint) + ")");
}

// When a silence between two words is a comma. Pauses shorten as the speaker speeds up: espeak-ng's comma is
// 16-23 frames (10 ms) at 145 wpm and 9-14 at 185, while the other gaps between words (the closure of a stop,
// "keep trying") reach 10 at 145 and 7 at 185. So a comma is a silence of at least 35% of the command's frames
// per word, never under 9 frames; 18 or more is a comma at any rate. (Read off a held-out set, then measured on
// four sets of 480-1,080 recordings: 1-10 more right trees per set, fewer wrong; bench/speech/README.md.)
constexpr int kCommaFramesAtLeast = 9;
constexpr int kCommaFramesAlways = 18;
constexpr double kCommaShareOfAWord = 0.35;

// Settings for whole recordings of synthetic and unfamiliar voices (bench/speech/README.md says how they were
// chosen): beams wider than PocketSphinx's defaults (1e-48, 7e-29, 1e-48) keep the right word alive when the
// voice is far from the acoustic model's speakers, and a language weight of 9 (default 6.5) leans on the
// domain LM, which knows what the robot can be told. Costs about 30% more CPU (real-time factor ~0.1).
// The acoustic scale of the lattice posteriors (-ascale, default 20) shapes the confidences alone: at 14, with
// min_confidence 0.3, a tuning set of 560 recordings in eight voices gave 16 more right trees for as many
// wrong ones as 20 with 0.2 (bench/speech/README.md); the adapted means (stop 29) made every voice surer, of
// wrong trees too, and the threshold 0.4.
const std::vector<std::pair<std::string, std::string>> kDecoderSettings = {
    {"-beam", "1e-70"}, {"-wbeam", "1e-50"}, {"-pbeam", "1e-70"}, {"-lw", "9"}, {"-ascale", "14"}};

// A word of a hypothesis with its frames and posterior probability.
struct Segment {
  std::string word;  // as the dictionary spells it ("word(2)" for a second pronunciation)
  int start = 0, end = 0;
  double posterior = 1;
};

bool is_filler(const std::string& word) { return word.empty() || word[0] == '<' || word[0] == '['; }

// The words of the best hypothesis with their frames (posteriors are filled in from the lattice by SoundMass).
std::vector<Segment> best_segments(ps_decoder_t* ps) {
  std::vector<Segment> out;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    Segment s;
    s.word = ps_seg_word(seg);
    ps_seg_frames(seg, &s.start, &s.end);
    out.push_back(std::move(s));
  }
  return out;
}

// The word a dictionary entry spells ("to(3)", a third pronunciation of "to", is "to").
std::string base_word(const std::string& word) { return word.substr(0, word.find('(')); }

// How sure the lattice is that a word was said at each frame: for every word, the summed posterior of the
// lattice's links of that word that span the frame. A word's confidence is the largest such sum over its
// frames (Wessel et al. 2001, "C_max"). Summing matters: the lattice often holds the same word several times
// with slightly different boundaries and in its several pronunciations ("to", "to(2)", "to(3)": T UW, T AH,
// T IH), and homophones ("two", "to", "too") share a sound; the posterior of one link alone (what PocketSphinx
// gives a segment) splits that mass, and once made a clearly heard "dive two meters" 18% sure. So words
// count together when they share a pronunciation, and every pronunciation of a word counts for the word:
// which spelling was meant is the language model's choice, and the compiler judges the sentence.
class SoundMass {
 public:
  explicit SoundMass(ps_decoder_t* ps) : ps_(ps) {
    ps_lattice_t* dag = ps_get_lattice(ps);
    if (!dag) return;
    logmath_t* logmath = ps_lattice_get_logmath(dag);
    struct Link {
      std::string word;
      int start, end;
      double p;
    };
    std::vector<Link> links;
    for (ps_latnode_iter_t* it = ps_latnode_iter(dag); it; it = ps_latnode_iter_next(it)) {
      ps_latnode_t* node = ps_latnode_iter_node(it);
      const std::string word = ps_latnode_word(dag, node);
      if (is_filler(word)) continue;
      join(base_word(word), phones_of(word));
      for (ps_latlink_iter_t* l = ps_latnode_exits(node); l; l = ps_latlink_iter_next(l)) {
        ps_latlink_t* link = ps_latlink_iter_link(l);
        std::int16_t start = 0;
        const int end = ps_latlink_times(link, &start);
        std::int32_t acoustic = 0;
        const double p = logmath_exp(logmath, ps_latlink_prob(dag, link, &acoustic));
        if (start < 0 || end < start) continue;
        links.push_back({word, start, end, p});
      }
    }
    for (const Link& link : links) {
      std::vector<double>& mass = frames_[sound_of(link.word)];
      if (mass.size() <= static_cast<std::size_t>(link.end)) mass.resize(static_cast<std::size_t>(link.end) + 1, 0.0);
      for (int t = link.start; t <= link.end; ++t) mass[static_cast<std::size_t>(t)] += link.p;
    }
  }

  double confidence(const Segment& segment) {
    const auto found = frames_.find(sound_of(segment.word));
    if (found == frames_.end()) return 0.0;
    double best = 0;
    for (int t = std::max(segment.start, 0); t <= segment.end && static_cast<std::size_t>(t) < found->second.size(); ++t)
      best = std::max(best, found->second[static_cast<std::size_t>(t)]);
    return std::min(best, 1.0);  // sums of rounded log-domain posteriors can pass 1 by a hair
  }

 private:
  const std::string& phones_of(const std::string& word) {
    auto [it, inserted] = phones_.try_emplace(word);
    if (inserted) {
      char* phones = ps_lookup_word(ps_, word.c_str());
      it->second = std::string("/") + (phones ? phones : word);  // "/": a sound is never spelled like a word
      std::free(phones);
    }
    return it->second;
  }
  // Words and sounds joined into classes (union-find): a word with each of its sounds.
  const std::string& find(const std::string& key) {
    std::string& parent = parent_.try_emplace(key, key).first->second;  // map nodes stay put on insertion
    if (parent != key) parent = find(parent);                            // path compression
    return parent;
  }
  void join(const std::string& a, const std::string& b) {
    const std::string ra = find(a), rb = find(b);
    if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);  // the smaller key leads: deterministic
  }
  // The class of a word of a hypothesis (a word the lattice lacks is a class of its own).
  std::string sound_of(const std::string& word) { return find(base_word(word)); }

  ps_decoder_t* ps_;
  std::map<std::string, std::string> phones_;             // word -> "/" + its phones
  std::map<std::string, std::string> parent_;             // union-find over words and sounds
  std::map<std::string, std::vector<double>> frames_;     // class -> posterior mass per frame
};

// The lowest confidence of a word (fillers such as <sil> and [NOISE] left out). The sentence posterior
// (ps_get_prob) is no use here: with many near-equal paths it is small even when every word is right; the
// weakest word says whether the sentence can be trusted.
double word_confidence(const std::vector<Segment>& segments) {
  double lowest = 1.0;
  bool any = false;
  for (const Segment& s : segments) {
    if (is_filler(s.word)) continue;
    lowest = std::min(lowest, s.posterior);
    any = true;
  }
  return any ? lowest : 0.0;
}

// The words, pronunciation variants ("word(2)") written as the word.
std::string plain_words(const std::vector<Segment>& segments) {
  std::string text;
  for (const Segment& s : segments)
    if (!is_filler(s.word)) text += (text.empty() ? "" : " ") + base_word(s.word);
  return text;
}

// The words with a comma where the speaker paused between two words:
// people pause where they would type one ("go forward two meters, turn around"),
// and the text stage reads a comma as the end of a step.
std::string with_pauses(const std::vector<Segment>& segments) {
  int first_frame = -1, last_frame = 0, words = 0;
  for (const Segment& s : segments) {
    if (is_filler(s.word)) continue;
    if (first_frame < 0) first_frame = s.start;
    last_frame = s.end;
    ++words;
  }
  const double frames_per_word = words > 0 ? double(last_frame - first_frame + 1) / words : 0;
  const int comma_frames = std::clamp(static_cast<int>(std::ceil(kCommaShareOfAWord * frames_per_word)),
                                      kCommaFramesAtLeast, kCommaFramesAlways);
  std::string text;
  int pause_frames = 0;
  for (const Segment& s : segments) {
    if (is_filler(s.word)) {
      pause_frames += s.end - s.start + 1;
      continue;
    }
    if (!text.empty() && pause_frames >= comma_frames) text += " ,";
    text += (text.empty() ? "" : " ") + base_word(s.word);
    pause_frames = 0;
  }
  return text;
}

Hypothesis hypothesis(const std::vector<Segment>& segments) {
  return {plain_words(segments), words_to_numbers(with_pauses(segments)), word_confidence(segments)};
}

// Up to `wanted` distinct hypotheses, best first. The N-best search lists word sequences that differ only in
// fillers or pronunciation variants separately; those count once, and it is asked for a bounded number.
std::vector<Hypothesis> distinct_hypotheses(ps_decoder_t* ps, SoundMass& mass, const Hypothesis& best, int wanted) {
  std::vector<Hypothesis> out = {best};
  if (wanted <= 1) return out;
  int asked = 0;
  for (ps_nbest_t* nbest = ps_nbest(ps); nbest; nbest = ps_nbest_next(nbest)) {
    if (static_cast<int>(out.size()) >= wanted || ++asked > 8 * wanted) {
      ps_nbest_free(nbest);
      break;
    }
    std::vector<Segment> segments;
    for (ps_seg_t* seg = ps_nbest_seg(nbest); seg; seg = ps_seg_next(seg)) {
      Segment s;
      s.word = ps_seg_word(seg);
      ps_seg_frames(seg, &s.start, &s.end);
      if (!is_filler(s.word)) s.posterior = mass.confidence(s);
      segments.push_back(std::move(s));
    }
    Hypothesis h = hypothesis(segments);
    if (h.words.empty()) continue;
    if (std::none_of(out.begin(), out.end(), [&](const Hypothesis& o) { return o.words == h.words; }))
      out.push_back(std::move(h));
  }
  return out;
}

// A front end (the MFCC computation) with every setting of the decoder's own, the model's feat.params
// included, but a vocal-tract-length warp: frequencies are divided by `warp` before the mel filters, so a
// voice whose formants sit `warp` times higher than the acoustic model's speakers' (a woman's, a child's, a
// synthesizer's) looks like theirs. The warp only shapes the filters, which are built here.
fe_t* warped_front_end(ps_decoder_t* ps, double warp) {
  cmd_ln_t* decoder_config = ps_get_config(ps);
  std::vector<std::string> args = {"nlbtc"};
  for (const arg_t* a = fe_get_args(); a->name; ++a) {
    const std::string name = a->name;
    if (name == "-warp_type" || name == "-warp_params" || !cmd_ln_exists_r(decoder_config, a->name)) continue;
    char value[64] = "";
    switch (a->type & ~ARG_REQUIRED) {
      case ARG_INTEGER: std::snprintf(value, sizeof value, "%ld", cmd_ln_int_r(decoder_config, a->name)); break;
      case ARG_FLOATING: std::snprintf(value, sizeof value, "%.17g", cmd_ln_float_r(decoder_config, a->name)); break;
      case ARG_BOOLEAN: std::snprintf(value, sizeof value, "%s", cmd_ln_boolean_r(decoder_config, a->name) ? "yes" : "no"); break;
      case ARG_STRING: {
        const char* text = cmd_ln_str_r(decoder_config, a->name);
        if (!text) continue;
        args.push_back(name);
        args.push_back(text);
        continue;
      }
      default: continue;
    }
    args.push_back(name);
    args.push_back(value);
  }
  char factor[32];
  std::snprintf(factor, sizeof factor, "%.6g", warp);
  for (const char* extra : {"-warp_type", "inverse_linear", "-warp_params", static_cast<const char*>(factor)})
    args.push_back(extra);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  cmd_ln_t* config = cmd_ln_parse_r(nullptr, fe_get_args(), static_cast<int>(argv.size()), argv.data(), FALSE);
  if (!config) throw SpeechError("PocketSphinx rejected the front end settings for warp " + std::string(factor));
  fe_t* fe = fe_init_auto_r(config);
  cmd_ln_free_r(config);  // the front end holds its own reference
  if (!fe) throw SpeechError("PocketSphinx could not build a front end with warp " + std::string(factor));
  return fe;
}

// The cepstra of a whole recording through `fe`, exactly as the decoder's own front end makes them for
// ps_process_raw(..., full_utt) (pocketsphinx acmod_process_full_raw).
struct Cepstra {
  std::vector<mfcc_t> values;
  std::vector<mfcc_t*> frames;
};

Cepstra cepstra_of(fe_t* fe, const Audio& audio) {
  Cepstra out;
  size_t samples = audio.samples.size();
  int32 count = 0;
  fe_process_frames(fe, nullptr, &samples, nullptr, &count, nullptr);
  const auto width = static_cast<std::size_t>(fe_get_output_size(fe));
  out.values.assign((static_cast<std::size_t>(count) + 1) * width, 0);
  for (std::size_t f = 0; f <= static_cast<std::size_t>(count); ++f) out.frames.push_back(out.values.data() + f * width);
  fe_start_stream(fe);
  fe_start_utt(fe);
  const int16* next = audio.samples.data();
  samples = audio.samples.size();
  int32 made = count;
  if (fe_process_frames(fe, &next, &samples, out.frames.data(), &made, nullptr) < 0)
    throw SpeechError("PocketSphinx's front end failed on the audio");
  int32 tail = 0;
  fe_end_utt(fe, out.frames[static_cast<std::size_t>(made)], &tail);
  out.frames.resize(static_cast<std::size_t>(made + tail));
  return out;
}

// Runs the decoder's current search over a whole recording, its cepstra made by `fe` (null: the decoder's own
// front end) and, with a `spread`, narrowed to it. A new stream for every recording: the decoder's noise
// estimate (and its frame count) would otherwise carry over from the previous call, and what a server hears
// would depend on what it heard before.
void search_whole(ps_decoder_t* ps, fe_t* fe, const CepstralSpread* spread, const Audio& audio) {
  if (ps_start_stream(ps) < 0 || ps_start_utt(ps) < 0) throw SpeechError("PocketSphinx failed to start decoding");
  int searched = 0;
  if (fe || spread) {
    Cepstra features = cepstra_of(fe ? fe : ps_get_fe(ps), audio);
    static_assert(std::is_same_v<mfcc_t, float>, "a floating-point PocketSphinx build");
    if (spread) narrow_spread(features.frames, *spread);
    searched = ps_process_cep(ps, features.frames.data(), static_cast<int>(features.frames.size()), FALSE, TRUE);
  } else {
    searched = ps_process_raw(ps, audio.samples.data(), audio.samples.size(), FALSE, TRUE);
  }
  if (searched < 0 || ps_end_utt(ps) < 0) throw SpeechError("PocketSphinx failed while decoding the audio");
}

// One decoding pass over a whole recording, its cepstra made by `fe` (null: the decoder's own front end) and
// narrowed to `spread` (null: as made): the distinct hypotheses, best first, with their confidences.
std::vector<Hypothesis> decode(ps_decoder_t* ps, fe_t* fe, const CepstralSpread* spread, const Audio& audio,
                               int alternatives) {
  search_whole(ps, fe, spread, audio);
  std::int32_t score = 0;
  const char* best_words = ps_get_hyp(ps, &score);
  if (!best_words || !*best_words) return {};
  SoundMass mass(ps);
  std::vector<Segment> segments = best_segments(ps);
  for (Segment& s : segments)
    if (!is_filler(s.word)) s.posterior = mass.confidence(s);
  Hypothesis best = hypothesis(segments);
  best.words = best_words;
  return distinct_hypotheses(ps, mass, best, alternatives);
}


constexpr const char* kAlignSearch = "nlbtc-align";

std::vector<std::string> split_words(const std::string& words) {
  std::vector<std::string> out;
  for (std::size_t at = 0; at < words.size();) {
    const std::size_t space = words.find(' ', at);
    const std::size_t end = space == std::string::npos ? words.size() : space;
    if (end > at) out.push_back(words.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

// A sentence's words with pronunciation variants ("to(2)") written as the word, single spaces.
std::string plain_sentence(const std::string& words) {
  std::string out;
  for (const std::string& word : split_words(words)) out += (out.empty() ? "" : " ") + base_word(word);
  return out;
}

// Makes the decoder's alignment search a grammar of one sentence, `words` (the dictionary's words, spaces
// between), which fillers (silence, noise) may interleave: PocketSphinx's FSG search adds them, and every
// pronunciation of each word. False when a word is not in the dictionary.
bool set_alignment(ps_decoder_t* ps, const std::string& words) {
  const std::vector<std::string> list = split_words(words);
  if (list.empty()) return false;
  const auto language_weight = static_cast<float32>(cmd_ln_float32_r(ps_get_config(ps), "-lw"));
  fsg_model_t* fsg = fsg_model_init("nlbtc-align", ps_get_logmath(ps), language_weight, static_cast<int32>(list.size() + 1));
  fsg->start_state = 0;
  fsg->final_state = static_cast<int32>(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    char* phones = ps_lookup_word(ps, list[i].c_str());
    if (!phones) {
      fsg_model_free(fsg);
      return false;
    }
    std::free(phones);
    const int32 word = fsg_model_word_add(fsg, list[i].c_str());
    fsg_model_trans_add(fsg, static_cast<int32>(i), static_cast<int32>(i + 1), 0, word);  // probability 1
  }
  const int set = ps_set_fsg(ps, kAlignSearch, fsg);  // replaces (and frees) the previous recording's
  fsg_model_free(fsg);                                // the search holds its own reference
  return set == 0;
}

// The acoustic score per frame of the alignment search's sentence in the recording (its cepstra made by `fe`,
// null: the decoder's own front end): the summed acoustic log-likelihood of the best path through the
// sentence, in the decoder's log base, over the frames. Nothing when the search did not reach the sentence's
// end within the beams. PocketSphinx's PTM model scores every frame against its best Gaussian of that frame,
// so this compares how well the sentence's sounds fit each warp's features, not the features' likelihood.
std::optional<double> alignment_score(ps_decoder_t* ps, const std::string& lm_search, fe_t* fe,
                                      const CepstralSpread* spread, const Audio& audio, const std::string& words) {
  if (ps_set_search(ps, kAlignSearch) < 0) return std::nullopt;
  // The n-gram search is the decoder's again however this ends (search_whole throws on a decoder failure).
  struct Restore {
    ps_decoder_t* ps;
    const std::string& name;
    ~Restore() { ps_set_search(ps, name.c_str()); }
  } restore{ps, lm_search};
  search_whole(ps, fe, spread, audio);
  std::int32_t path = 0;
  const char* heard = ps_get_hyp(ps, &path);
  // A search that ran out of beam before the sentence's end gives its best partial path: no alignment.
  if (!heard || plain_sentence(heard) != plain_sentence(words)) return std::nullopt;
  double acoustic = 0;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    std::int32_t ascr = 0, lscr = 0, lback = 0;
    ps_seg_prob(seg, &ascr, &lscr, &lback);
    acoustic += ascr;
  }
  const int frames = ps_get_n_frames(ps);
  if (frames <= 0) return std::nullopt;
  return acoustic / frames;
}

}  // namespace

Recognizer Recognizer::load(const RecognizerOptions& given) {
  RecognizerOptions options = given;
  if (options.acoustic_model.empty()) options.acoustic_model = default_acoustic_model();
  if (options.alternatives < 1 || options.alternatives > 64)
    throw SpeechError("the number of alternatives must be 1 to 64, not " + std::to_string(options.alternatives));
  require_file(options.acoustic_model + "/mdef", "acoustic model", "Debian: apt-get install pocketsphinx-en-us");
  require_file(options.language_model, "speech language model", "make it with `nlbtc speech-model`");
  require_file(options.dictionary, "pronunciation dictionary", "make it with `nlbtc speech-model`");
  if (!options.acoustic_means.empty()) {
    require_file(options.acoustic_means, "adapted acoustic means", "make them with bench/speech/adapt.sh");
    require_means_of_model(options.acoustic_means, options.acoustic_model);
  }
  err_set_logfp(nullptr);  // PocketSphinx logs every setting it reads; our errors say what matters
  std::vector<std::string> args = {"nlbtc",  "-hmm",   options.acoustic_model, "-lm",      options.language_model,
                                   "-dict",  options.dictionary, "-logfn", "/dev/null"};
  if (!options.acoustic_means.empty()) {
    args.push_back("-mean");
    args.push_back(options.acoustic_means);
  }
  for (const auto& [name, value] : kDecoderSettings) {
    args.push_back(name);
    args.push_back(value);
  }
  for (const auto& [name, value] : options.decoder_settings) {
    args.push_back(name);
    args.push_back(value);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  cmd_ln_t* config = cmd_ln_parse_r(nullptr, ps_args(), static_cast<int>(argv.size()), argv.data(), FALSE);
  if (!config) throw SpeechError("PocketSphinx rejected its configuration");
  auto decoder = std::make_shared<Decoder>();
  decoder->ps = ps_init(config);
  cmd_ln_free_r(config);  // ps_init holds its own reference
  if (!decoder->ps)
    throw SpeechError("PocketSphinx could not load " + options.language_model + " with " + options.dictionary +
                      " and the acoustic model " + options.acoustic_model);
  for (const double warp : options.warps) {
    if (!(warp >= 0.5 && warp <= 2.0)) throw SpeechError("a warp must be 0.5 to 2, not " + std::to_string(warp));
    // Off (rewarp_below 0, the default): no front end is built that no pass would use.
    if (options.rewarp_below > 0) decoder->warped.push_back(warped_front_end(decoder->ps, warp));
  }
  if (options.narrow_cepstral_spread) decoder->spread = acoustic_model_spread(
        options.acoustic_model,
        options.acoustic_means.empty() ? options.acoustic_model + "/means" : options.acoustic_means);
  if (!options.vtln_warps.empty()) {
    // ps_init names the search of -lm "_default" (PS_DEFAULT_SEARCH, a private header's). Looked up by that
    // name: ps_get_search iterates a hash table and leaks the iterator (24 bytes a decoder; LeakSanitizer).
    constexpr const char* kDefaultSearch = "_default";
    if (ps_get_lm(decoder->ps, kDefaultSearch) != nullptr) {
      decoder->lm_search = kDefaultSearch;
    } else if (const char* name = ps_get_search(decoder->ps)) {
      decoder->lm_search = name;
    }
    for (const double warp : options.vtln_warps) {
      if (!(warp >= 0.5 && warp <= 2.0)) throw SpeechError("a warp must be 0.5 to 2, not " + std::to_string(warp));
      decoder->vtln.push_back(warp == 1.0 ? nullptr : warped_front_end(decoder->ps, warp));
    }
  }
  return Recognizer(std::move(decoder), std::move(options));
}

std::vector<std::array<float, Recognizer::kCepstra>> Recognizer::cepstra(const Audio& audio) const {
  const Audio heard = with_noise_floor(with_silence_around(audio, options_.silence_around_seconds), options_.noise_floor_db);
  const std::lock_guard lock(decoder_->mutex);
  fe_t* fe = ps_get_fe(decoder_->ps);
  if (fe_get_output_size(fe) != static_cast<int>(kCepstra))
    throw SpeechError("the acoustic model's front end makes " + std::to_string(fe_get_output_size(fe)) +
                      " cepstra a frame, not " + std::to_string(kCepstra));
  Cepstra features = cepstra_of(fe, heard);
  if (decoder_->spread) narrow_spread(features.frames, *decoder_->spread);
  std::vector<std::array<float, kCepstra>> out(features.frames.size());
  for (std::size_t f = 0; f < out.size(); ++f) std::copy_n(features.frames[f], kCepstra, out[f].begin());
  return out;
}

Transcript Recognizer::transcribe(const Audio& audio) const {
  Transcript out;
  out.audio_seconds = audio.seconds();
  if (const std::optional<std::string> quiet = silence_problem(audio)) {
    out.hearing = Hearing::Silence;
    out.problem = *quiet;
    return out;
  }
  const std::lock_guard lock(decoder_->mutex);
  const double started = thread_cpu_seconds();
  const CepstralSpread* spread = decoder_->spread ? &*decoder_->spread : nullptr;
  Audio floored = with_noise_floor(audio, options_.noise_floor_db);
  out.alternatives = decode(decoder_->ps, nullptr, spread, floored, options_.alternatives);
  // A recording cut at its first and last sound is heard again with quiet added around it
  // (with_silence_around), and that hearing kept. Not when the recording as it is held no word: noise and
  // music that fill a recording are words to a decoder given silence to start and end in ("four", 100% sure).
  if (!out.alternatives.empty()) {
    if (Audio padded = with_silence_around(audio, options_.silence_around_seconds);
        padded.samples.size() != audio.samples.size()) {  // something was added
      floored = with_noise_floor(padded, options_.noise_floor_db);
      out.alternatives = decode(decoder_->ps, nullptr, spread, floored, options_.alternatives);
    }
  }
  // A voice far from the acoustic model's speakers leaves the plain pass unsure; then the warped front ends
  // get their turn, in order, until one pass is sure enough, and the pass whose best hypothesis is surest is
  // kept (the earlier one on a tie). Audio in which the plain pass heard no word (noise, music) is not given a
  // second chance to hear some.
  const auto sureness = [](const std::vector<Hypothesis>& h) { return h.empty() ? -1.0 : h.front().confidence; };
  for (std::size_t i = 0; i < decoder_->warped.size(); ++i) {
    if (out.alternatives.empty() || sureness(out.alternatives) >= options_.rewarp_below) break;
    std::vector<Hypothesis> warped = decode(decoder_->ps, decoder_->warped[i], spread, floored, options_.alternatives);
    if (sureness(warped) > sureness(out.alternatives)) {
      out.alternatives = std::move(warped);
      out.warp = options_.warps[i];
    }
  }
  // Maximum-likelihood vocal-tract-length normalization (the textbook way, Lee & Rose 1996): the words the
  // plain pass heard best are aligned to the features of every warp of the grid, and the recording is decoded
  // again at the warp whose alignment scores best per frame, when that is not 1. The first pass's words are
  // only a guide to which sounds to fit; the second pass searches the whole LM again.
  if (!decoder_->vtln.empty() && !out.alternatives.empty() && sureness(out.alternatives) < options_.vtln_below &&
      set_alignment(decoder_->ps, out.alternatives.front().words)) {
    std::optional<std::size_t> best;
    std::optional<double> best_score;
    for (std::size_t i = 0; i < decoder_->vtln.size(); ++i) {
      const std::optional<double> score = alignment_score(decoder_->ps, decoder_->lm_search, decoder_->vtln[i], spread,
                                                          floored, out.alternatives.front().words);
      out.alignment_scores.emplace_back(options_.vtln_warps[i], score.value_or(-1e30));
      if (score && (!best_score || *score > *best_score)) {
        best = i;
        best_score = score;
      }
    }
    // A voice that fits a warp under 1 best sits lower than the model's speakers (a man's, most male
    // synthesizers'): warping it down lost trees on the tuning set (312 right against the plain pass's 317,
    // bench/speech/README.md), so unless vtln_decode_down it is heard as the plain pass heard it.
    if (best && options_.vtln_warps[*best] != out.warp && (options_.vtln_warps[*best] > 1 || options_.vtln_decode_down)) {
      std::vector<Hypothesis> warped = decode(decoder_->ps, decoder_->vtln[*best], spread, floored, options_.alternatives);
      if (!warped.empty() && (!options_.vtln_keep_surer || sureness(warped) > sureness(out.alternatives))) {
        out.alternatives = std::move(warped);
        out.warp = options_.vtln_warps[*best];
      }
    }
  }
  out.decode_seconds = thread_cpu_seconds() - started;
  if (out.alternatives.empty()) {
    out.hearing = Hearing::NothingHeard;
    out.problem = "no command heard (the audio has sound but no words the robot knows)";
    return out;
  }
  return choose(out, 0, options_.min_confidence);
}

}  // namespace nlbtc::speech
