# The rule table starts from LF text, so it needs the parser.
nlbtc_add_test(sema_test SOURCES sema_test.cpp motion_test.cpp control_test.cpp LIBS nlbtc_grammar nlbtc_sema nlbtc_codegen)
target_include_directories(sema_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/codegen)
