symgrasp_module(app
  SOURCES context.cpp objects.cpp runner.cpp registry.cpp commands.cpp sim_config.cpp
          experiment_dataset.cpp experiment_simulate.cpp experiment_table1.cpp experiment_accuracy.cpp experiment_table2.cpp experiment_captures.cpp
          complete.cpp grasp_command.cpp figures.cpp journal.cpp split_tables.cpp judges.cpp
  PUBLIC symgrasp::core symgrasp::io symgrasp::results symgrasp::report
  PRIVATE symgrasp::pipeline symgrasp::sim symgrasp::perception symgrasp::eval symgrasp::symmetry symgrasp::superquadric symgrasp::extrusion symgrasp::surface symgrasp::grasp symgrasp::physics TBB::tbb fmt::fmt spdlog::spdlog)

add_executable(bench main.cpp)
target_link_libraries(bench PRIVATE symgrasp::app CLI11::CLI11 fmt::fmt spdlog::spdlog)
set_target_properties(bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
if(TARGET symgrasp-import)
  add_dependencies(bench symgrasp-import)
endif()
