nlbtc_add_test(gen_test SOURCES gen_test.cpp LIBS nlbtc_gen nlbtc_cli_gen nlbtc_text nlbtc_io)

# Every generated LF must parse and validate against the shipped schema; the
# grammar and sema stages land separately, so this suite follows them.
if(TARGET nlbtc_grammar AND TARGET nlbtc_sema AND TARGET nlbtc_schema)
  nlbtc_add_test(gen_validate_test SOURCES gen_validate_test.cpp
                 LIBS nlbtc_gen nlbtc_grammar nlbtc_sema nlbtc_schema nlbtc_io)
endif()
