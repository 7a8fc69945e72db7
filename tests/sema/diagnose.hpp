// Shared by the sema tests: every diagnostic of validating one LF text, rendered.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "nlbtc/parser.hpp"
#include "nlbtc/sema.hpp"

namespace nlbtc::testing {

inline std::string diagnose(const std::string& lf, const Schema& schema) {
  SourceFile source("case.lf", lf);
  DiagnosticList diagnostics;
  const ast::Program program = parse_lf(source, diagnostics);
  EXPECT_FALSE(diagnostics.has_errors()) << "must parse: " << render_all(diagnostics, source);
  validate(program, schema, diagnostics);
  return render_all(diagnostics, source);
}

}  // namespace nlbtc::testing
