// The model file, little-endian throughout:
//
//   "NLBTC\0"                 6 bytes magic
//   u32 format version        kFormatVersion
//   u64 file size             total bytes, checksum included (tells truncation from damage)
//   u32 embedding, u32 hidden, u32 flags (bit 0: bidirectional; bit 1: LSTM
//   cells, GRU without; bit 2: input feeding; bit 3: copy mechanism; bits 8-15: layers - 1; so
//   one-layer GRU files are those of the first format version; any other bit
//   is refused)
//   u32 metadata length, bytes
//   2 x vocabulary:           u32 count, then per token u32 length, bytes
//   u32 tensor count, then per tensor u32 rows, u32 cols, rows*cols f32 (column-major)
//   version 2 only: u32 number of further ensemble members, then for each the
//   tensor section again (same shapes: same hyperparameters and vocabularies)
//   u32 CRC-32 (zlib) of every byte before it
//
// A single model is written as version 1, byte for byte as before ensembles
// existed; only an ensemble needs version 2.
//
// Every count is checked against the bytes that remain before anything is
// allocated, so a damaged header cannot ask for 10^12 floats.
#include <zlib.h>

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "model_impl.hpp"
#include "nlbtc/io.hpp"

namespace nlbtc::nn {

namespace {

constexpr char kMagic[6] = {'N', 'L', 'B', 'T', 'C', '\0'};
constexpr std::uint32_t kFormatVersion = 2;
constexpr std::uint32_t kSingleModelVersion = 1;
constexpr std::uint32_t kMaxMembers = 64;
constexpr std::size_t kPreambleSize = 6 + 4 + 8;
constexpr std::uint32_t kMaxDimension = 1u << 20;
constexpr std::uint32_t kBidirectionalFlag = 1u, kLstmFlag = 1u << 1, kInputFeedingFlag = 1u << 2, kCopyFlag = 1u << 3;
constexpr std::uint32_t kLayerShift = 8, kLayerMask = 0xFFu << kLayerShift;
constexpr std::uint32_t kKnownFlags = kBidirectionalFlag | kLstmFlag | kInputFeedingFlag | kCopyFlag | kLayerMask;

class Writer {
 public:
  void bytes(const void* data, std::size_t n) { out_.append(static_cast<const char*>(data), n); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  void text(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void floats(const float* data, std::size_t n) {
    if constexpr (std::endian::native == std::endian::little) {
      bytes(data, n * sizeof(float));
    } else {
      for (std::size_t i = 0; i < n; ++i) u32(std::bit_cast<std::uint32_t>(data[i]));
    }
  }
  std::string& buffer() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view data, const std::string& name) : data_(data), name_(name) {}
  [[noreturn]] void fail(const std::string& why) const {
    throw ModelError(name_ + ": corrupt model: " + why + " (at byte " + std::to_string(pos_) + ")");
  }
  std::size_t remaining() const { return data_.size() - pos_; }
  void need(std::size_t n, const char* what) const {
    if (n > remaining()) fail(std::string(what) + " runs past the end of the file");
  }
  std::uint32_t u32(const char* what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += 4;
    return v;
  }
  std::string text(const char* what) {
    const std::uint32_t n = u32(what);
    need(n, what);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  void floats(float* out, std::size_t n) {
    need(n * sizeof(float), "tensor data");
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(out, data_.data() + pos_, n * sizeof(float));
      pos_ += n * sizeof(float);
    } else {
      for (std::size_t i = 0; i < n; ++i) out[i] = std::bit_cast<float>(u32("tensor data"));
    }
  }

 private:
  std::string_view data_;
  const std::string& name_;
  std::size_t pos_ = kPreambleSize;
};

std::uint32_t crc32_of(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(bytes.size() - done, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + done), chunk);
    done += chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::uint64_t read_u64(std::string_view b, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}

void write_vocabulary(Writer& w, const Vocabulary& v) {
  w.u32(static_cast<std::uint32_t>(v.size()));
  for (const std::string& t : v.tokens()) w.text(t);
}

Vocabulary read_vocabulary(Reader& r, const char* which) {
  const std::uint32_t count = r.u32("vocabulary size");
  // Each entry takes at least its 4-byte length.
  if (count > r.remaining() / 4 || count > kMaxDimension) r.fail(std::string(which) + " vocabulary size " + std::to_string(count) + " is impossible");
  std::vector<std::string> tokens;
  tokens.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) tokens.push_back(r.text("vocabulary token"));
  try {
    return Vocabulary::from_tokens(std::move(tokens));
  } catch (const std::invalid_argument& e) {
    r.fail(std::string(which) + " " + e.what());
  }
}

void write_tensors(Writer& w, const std::vector<detail::TensorShape>& shapes, const detail::FloatBuffer& params) {
  w.u32(static_cast<std::uint32_t>(shapes.size()));
  const float* p = params.data();
  for (const detail::TensorShape& t : shapes) {
    w.u32(static_cast<std::uint32_t>(t.rows));
    w.u32(static_cast<std::uint32_t>(t.cols));
    const std::size_t n = static_cast<std::size_t>(t.rows) * t.cols;
    w.floats(p, n);
    p += n;
  }
}

detail::FloatBuffer read_tensors(Reader& r, const std::vector<detail::TensorShape>& expected) {
  const std::uint32_t count = r.u32("tensor count");
  if (count != expected.size())
    r.fail("expected " + std::to_string(expected.size()) + " tensors, found " + std::to_string(count));
  // Sizes come from already-bounded dimensions; compare with the bytes left before allocating.
  std::size_t total = 0;
  for (const detail::TensorShape& t : expected) total += static_cast<std::size_t>(t.rows) * t.cols;
  if (total > r.remaining() / sizeof(float)) r.fail("tensors larger than the file");
  detail::FloatBuffer params(total);
  float* p = params.data();
  for (const detail::TensorShape& t : expected) {
    const std::uint32_t rows = r.u32("tensor rows"), cols = r.u32("tensor cols");
    if (rows != static_cast<std::uint32_t>(t.rows) || cols != static_cast<std::uint32_t>(t.cols))
      r.fail("tensor " + t.name + " is " + std::to_string(rows) + "x" + std::to_string(cols) + ", expected " +
             std::to_string(t.rows) + "x" + std::to_string(t.cols));
    const std::size_t n = static_cast<std::size_t>(t.rows) * t.cols;
    r.floats(p, n);
    p += n;
  }
  for (float v : params)
    if (!std::isfinite(v)) r.fail("non-finite weight");
  return params;
}

}  // namespace

std::string serialize_model(const Model::Impl& impl) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.u32(impl.more_members.empty() ? kSingleModelVersion : kFormatVersion);
  w.u64(0);  // file size, patched below
  w.u32(static_cast<std::uint32_t>(impl.hyper.embedding));
  w.u32(static_cast<std::uint32_t>(impl.hyper.hidden));
  w.u32((impl.hyper.bidirectional ? kBidirectionalFlag : 0u) | (impl.hyper.cell == Cell::lstm ? kLstmFlag : 0u) |
        (impl.hyper.input_feeding ? kInputFeedingFlag : 0u) | (impl.hyper.copy ? kCopyFlag : 0u) |
        (static_cast<std::uint32_t>(impl.hyper.layers - 1) << kLayerShift));
  w.text(impl.metadata);
  write_vocabulary(w, impl.source);
  write_vocabulary(w, impl.target);
  const std::vector<detail::TensorShape> shapes = detail::parameter_shapes(impl.shapes());
  write_tensors(w, shapes, impl.params);
  if (!impl.more_members.empty()) {
    w.u32(static_cast<std::uint32_t>(impl.more_members.size()));
    for (const Model::Impl& member : impl.more_members) write_tensors(w, shapes, member.params);
  }
  std::string& out = w.buffer();
  const std::uint64_t total = out.size() + 4;
  for (int i = 0; i < 8; ++i) out[10 + i] = static_cast<char>((total >> (8 * i)) & 0xFF);
  w.u32(crc32_of(out));
  return std::move(out);
}

Model::Impl deserialize_model(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) throw ModelError(name + ": empty file, not an nlbtc model");
  const std::size_t magic_present = std::min(bytes.size(), sizeof kMagic);
  if (std::memcmp(bytes.data(), kMagic, magic_present) != 0) throw ModelError(name + ": not an nlbtc model (bad magic)");
  if (bytes.size() < kPreambleSize) throw ModelError(name + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
  std::uint32_t version = 0;
  for (int i = 0; i < 4; ++i) version |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[6 + i])) << (8 * i);
  if (version > kFormatVersion)
    throw ModelError(name + ": format version " + std::to_string(version) + " is newer than this nlbtc (" +
                     std::to_string(kFormatVersion) + ")");
  if (version == 0) throw ModelError(name + ": format version 0 is not a valid nlbtc model");
  const std::uint64_t declared = read_u64(bytes, 10);
  if (declared > bytes.size())
    throw ModelError(name + ": truncated (" + std::to_string(bytes.size()) + " of " + std::to_string(declared) +
                     " bytes)");
  if (declared < bytes.size() || declared < kPreambleSize + 4) {
    if (declared < kPreambleSize + 4) throw ModelError(name + ": checksum mismatch — the file is damaged");
    throw ModelError(name + ": " + std::to_string(bytes.size() - declared) +
                     " unexpected bytes after the end of the model");
  }
  const std::string_view body = bytes.substr(0, bytes.size() - 4);
  std::uint32_t stored = 0;
  for (int i = 0; i < 4; ++i)
    stored |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[body.size() + i])) << (8 * i);
  if (crc32_of(body) != stored) throw ModelError(name + ": checksum mismatch — the file is damaged");

  Reader r(body, name);
  Hyperparameters hyper;
  const std::uint32_t embedding = r.u32("embedding size"), hidden = r.u32("hidden size"), flags = r.u32("flags");
  const std::uint32_t layers = ((flags & kLayerMask) >> kLayerShift) + 1;
  // A bit this reader does not know is a setting it cannot run: refuse it
  // rather than decode with another network than the one trained.
  if ((flags & ~kKnownFlags) != 0) {
    char unknown[16];
    std::snprintf(unknown, sizeof unknown, "0x%x", flags & ~kKnownFlags);
    r.fail(std::string("unknown model flags ") + unknown + " (written by a newer nlbtc?)");
  }
  if (embedding == 0 || embedding > kMaxDimension || hidden == 0 || hidden > kMaxDimension ||
      layers > static_cast<std::uint32_t>(Hyperparameters::kMaxLayers))
    r.fail("impossible hyperparameters");
  hyper.embedding = static_cast<int>(embedding);
  hyper.hidden = static_cast<int>(hidden);
  hyper.bidirectional = (flags & kBidirectionalFlag) != 0;
  hyper.cell = (flags & kLstmFlag) != 0 ? Cell::lstm : Cell::gru;
  hyper.input_feeding = (flags & kInputFeedingFlag) != 0;
  hyper.copy = (flags & kCopyFlag) != 0;
  hyper.layers = static_cast<int>(layers);
  if (hyper.bidirectional && hidden % 2 != 0) r.fail("bidirectional model with odd hidden size");
  std::string metadata = r.text("metadata");
  Vocabulary source = read_vocabulary(r, "source");
  Vocabulary target = read_vocabulary(r, "target");
  const detail::Shapes shapes = detail::shapes_of(hyper, source.size(), target.size());
  const std::vector<detail::TensorShape> expected = detail::parameter_shapes(shapes);
  detail::FloatBuffer params = read_tensors(r, expected);
  std::vector<detail::FloatBuffer> more;
  if (version >= 2) {
    const std::uint32_t members = r.u32("ensemble member count");
    if (members == 0 || members >= kMaxMembers) r.fail("impossible ensemble member count " + std::to_string(members));
    for (std::uint32_t k = 0; k < members; ++k) more.push_back(read_tensors(r, expected));
  }
  if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " bytes left over after the last tensor");
  Model::Impl impl = make_model_impl(hyper, source, target, std::move(params));
  for (detail::FloatBuffer& member : more) impl.more_members.push_back(make_model_impl(hyper, source, target, std::move(member)));
  impl.metadata = std::move(metadata);
  return impl;
}

Model Model::load(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ModelError(path + ": is a directory, not a model file");
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const IoError& e) {
    throw ModelError(e.what());
  }
  return from_bytes(bytes, path);
}

void Model::save(const std::string& path) const {
  try {
    write_file_atomically(path, to_bytes());
  } catch (const IoError& e) {
    throw ModelError(e.what());
  }
}

}  // namespace nlbtc::nn
