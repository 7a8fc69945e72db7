nlbtc_add_test(schema_test SOURCES schema_test.cpp LIBS nlbtc_schema)
target_include_directories(schema_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/codegen)
