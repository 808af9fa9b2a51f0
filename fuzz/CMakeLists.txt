# libFuzzer targets (clang-14, -DSYMGRASP_FUZZ=ON; scripts/fuzz builds them in build-fuzz and runs
# one). The libraries they reach (core, io) are compiled with -fsanitize=fuzzer-no-link,address,
# undefined by the top-level CMakeLists.txt; the targets link libFuzzer's main. Seed corpora:
# fuzz/corpus/<target>/ (the first byte of a mesh or cloud seed picks the format).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SYMGRASP_FUZZ needs clang (CXX=clang++-14): libFuzzer is part of clang")
endif()
foreach(target config mesh cloud scene)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE symgrasp::io)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
endforeach()
target_link_libraries(fuzz_mesh PRIVATE assimp::assimp)
