// `nlbtc listen --mic`: the command recorded from ALSA (include/nlbtc/microphone.hpp)
// as WAV bytes, which run_listen then takes down the path of a WAV file.
#include "listen.hpp"

#include <CLI/CLI.hpp>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iostream>
#include <memory>

#include "nlbtc/io.hpp"
#include "nlbtc/microphone.hpp"

namespace nlbtc::cli {
namespace {

// One line typed at the terminal (standard input); false at end of input.
bool wait_for_enter() {
  char c = 0;
  for (;;) {
    const ssize_t n = ::read(STDIN_FILENO, &c, 1);
    if (n == 1 && c == '\n') return true;
    if (n == 0 || (n < 0 && errno != EINTR)) return false;
  }
}

// Whether a line was typed since the last call (never blocks).
bool enter_pressed() {
  pollfd key{STDIN_FILENO, POLLIN, 0};
  if (::poll(&key, 1, 0) <= 0) return false;
  (void)wait_for_enter();
  return true;
}

}  // namespace

void add_microphone_options(CLI::App& listen, ListenCommand& l, CLI::Option* input) {
  listen.add_flag("--mic", l.mic,
                  "record the command from the microphone (ALSA): at a terminal Enter starts and Enter stops; "
                  "without one it records at once and stops at a 1 s pause after speech")
      ->excludes(input);
  listen.add_option("--device", l.device, "ALSA capture device for --mic (arecord -L lists them)")->capture_default_str();
  listen.add_option("--seconds", l.seconds, "longest --mic recording in seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.5, speech::kMaxSeconds));
  listen.add_option("--save-recording", l.save_recording,
                    "also write the --mic recording to this WAV file (replay it with `nlbtc listen FILE`)");
}

// The command recorded from the microphone, as WAV bytes: what follows is the
// path of a WAV file (decode, recognize, show what was heard, compile).
std::optional<std::string> record_command(const ListenCommand& command) {
  std::unique_ptr<speech::FrameSource> microphone;
  try {
    microphone = speech::open_microphone(command.device);
  } catch (const speech::MicrophoneError& e) {
    report_error(e.what());
    return std::nullopt;
  }
  speech::RecordingRule rule;
  rule.max_seconds = command.seconds;
  char limit[32];
  std::snprintf(limit, sizeof limit, "at most %g s", command.seconds);
  if (::isatty(STDIN_FILENO)) {
    // Push-to-talk: nothing is recorded before the operator is ready.
    std::cerr << "press Enter to start speaking, and Enter again when done (" << limit << ")" << std::flush;
    if (!wait_for_enter()) {
      std::cerr << "\n";
      report_error("no Enter pressed (end of input); nothing recorded");
      return std::nullopt;
    }
    std::cerr << "recording from " << command.device << "... press Enter to stop\n";
    rule.stop_requested = enter_pressed;
  } else {
    rule.stop_at_pause = true;
    std::cerr << "recording from " << command.device << " (no terminal to press Enter at): speak now; it stops at a "
              << rule.pause_seconds << " s pause after speech, " << limit << "\n";
  }
  speech::Audio audio;
  try {
    audio = speech::record(*microphone, rule);
  } catch (const speech::MicrophoneError& e) {
    report_error(e.what());
    return std::nullopt;
  }
  char recorded[48];
  std::snprintf(recorded, sizeof recorded, "recorded %.1f s\n", audio.seconds());
  std::cerr << recorded;
  std::string wav = speech::encode_wav(audio);
  if (!command.save_recording.empty()) {
    try {
      write_file_atomically(command.save_recording, wav);
    } catch (const IoError& e) {
      report_error(e.what());
      return std::nullopt;
    }
  }
  return wav;
}

}  // namespace nlbtc::cli
