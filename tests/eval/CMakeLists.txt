nlbtc_add_test(eval_test SOURCES eval_test.cpp
  LIBS nlbtc_eval nlbtc_grammar nlbtc_sema nlbtc_schema nlbtc_codegen nlbtc_io)
nlbtc_add_test(score_cli_test SOURCES score_cli_test.cpp LIBS nlbtc_io)
add_dependencies(score_cli_test nlbtc)
