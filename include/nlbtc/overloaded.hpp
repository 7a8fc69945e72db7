// One lambda per alternative for std::visit over the AST's variants:
//   std::visit(overloaded{[](const ast::Sequence& s) {...}, ...}, node.data)
// A node kind without a lambda is then a compile error where it is not handled,
// not a throw at run time (so no catch-all `auto` lambda in AST walks).
#pragma once

namespace nlbtc {

template <typename... Lambdas>
struct overloaded : Lambdas... {
  using Lambdas::operator()...;
};
template <typename... Lambdas>
overloaded(Lambdas...) -> overloaded<Lambdas...>;

}  // namespace nlbtc
