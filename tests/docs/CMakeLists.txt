# docs: every document a file cites is in the repository, and docs/PAPER.md names only files,
# symbols, tests and configs that exist (check_docs.py; python3, standard library only).
add_test(NAME docs.references COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.references PROPERTIES TIMEOUT 60)
# No function in src/ over 80 lines (Universal Ctags, installed by scripts/setup).
add_test(NAME house.function_length COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length.py ${PROJECT_SOURCE_DIR})
