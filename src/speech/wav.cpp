// RIFF/WAVE reading and writing, and resampling to the acoustic model's 16 kHz.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "nlbtc/speech.hpp"

namespace nlbtc::speech {
namespace {

std::uint32_t le32(std::string_view b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3])) << 24;
}
std::uint16_t le16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | static_cast<unsigned char>(b[at + 1]) << 8);
}

std::string shown(std::string_view four) {
  std::string out;
  for (char c : four) out += (c >= 32 && c < 127) ? c : '?';
  return "'" + out + "'";
}

[[noreturn]] void fail(std::string_view name, const std::string& message) {
  throw AudioError(std::string(name) + ": " + message);
}

// Windowed-sinc resampling (Hann window, 16 zero crossings), low-pass at the
// lower Nyquist frequency so that 44.1/48 kHz audio does not alias.
std::vector<float> resample(const std::vector<float>& in, int from_rate) {
  if (from_rate == kSampleRate) return in;
  const double ratio = static_cast<double>(kSampleRate) / from_rate;
  const double cutoff = std::min(1.0, ratio);
  constexpr int kHalfWidth = 16;
  const double support = kHalfWidth / cutoff;
  const auto out_size = static_cast<std::size_t>(std::floor(static_cast<double>(in.size()) * ratio));
  std::vector<float> out(out_size);
  for (std::size_t i = 0; i < out_size; ++i) {
    const double center = static_cast<double>(i) / ratio;
    const long first = static_cast<long>(std::ceil(center - support));
    const long last = static_cast<long>(std::floor(center + support));
    double sum = 0;
    for (long j = std::max(0L, first); j <= last && j < static_cast<long>(in.size()); ++j) {
      const double x = (static_cast<double>(j) - center) * cutoff;
      const double sinc = x == 0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
      const double window = 0.5 + 0.5 * std::cos(std::numbers::pi * x / kHalfWidth);
      sum += static_cast<double>(in[static_cast<std::size_t>(j)]) * sinc * window * cutoff;
    }
    out[i] = static_cast<float>(sum);
  }
  return out;
}

}  // namespace

Audio decode_wav(std::string_view bytes, std::string_view name) {
  if (bytes.empty()) fail(name, "empty input (expected a WAV file: 'RIFF' ... 'WAVE')");
  if (bytes.size() < 12 || bytes.substr(0, 4) != "RIFF" || bytes.substr(8, 4) != "WAVE") {
    if (bytes.size() >= 12 && bytes.substr(0, 4) == "RIFF")
      fail(name, "not a WAV file: a RIFF file of type " + shown(bytes.substr(8, 4)) + " (expected 'WAVE')");
    fail(name, "not a WAV file (expected 'RIFF' ... 'WAVE' at the start, found " +
                   shown(bytes.substr(0, std::min<std::size_t>(4, bytes.size()))) + ")");
  }
  std::uint16_t format = 0, channels = 0, bits = 0;
  std::uint32_t rate = 0;
  bool have_format = false;
  std::string_view data;
  bool have_data = false;
  for (std::size_t at = 12; at < bytes.size();) {
    if (at + 8 > bytes.size()) fail(name, "truncated WAV: a chunk header is cut off at byte " + std::to_string(at));
    const std::string_view id = bytes.substr(at, 4);
    std::uint64_t size = le32(bytes, at + 4);
    const std::size_t body = at + 8;
    if (id == "data") {
      const std::uint64_t available = bytes.size() - body;
      if (size == 0 || size == 0xFFFFFFFFu || size == 0x7FFFFFFFu) {
        size = available;  // a streamed recording: the size was never filled in
      } else if (size > available) {
        fail(name, "truncated WAV: the data chunk says " + std::to_string(size) + " bytes of audio, the file holds " +
                       std::to_string(available));
      }
      data = bytes.substr(body, static_cast<std::size_t>(size));
      have_data = true;
      break;
    }
    if (size > bytes.size() - body)
      fail(name, "truncated WAV: the " + shown(id) + " chunk says " + std::to_string(size) + " bytes, the file holds " +
                     std::to_string(bytes.size() - body));
    if (id == "fmt ") {
      if (size < 16) fail(name, "malformed WAV: the 'fmt ' chunk has " + std::to_string(size) + " bytes (expected 16 or more)");
      format = le16(bytes, body);
      channels = le16(bytes, body + 2);
      rate = le32(bytes, body + 4);
      bits = le16(bytes, body + 14);
      if (format == 0xFFFE && size >= 26) format = le16(bytes, body + 24);  // WAVE_FORMAT_EXTENSIBLE: the subformat
      have_format = true;
    }
    at = body + static_cast<std::size_t>(size) + (size & 1);
  }
  if (!have_format) fail(name, "malformed WAV: no 'fmt ' chunk before the audio");
  if (!have_data) fail(name, "truncated WAV: no 'data' chunk (the file ends after the header)");
  const bool pcm = format == 1 && (bits == 8 || bits == 16 || bits == 24 || bits == 32);
  const bool floating = format == 3 && bits == 32;
  if (!pcm && !floating)
    fail(name, "unsupported WAV encoding (format " + std::to_string(format) + ", " + std::to_string(bits) +
                   " bits); expected PCM 16-bit (or 8/24/32-bit PCM, 32-bit float)");
  if (channels == 0) fail(name, "malformed WAV: 0 channels");
  if (rate < 8000 || rate > 48000)
    fail(name, "unsupported sample rate " + std::to_string(rate) + " Hz (expected 16000 Hz; 8000 to 48000 are resampled)");
  const std::size_t frame = static_cast<std::size_t>(channels) * (bits / 8);
  const std::size_t frames = data.size() / frame;
  if (static_cast<double>(frames) / rate > kMaxSeconds)
    fail(name, "the recording is " + std::to_string(static_cast<int>(static_cast<double>(frames) / rate)) +
                   " s long; at most " + std::to_string(static_cast<int>(kMaxSeconds)) + " s is recognized");
  std::vector<float> mono(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    double sum = 0;
    for (std::size_t c = 0; c < channels; ++c) {
      const std::size_t at = f * frame + c * (bits / 8);
      double v = 0;
      if (floating) {
        float x;
        const std::uint32_t raw = le32(data, at);
        std::memcpy(&x, &raw, sizeof x);
        v = std::isfinite(x) ? static_cast<double>(x) * 32768.0 : 0.0;
      } else if (bits == 8) {
        v = (static_cast<unsigned char>(data[at]) - 128) * 256.0;
      } else if (bits == 16) {
        v = static_cast<std::int16_t>(le16(data, at));
      } else if (bits == 24) {
        const std::int32_t x = static_cast<std::int32_t>(le32(std::string(data.substr(at, 3)) + '\0', 0) << 8) >> 8;
        v = x / 256.0;
      } else {
        v = static_cast<std::int32_t>(le32(data, at)) / 65536.0;
      }
      sum += v;
    }
    mono[f] = static_cast<float>(sum / channels);
  }
  const std::vector<float> resampled = resample(mono, static_cast<int>(rate));
  Audio audio;
  audio.source_rate = static_cast<int>(rate);
  audio.samples.reserve(resampled.size());
  for (float v : resampled)
    audio.samples.push_back(static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L)));
  return audio;
}

std::string encode_wav(const Audio& audio) {
  const auto data_size = static_cast<std::uint32_t>(audio.samples.size() * 2);
  std::string out;
  auto put32 = [&out](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
  };
  auto put16 = [&out](std::uint16_t v) {
    out += static_cast<char>(v & 0xFF);
    out += static_cast<char>(v >> 8);
  };
  out += "RIFF";
  put32(36 + data_size);
  out += "WAVEfmt ";
  put32(16);
  put16(1);
  put16(1);
  put32(kSampleRate);
  put32(kSampleRate * 2);
  put16(2);
  put16(16);
  out += "data";
  put32(data_size);
  for (std::int16_t s : audio.samples) put16(static_cast<std::uint16_t>(s));
  return out;
}

}  // namespace nlbtc::speech
