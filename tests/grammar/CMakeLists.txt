nlbtc_add_test(grammar_test
  SOURCES lexer_test.cpp lf_tokens_test.cpp parser_test.cpp prefix_test.cpp seed_test.cpp malformed_test.cpp
  LIBS nlbtc_grammar)
