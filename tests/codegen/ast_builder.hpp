// Builds ASTs by hand, so back-end tests do not depend on the parser.
// Ranges are synthetic: each builder takes an optional line.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "nlbtc/ast.hpp"

namespace nlbtc::testing {

inline SourceRange at_line(int line, int column = 1) { return {{line, column}, {line, column + 1}}; }

inline ast::Value number(std::string spelling) {
  return {ast::Number{std::stod(spelling), spelling}, {}};
}
inline ast::Value text(std::string value) { return {ast::String{std::move(value)}, {}}; }
inline ast::Value placeholder(int index) { return {ast::Placeholder{index}, {}}; }

inline ast::Param param(std::string name, ast::Value value, int lambda_index = 0) {
  ast::Param p;
  p.name = std::move(name);
  p.lambda_index = lambda_index;
  p.value = std::move(value);
  return p;
}

inline ast::NodePtr make(ast::Node node) { return std::make_unique<ast::Node>(std::move(node)); }

inline ast::NodePtr action(std::string name, std::vector<ast::Param> params = {}) {
  return make({ast::Action{std::move(name), {}, std::move(params)}, {}});
}

template <class... Children>
std::vector<ast::NodePtr> list(Children&&... children) {
  std::vector<ast::NodePtr> out;
  (out.push_back(std::forward<Children>(children)), ...);
  return out;
}

template <class... Children>
ast::NodePtr seq(Children&&... children) {
  return make({ast::Sequence{list(std::forward<Children>(children)...)}, {}});
}
template <class... Children>
ast::NodePtr fallback(Children&&... children) {
  return make({ast::Fallback{list(std::forward<Children>(children)...)}, {}});
}
inline ast::NodePtr repeat(long long count, ast::NodePtr child) {
  return make({ast::Repeat{count, {}, std::move(child)}, {}});
}
inline ast::NodePtr retry(long long count, ast::NodePtr child) {
  return make({ast::Retry{count, {}, std::move(child)}, {}});
}
inline ast::NodePtr run(std::string name) { return make({ast::SubTreeCall{std::move(name), {}}, {}}); }

inline ast::Form main_form(ast::NodePtr body, int line = 1, int column = 1) {
  ast::Form form;
  form.body = std::move(body);
  form.range = at_line(line, column);
  return form;
}
inline ast::Form subtree(std::string name, ast::NodePtr body, int line = 1) {
  ast::Form form = main_form(std::move(body), line);
  form.subtree_name = std::move(name);
  return form;
}

template <class... Forms>
ast::Program program(Forms&&... forms) {
  ast::Program p;
  (p.forms.push_back(std::forward<Forms>(forms)), ...);
  return p;
}

}  // namespace nlbtc::testing
