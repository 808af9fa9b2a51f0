# pipeline: observation and completion as every entry point runs them (bench complete, the
# experiments, the bindings): one registry of methods, one set of defaults, the verdict rules.
symgrasp_module(pipeline
  SOURCES names.cpp config.cpp observe.cpp complete.cpp verdict.cpp
  PUBLIC symgrasp::core symgrasp::io symgrasp::results symgrasp::perception symgrasp::symmetry
         symgrasp::superquadric symgrasp::extrusion symgrasp::surface symgrasp::grasp
  PRIVATE fmt::fmt)
