nlbtc_add_test(gen_test SOURCES gen_test.cpp LIBS nlbtc_gen nlbtc_cli nlbtc_text nlbtc_io)

# Every generated LF must parse and validate against the shipped schema.
nlbtc_add_test(gen_validate_test SOURCES gen_validate_test.cpp
               LIBS nlbtc_gen nlbtc_grammar nlbtc_sema nlbtc_schema nlbtc_io)
