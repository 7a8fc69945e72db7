// File plumbing shared by the CLI, the trainer and the model writer.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace nlbtc {

// An I/O failure, with a message that names the path and the OS reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a whole file ("-" is standard input). Throws IoError.
std::string read_file(const std::string& path);

// Writes `contents` to a temporary file beside `path`, flushes it to disk and
// renames it over `path`, so readers (a robot loading its mission) see either
// the old file or the complete new one, never half of it. "-" writes stdout.
// Throws IoError; on failure the temporary file is removed.
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace nlbtc
