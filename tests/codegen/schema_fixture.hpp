// The default schema, loaded once per test from data/schema/robot.xml.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "nlbtc/schema.hpp"

namespace nlbtc::testing {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

inline Schema default_schema() {
  const std::string path = std::string(NLBTC_SOURCE_DIR) + "/data/schema/robot.xml";
  SourceFile source(path, read_text(path));
  DiagnosticList diagnostics;
  auto schema = load_schema(source, diagnostics);
  if (!schema) throw std::runtime_error("default schema does not load:\n" + render_all(diagnostics, source));
  return *schema;
}

}  // namespace nlbtc::testing
