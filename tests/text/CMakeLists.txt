nlbtc_add_test(text_test SOURCES extraction_test.cpp robustness_test.cpp seed_coverage_test.cpp LIBS nlbtc_text)
