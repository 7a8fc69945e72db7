nlbtc_add_test(text_test SOURCES canonical_test.cpp extraction_test.cpp robustness_test.cpp seed_coverage_test.cpp LIBS nlbtc_text)
