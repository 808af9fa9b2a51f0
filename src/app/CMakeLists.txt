symgrasp_module(app
  SOURCES context.cpp objects.cpp runner.cpp registry.cpp commands.cpp sim_config.cpp
          experiment_dataset.cpp experiment_simulate.cpp experiment_table1.cpp experiment_accuracy.cpp experiment_table2.cpp experiment_captures.cpp
          complete.cpp grasp_command.cpp figures.cpp journal.cpp split_tables.cpp judges.cpp measures.cpp
  PUBLIC symgrasp::core symgrasp::io symgrasp::results symgrasp::report
  PRIVATE symgrasp::pipeline symgrasp::sim symgrasp::perception symgrasp::eval symgrasp::symmetry symgrasp::superquadric symgrasp::extrusion symgrasp::surface symgrasp::grasp symgrasp::physics TBB::tbb fmt::fmt spdlog::spdlog)

# The verbs as one shared library beside bench, loaded once a verb runs (bench_verbs.cpp); the
# static modules' symbols stay inside it (only symgrasp_bench_verb is exported).
add_library(symgrasp_bench_verbs SHARED bench_verbs.cpp)
target_link_libraries(symgrasp_bench_verbs PRIVATE symgrasp::app spdlog::spdlog)
target_link_options(symgrasp_bench_verbs PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(symgrasp_bench_verbs PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin"
                                                      CXX_VISIBILITY_PRESET hidden)

# bench itself links no pipeline library: CLI11 (headers), fmt, spdlog, the build info.
add_executable(bench main.cpp)
target_link_libraries(bench PRIVATE symgrasp::core CLI11::CLI11 fmt::fmt spdlog::spdlog ${CMAKE_DL_LIBS})
add_dependencies(bench symgrasp_bench_verbs)
set_target_properties(bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
if(TARGET symgrasp-import)
  add_dependencies(bench symgrasp-import)
endif()
