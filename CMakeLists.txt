# symgrasp: shape completion and grasp planning benchmark (ICRA 2015 reproduction).
cmake_minimum_required(VERSION 3.22)
project(symgrasp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every module is linked into shared objects too (the bench verbs library, the Python module).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SYMGRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SYMGRASP_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)

# Baseline instruction set for the whole project: PCL's headers switch on __AVX__ while Debian's
# library is built for SSE2, so -march=native crashes PCL (docs/BUILDING.md, pitfall 2).
add_compile_options(-march=x86-64-v2 -Wall -Wextra -Wpedantic)

# Reliability builds. SYMGRASP_SANITIZE: ASan + UBSan for the unit tests (build-san,
# scripts/test --sanitize). SYMGRASP_FUZZ: clang's libFuzzer targets of fuzz/ (build-fuzz,
# scripts/fuzz). Both need Eigen's own alignment off under ASan, and PCL then works (docs/BUILDING.md,
# pitfall 3); Debian's gcc drops --as-needed under -fsanitize (pitfall 5), so it is given again.
option(SYMGRASP_SANITIZE "ASan + UBSan build of the unit tests (scripts/test --sanitize)" OFF)
option(SYMGRASP_FUZZ "libFuzzer targets in fuzz/ (clang only; scripts/fuzz)" OFF)
if(SYMGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined -Wl,--as-needed)
endif()
if(SYMGRASP_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
find_program(LLD_PROGRAM ld.lld)
if(LLD_PROGRAM)
  add_link_options(-fuse-ld=lld)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SymgraspDependencies)
include(SymgraspBuildInfo)

# Module helper: one library target per folder under src/, public header <module>/<module>.hpp.
function(symgrasp_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(symgrasp_${name} STATIC ${M_SOURCES})
  add_library(symgrasp::${name} ALIAS symgrasp_${name})
  target_include_directories(symgrasp_${name} PUBLIC "${PROJECT_SOURCE_DIR}/src")
  target_link_libraries(symgrasp_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
endfunction()

foreach(module core io eval perception sim completion results arm grasp physics report pipeline app python)
  if(EXISTS "${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt")
    add_subdirectory(src/${module})
  endif()
endforeach()

if(SYMGRASP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SYMGRASP_BUILD_BENCHMARKS AND EXISTS "${PROJECT_SOURCE_DIR}/benchmarks/micro/CMakeLists.txt")
  add_subdirectory(benchmarks/micro)
endif()
if(SYMGRASP_FUZZ)
  add_subdirectory(fuzz)
endif()
