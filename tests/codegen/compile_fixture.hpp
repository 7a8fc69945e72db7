// An LF text parsed, validated and resolved as every compile path does it;
// the test fails on any diagnostic. Shared by the golden and real-library tests.
#pragma once

#include <gtest/gtest.h>

#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"

namespace nlbtc::testing {

inline ast::Program compile_lf(const SourceFile& source, const Schema& schema) {
  DiagnosticList diagnostics;
  ast::Program program = parse_lf(source, diagnostics);
  validate_and_resolve(program, schema, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors()) << render_all(diagnostics, source);
  return program;
}

}  // namespace nlbtc::testing
