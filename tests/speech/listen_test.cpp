// `nlbtc listen` on real audio: commands synthesized at test time with espeak-ng
// (two voices, two speeds, sox to 16 kHz mono), and the recordings that must
// never give a tree: silence, noise, music, a truncated WAV, a file that is not
// a WAV. A handful of recordings only; bench/speech/run.sh is the full set.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "nlbtc/io.hpp"
#include "nlbtc/speech.hpp"
#include "../support/scratch_dir.hpp"

namespace {

using nlbtc::test::RunResult;

class Listen : public nlbtc::test::ScratchDirTest {
 protected:
  Listen() : ScratchDirTest("listen") {}

  // `words` said by espeak-ng `voice` at `speed` words per minute, as a 16 kHz mono 16-bit WAV with 0.3 s of
  // silence around it, as a recording has (`padded` false: cut at the first and last sound, as espeak-ng writes
  // it). sox -R: its dither is random otherwise, and that noise alone moves a confidence by several points.
  std::string say(const std::string& words, const std::string& voice, int speed, int rate = 16000,
                  bool padded = true) const {
    const std::string raw = path("raw.wav"), wav = path(voice + "-" + std::to_string(speed) + ".wav");
    shell(std::string(ESPEAK_NG) + " -v " + voice + " -s " + std::to_string(speed) + " -w " + raw + " '" + words + "'");
    shell(std::string(SOX) + " -R -q " + raw + " -r " + std::to_string(rate) + " -c 1 -b 16 " + wav +
          (padded ? " pad 0.3 0.3" : ""));
    return wav;
  }

  // The mechanisms below (noise floor, narrowed spread, British variants, warps) are shown on the acoustic
  // model as PocketSphinx ships it: the adapted means (model/robot.means, the default) hear these recordings
  // right with each mechanism off too.
  static constexpr const char* kUnadapted = " --acoustic-means none";

  RunResult listen(const std::string& args) const {
    return capture(std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR + "/nlbtc listen " + args + " </dev/null");
  }

  // The shipped pronunciations without their British variants (nlbtc speech-model --no-british-variants).
  std::string us_only_dictionary() const {
    const std::string stem = path("us-only");
    shell("cd " NLBTC_SOURCE_DIR " && " + std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR +
          "/nlbtc speech-model --no-british-variants -o " + stem);
    return stem + ".dic";
  }

  void expect_heard(const std::string& wav, const std::string& words, const std::string& lf,
                    const std::string& flags = "") const {
    const RunResult r = listen(wav + flags + " --emit lf");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.substr(0, r.err.find("  (")), "heard: " + words) << r.err;
    EXPECT_EQ(r.out, lf);
  }

  void expect_refused(const std::string& args, const std::string& message) const {
    const RunResult r = listen(args);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.out, "");  // never a tree
    EXPECT_EQ(r.err, message);
  }
};

// The LM's fillings are drawn from a seed: the same seed and sample counts write the same files, another seed
// other counts (bench/speech/README.md measures how much a draw moves what is heard).
TEST_F(Listen, SpeechModelFillingsFollowTheirSeedAndSampleCounts) {
  const auto lm = [&](const std::string& name, int per_phrase, int seed) {
    shell("cd " NLBTC_SOURCE_DIR " && " + std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR +
          "/nlbtc speech-model --samples-per-line 1 --samples-per-phrase " + std::to_string(per_phrase) +
          " --fill-seed " + std::to_string(seed) + " -o " + path(name) + " 2>/dev/null");
    return nlbtc::read_file(path(name + ".lm"));
  };
  const std::string seed_14 = lm("a", 3, 14);
  EXPECT_EQ(lm("b", 3, 14), seed_14);
  EXPECT_NE(lm("c", 3, 15), seed_14);
  EXPECT_NE(lm("d", 4, 14), seed_14);
  EXPECT_EQ(seed_14.rfind("\\data\\\nngram 1=", 0), 0u) << seed_14.substr(0, 100);
}

TEST_F(Listen, CommandsInTwoVoicesAtTwoSpeeds) {
  expect_heard(say("go forward five meters", "en-us+klatt2", 140), "go forward five meters",
               "( seq ( move ( forward lambda ( $0 ( 5 m ) ) ) ) )\n");
  expect_heard(say("dive two meters then turn left ninety degrees", "en-us+klatt2", 180),
               "dive two meters then turn left ninety degrees",
               "( seq ( move ( down lambda ( $0 ( 2 m ) ) ) ) ( move ( turn_left lambda ( $1 ( 90 deg ) ) ) ) )\n");
  expect_heard(say("find the orange buoy then grab it", "en-us+klatt3", 180), "find the orange buoy then grab it",
               "( seq ( find ( val lambda ( $0 ( \"orange buoy\" ) ) ) ) ( grab ( val lambda ( $1 ( \"orange buoy\" ) ) ) ) )\n");
  expect_heard(say("level off at one point five meters", "en-us+klatt3", 140), "level off at one point five meters",
               "( seq ( flatten ( num lambda ( $0 ( 1.5 m ) ) ) ) )\n");
}

// A word's confidence is the lattice's summed posterior for its sound over its frames. Taking one lattice link's
// posterior (as before) split the mass between "two" and "to" and between near-identical word boundaries: this
// recording, heard word for word, was 16% sure and refused at the default 20%.
TEST_F(Listen, AClearlyHeardCommandIsSureDespiteHomophones) {
  const RunResult r = listen(say("dive two meters then turn left ninety degrees", "en-us+klatt2", 140) +
                             " --min-confidence 0.5 --emit lf");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "( seq ( move ( down lambda ( $0 ( 2 m ) ) ) ) ( move ( turn_left lambda ( $1 ( 90 deg ) ) ) ) )\n");
}

// Every pronunciation of a word counts for the word: the lattice held "to" as T UW, T AH and T IH, and "one"
// twice; counted apart, this recording, heard word for word, was 16% sure and refused at the default 20%.
// (Measured with the US pronunciations alone: the British variants, since stop 24, give the lattice more paths,
// and this recording, heard word for word, is 29% sure with them.)
TEST_F(Listen, EveryPronunciationOfAWordCountsForIt) {
  const RunResult r = listen(say("move one meter to the right", "en-us+klatt2", 175) + " --speech-dict " +
                             us_only_dictionary() + " --emit lf");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.substr(0, r.err.find("  (")), "heard: move one meter to the right") << r.err;
  EXPECT_EQ(r.out, "( seq ( move ( right lambda ( $0 ( 1 m ) ) ) ) )\n");
}

// A British voice (RP, no R after a vowel, "half" with the vowel of "father") matched through the dictionary's
// British variants; with the US pronunciations alone it was heard as "pick up bottle and", unsure.
TEST_F(Listen, ABritishVoiceIsHeardThroughTheBritishPronunciations) {
  const std::string wav = say("make a half turn", "en-gb-x-rp", 155);
  expect_heard(wav, "make a half turn", "( seq ( move ( yaw lambda ( $0 ( 180 deg ) ) ) ) )\n");
  expect_heard(wav, "make a half turn", "( seq ( move ( yaw lambda ( $0 ( 180 deg ) ) ) ) )\n", kUnadapted);
  const RunResult us_only = listen(wav + kUnadapted + " --speech-dict " + us_only_dictionary() + " --emit lf");
  EXPECT_NE(us_only.err.substr(0, us_only.err.find("  (")), "heard: make a half turn") << us_only.err;
}

// espeak-ng's default voice is a formant synthesizer: no noise at all between its harmonics, unlike any
// recording the acoustic model was trained on. Heard as it is (no noise floor, the cepstra as PocketSphinx makes
// them), this command is "do loop two meters", 66% sure (a tree moving 2 m in z); with the noise floor listen
// adds (with_noise_floor) it is heard right. (Until stop 26 the recording was "go back three feet", heard "go
// grab three feet"; the LM that weighs "go" and "back" as operators use them hears that one right without the
// floor.) Since stop 27 the narrowed cepstral spread (below) hears it right without the floor too.
TEST_F(Listen, AFormantVoiceIsHeardRightThroughTheNoiseFloor) {
  const std::string wav = say("move left two meters", "en-us", 155);
  expect_heard(wav, "move left two meters", "( seq ( move ( left lambda ( $0 ( 2 m ) ) ) ) )\n");
  const RunResult floored = listen(wav + kUnadapted + " --no-spread-narrowing --emit lf");
  EXPECT_EQ(floored.err.substr(0, floored.err.find("  (")), "heard: move left two meters") << floored.err;
  const RunResult neither = listen(wav + kUnadapted + " --noise-floor 0 --no-spread-narrowing --emit lf");
  EXPECT_NE(neither.err.substr(0, neither.err.find("  (")), "heard: move left two meters") << neither.err;
}

// espeak-ng writes a command with almost no silence before its first word or after its last. As it is, this
// one is heard "go left a meter", 100% sure: a tree moving 1 m instead of 2. With the quiet at either end
// topped up to 0.3 s (the default, with_silence_around) it is heard right.
TEST_F(Listen, ATightlyCutRecordingIsHeardRightThroughTheSilenceAddedAroundIt) {
  const std::string wav = say("go left two meters", "en-us+klatt", 210, 16000, false);
  expect_heard(wav, "go left two meters", "( seq ( move ( left lambda ( $0 ( 2 m ) ) ) ) )\n");
  const RunResult as_cut = listen(wav + " --silence-around 0 --emit lf");
  EXPECT_NE(as_cut.err.substr(0, as_cut.err.find("  (")), "heard: go left two meters") << as_cut.err;
}

// A pause where the command was written with a comma ends a step, and a pause shortens as the speaker speeds
// up: at 175-195 wpm espeak-ng's comma after "done" is shorter than the 18 frames that were the rule until stop 30,
// and the robot was told to say "done bring the sample back". The rule is now relative to the command's frames
// per word (with_pauses): five voices at 175, 185 and 195 wpm were heard with the comma 13 times of 15, 0 before.
TEST_F(Listen, AFastSpeakersShortPauseIsStillAComma) {
  expect_heard(say("say done, bring the sample back", "en-us+m3", 185), "say done bring the sample back",
               "( seq ( say ( words lambda ( $0 ( \"done\" ) ) ) ) ( bring ( val lambda ( $1 ( \"sample\" ) ) ) ) )\n");
}

// The acoustic model's means adapted to the robot's commands (model/robot.means, bench/speech/adapt.sh; from
// voices and commands other than these, the New York accent in other voice variants since stop 30): New York
// English at 210 wpm says "dive ten feet", heard right but only 16% sure with PocketSphinx's own means
// (refused), and 97% sure with the adapted ones (99% since stop 30). Another acoustic
// model is heard with its own means; a means file named but missing is an error naming it.
TEST_F(Listen, TheAdaptedAcousticMeansHearAVoiceTheModelAloneIsUnsureOf) {
  const std::string wav = say("dive ten feet", "en-us-nyc", 210);
  expect_heard(wav, "dive ten feet", "( seq ( move ( down lambda ( $0 ( 10 ft ) ) ) ) )\n");
  const RunResult own = listen(wav + kUnadapted + " --emit lf");
  EXPECT_EQ(own.exit_code, 1) << own.err;
  EXPECT_EQ(own.err.substr(0, own.err.find("  (")), "heard (unsure): dive ten feet") << own.err;
  EXPECT_EQ(own.out, "");
  expect_heard(wav, "dive ten feet", "( seq ( move ( down lambda ( $0 ( 10 ft ) ) ) ) )\n",
               " --acoustic-means " NLBTC_SOURCE_DIR "/model/robot.means");
  // The means beside the model adapt en-us: another acoustic model (here en-us named) hears with its own.
  const RunResult other_model = listen(wav + " --acoustic-model " + nlbtc::speech::default_acoustic_model() + " --emit lf");
  EXPECT_EQ(other_model.exit_code, 1) << other_model.err;
  EXPECT_EQ(other_model.err.substr(0, other_model.err.find('\n')), own.err.substr(0, own.err.find('\n')));
  const RunResult missing = listen(wav + " --acoustic-means " + path("missing.means"));
  EXPECT_EQ(missing.exit_code, 2);  // a usage error, as a missing LM is
  EXPECT_EQ(missing.out, "");
  EXPECT_EQ(missing.err, "nlbtc: error: " + path("missing.means") +
                             ": cannot open the adapted acoustic means (no such file; make them with "
                             "bench/speech/adapt.sh)\n");
}

// espeak-ng's Scottish voice spreads its cepstra c3-c12 about twice as wide as the acoustic model's Gaussians
// do. As PocketSphinx makes them, this command is "go deeper like forty five degrees" (a dive, refused only
// because degrees do not fit a depth); with the spread narrowed to the model's (the default) it is heard right.
TEST_F(Listen, AWideSpreadVoiceIsHeardRightThroughTheNarrowedSpread) {
  const std::string wav = say("rotate right forty five degrees", "en-gb-scotland", 160);
  expect_heard(wav, "rotate right forty five degrees", "( seq ( move ( turn_right lambda ( $0 ( 45 deg ) ) ) ) )\n");
  expect_heard(wav, "rotate right forty five degrees", "( seq ( move ( turn_right lambda ( $0 ( 45 deg ) ) ) ) )\n",
               kUnadapted);
  const RunResult as_made = listen(wav + kUnadapted + " --no-spread-narrowing --emit lf");
  EXPECT_NE(as_made.err.substr(0, as_made.err.find("  (")), "heard: rotate right forty five degrees") << as_made.err;
  EXPECT_EQ(as_made.out, "");
}

// A female formant voice (en-us+f3): its formants sit higher than those of the acoustic model's speakers, and
// the plain pass (the default) hears "nine three meters", unsure. (Until stop 25 this was en-us+f2, heard
// "guide three meters"; the LM drawn from ten times the fillings hears that one right.) With --rewarp-below, listen decodes a recording it is unsure
// of again with the frequencies divided by 1.2 (a vocal-tract-length warp) and keeps the surer pass. With --vtln
// the words first heard are aligned to the features of every warp of kVtlnWarps, and the recording decoded
// again at the warp they fit best (one over 1 here).
TEST_F(Listen, AFemaleVoiceIsHeardRightThroughAWarpedPass) {
  const std::string wav = say("dive three meters", "en-us+f3", 160);
  for (const std::string flag : {"--rewarp-below 0.5", "--vtln"}) {
    const RunResult warped = listen(wav + kUnadapted + " " + flag + " --emit lf");
    EXPECT_EQ(warped.exit_code, 0) << flag << ": " << warped.err;
    EXPECT_EQ(warped.err.substr(0, warped.err.find("  (")), "heard: dive three meters") << flag << ": " << warped.err;
    EXPECT_EQ(warped.out, "( seq ( move ( down lambda ( $0 ( 3 m ) ) ) ) )\n") << flag;
  }
  // Since stop 27 the narrowed cepstral spread hears it right in the plain pass too; as PocketSphinx makes the
  // cepstra, the plain pass does not.
  const RunResult plain = listen(wav + kUnadapted + " --no-spread-narrowing --emit lf");
  EXPECT_NE(plain.err.substr(0, plain.err.find("  (")), "heard: dive three meters") << plain.err;
  expect_heard(wav, "dive three meters", "( seq ( move ( down lambda ( $0 ( 3 m ) ) ) ) )\n");
}

TEST_F(Listen, OtherRatesAreResampled) {
  const std::string wav = say("go forward five meters", "en-us+klatt2", 140, 22050);
  const RunResult r = listen(wav + " --emit lf");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "nlbtc: note: " + wav + ": resampled from 22050 Hz to 16000 Hz");
  EXPECT_EQ(r.out, "( seq ( move ( forward lambda ( $0 ( 5 m ) ) ) ) )\n");
}

TEST_F(Listen, StandardInput) {
  const std::string wav = say("go forward five meters", "en-us+klatt2", 140);
  const std::string command = std::string(NLBTC_TEST_EMULATOR) + NLBTC_BINARY_DIR + "/nlbtc listen - --emit lf <" + wav +
                              " >" + path("stdout.txt") + " 2>/dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(nlbtc::read_file(path("stdout.txt")), "( seq ( move ( forward lambda ( $0 ( 5 m ) ) ) ) )\n");
}

// A recording heard 84% sure: "go forward five meters" is heard 100% sure (as sure as a posterior rounds to),
// which even --min-confidence 1 accepts.
TEST_F(Listen, LowConfidenceSaysSoInsteadOfCompilingAGuess) {
  const std::string wav = say("dive two meters then turn left ninety degrees", "en-us+klatt2", 140);
  const RunResult r = listen(wav + " --min-confidence 1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.substr(0, r.err.find("  (")), "heard (unsure): dive two meters then turn left ninety degrees") << r.err;
  EXPECT_NE(r.err.find("nlbtc: error: " + wav + ": not sure what was said (confidence "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", below 100%); say it again; nothing compiled\n"), std::string::npos) << r.err;
}

TEST_F(Listen, SilenceNoiseAndMusicGiveNoTree) {
  const std::string silence = path("silence.wav"), noise = path("noise.wav"), music = path("music.wav");
  shell(std::string(SOX) + " -n -r 16000 -b 16 -c 1 " + silence + " trim 0 2");
  shell(std::string(SOX) + " -n -r 16000 -b 16 -c 1 " + noise + " synth 3 whitenoise vol 0.3");
  shell(std::string(SOX) + " -n -r 16000 -b 16 -c 1 " + music +
        " synth 0.4 pluck C4 : synth 0.4 pluck E4 : synth 0.4 pluck G4 : synth 0.4 pluck C5 : synth 0.8 sine 440");
  expect_refused(silence, "nlbtc: error: " + silence + ": no speech heard: the recording is silent; nothing compiled\n");
  expect_refused(noise, "nlbtc: error: " + noise +
                            ": no command heard (the audio has sound but no words the robot knows); nothing compiled\n");
  expect_refused(music, "nlbtc: error: " + music +
                            ": no command heard (the audio has sound but no words the robot knows); nothing compiled\n");
}

// Louder and other noise, chords (three notes at once) and a 44.1 kHz stereo piece: the wide beams and the
// N-best search must not turn any of them into words.
TEST_F(Listen, OtherNoiseAndChordsGiveNoTree) {
  const std::vector<std::pair<std::string, std::string>> sounds = {
      {"loud-noise.wav", "-r 16000 -b 16 -c 1 {} synth 3 whitenoise vol 0.8"},
      {"pink-noise.wav", "-r 16000 -b 16 -c 1 {} synth 3 pinknoise vol 0.5"},
      {"chords.wav", "-r 16000 -b 16 -c 1 {} synth 1 pluck C4 pluck E4 pluck G4 : synth 1 pluck F4 pluck A4 pluck C5"},
      {"stereo-music.wav", "-r 44100 -b 16 -c 2 {} synth 4 pluck C3 pluck G3 pluck E4 tremolo 5 40"},
  };
  for (const auto& [name, synth] : sounds) {
    const std::string wav = path(name);
    std::string args = synth;
    args.replace(args.find("{}"), 2, wav);
    shell(std::string(SOX) + " -n " + args);
    const RunResult r = listen(wav + " --emit lf");
    EXPECT_EQ(r.exit_code, 1) << name;
    EXPECT_EQ(r.out, "") << name;  // never a tree
    EXPECT_NE(r.err.find("nlbtc: error: " + wav +
                         ": no command heard (the audio has sound but no words the robot knows); nothing compiled\n"),
              std::string::npos)
        << r.err;
  }
}

TEST_F(Listen, TruncatedAndNonWavFilesGiveClearErrors) {
  const std::string wav = say("go forward five meters", "en-us+klatt2", 140);
  const std::string bytes = nlbtc::read_file(wav);
  const std::string cut = path("cut.wav");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_refused(cut, "nlbtc: error: " + cut + ": truncated WAV: the data chunk says " +
                          std::to_string(bytes.size() - 44) + " bytes of audio, the file holds " +
                          std::to_string(bytes.size() / 2 - 44) + "; nothing compiled\n");
  const std::string text = path("command.txt");
  std::ofstream(text) << "go forward five meters\n";
  expect_refused(text, "nlbtc: error: " + text +
                           ": not a WAV file (expected 'RIFF' ... 'WAVE' at the start, found 'go f'); nothing compiled\n");
  const RunResult missing = listen(path("missing.wav"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.out, "");
}

}  // namespace
