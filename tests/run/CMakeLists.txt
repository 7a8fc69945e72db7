# Tests in the real BehaviorTree.CPP 4.10: only where find_package found it.
nlbtc_add_test(run_test SOURCES run_test.cpp
               LIBS nlbtc_run nlbtc_grammar nlbtc_sema nlbtc_codegen nlbtc_btcpp_rules)
target_include_directories(run_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/codegen)
nlbtc_add_test(run_cli_test SOURCES run_cli_test.cpp LIBS nlbtc_io)
add_dependencies(run_cli_test nlbtc)
