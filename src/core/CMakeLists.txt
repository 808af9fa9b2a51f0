symgrasp_module(core
  SOURCES rng.cpp mesh_measures.cpp shapes.cpp conventions.cpp files.cpp ${SYMGRASP_BUILD_INFO_CPP}
  PUBLIC Eigen3::Eigen)
add_dependencies(symgrasp_core symgrasp_build_info)
