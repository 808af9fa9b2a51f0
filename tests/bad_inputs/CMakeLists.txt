# The bad-input corpus (MANIFEST.yaml) through the bench CLI and the io API; raw assimp in child
# processes for the isolation checks.
symgrasp_test(test_bad_inputs SOURCES test_bad_inputs.cpp LIBS symgrasp::io symgrasp::results assimp::assimp)
target_compile_definitions(test_bad_inputs PRIVATE SYMGRASP_BENCH_EXE="$<TARGET_FILE:bench>")
add_dependencies(test_bad_inputs bench)
if(TARGET symgrasp-import)
  add_dependencies(test_bad_inputs symgrasp-import)
endif()
