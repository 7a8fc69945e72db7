#include "token_tables.hpp"

#include <array>
#include <string_view>

namespace nlbtc::lf {
namespace {

using Symbol = Parser::symbol_kind_type;
constexpr int kTokenKinds = Parser::YYNTOKENS;

struct Tables {
  std::array<Symbol, kTerminalCount> symbol_by_terminal{};
  std::array<Terminal, kTokenKinds> terminal_by_symbol{};
  std::array<int, kTokenKinds> token_by_symbol{};
};

// The terminals that are token classes, not spellings.
constexpr std::pair<Terminal, Symbol> kClasses[] = {
    {Terminal::Identifier, Symbol::S_IDENTIFIER},   {Terminal::LambdaVar, Symbol::S_LAMBDA_VAR},
    {Terminal::Placeholder, Symbol::S_PLACEHOLDER}, {Terminal::Integer, Symbol::S_INTEGER},
    {Terminal::Decimal, Symbol::S_DECIMAL},         {Terminal::String, Symbol::S_STRING},
    {Terminal::EndOfInput, Symbol::S_YYEOF},        {Terminal::LParen, Symbol::S_LPAREN},
    {Terminal::RParen, Symbol::S_RPAREN},
};

}  // namespace

class TokenTablesBuilder {
 public:
  static Tables build() {
    Tables tables;
    tables.symbol_by_terminal.fill(Symbol::S_YYerror);
    tables.terminal_by_symbol.fill(Terminal::Invalid);
    tables.token_by_symbol.fill(-1);
    for (const auto& [terminal, kind] : kClasses) {
      tables.symbol_by_terminal[static_cast<std::size_t>(terminal)] = kind;
      tables.terminal_by_symbol[static_cast<std::size_t>(kind)] = terminal;
    }
    // Keyword tokens: the symbol whose name (the %token alias) is the spelling.
    for (int k = 0; k < kTokenKinds; ++k) {
      const auto kind = static_cast<Symbol>(k);
      if (tables.terminal_by_symbol[static_cast<std::size_t>(k)] != Terminal::Invalid) continue;
      if (const auto terminal = keyword(Parser::symbol_name(kind))) {
        tables.symbol_by_terminal[static_cast<std::size_t>(*terminal)] = kind;
        tables.terminal_by_symbol[static_cast<std::size_t>(k)] = *terminal;
      }
    }
    // Bison numbers tokens 0 and from 256; yytranslate_ maps them to symbols.
    tables.token_by_symbol[static_cast<std::size_t>(Parser::yytranslate_(0))] = 0;
    for (int token = 256; token < 256 + kTokenKinds; ++token) {
      const Symbol kind = Parser::yytranslate_(token);
      if (kind != Symbol::S_YYUNDEF || token == Parser::token::TOK_YYUNDEF) {
        tables.token_by_symbol[static_cast<std::size_t>(kind)] = token;
      }
    }
    return tables;
  }
};

namespace {
const Tables& tables() {
  static const Tables built = TokenTablesBuilder::build();
  return built;
}
}  // namespace

TokenTables::Kind TokenTables::symbol_of(Terminal terminal) {
  const auto t = static_cast<std::size_t>(terminal);
  return t < kTerminalCount ? tables().symbol_by_terminal[t] : Symbol::S_YYerror;
}

Terminal TokenTables::terminal_of(Symbol kind) {
  const auto k = static_cast<std::size_t>(kind);
  return k < tables().terminal_by_symbol.size() ? tables().terminal_by_symbol[k] : Terminal::Invalid;
}

Parser::symbol_type TokenTables::make(Terminal terminal, const SourceRange& range) {
  const int token = tables().token_by_symbol[static_cast<std::size_t>(symbol_of(terminal))];
  return Parser::symbol_type(token, range);
}

}  // namespace nlbtc::lf
