nlbtc_add_test(text_test SOURCES seed_coverage_test.cpp LIBS nlbtc_text)
