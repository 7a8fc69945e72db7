# The control-word layer of the front end (src/frontend/control_words.*, issue 11 item 5):
# its skeletons need no model; the end-to-end cases run the shipped model.
nlbtc_add_test(control_words_test SOURCES control_words_test.cpp LIBS nlbtc_frontend nlbtc_text)
target_include_directories(control_words_test PRIVATE ${PROJECT_SOURCE_DIR}/src/frontend)
nlbtc_add_test(control_end_to_end_test SOURCES control_end_to_end_test.cpp
  LIBS nlbtc_compiler nlbtc_io)
