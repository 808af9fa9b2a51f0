# completion/surface: meshes of completed shapes (paper §III-B). lathe_mesh and extrusion_mesh
# (shapes.cpp) use core only; poisson.cpp is the only CGAL translation unit (Poisson + surface
# mesher: ≈ 1 min and ≈ 1.7 GB of compiler memory). CGAL, its Eigen support and the
# -frounding-math it carries stay PRIVATE to this library.
symgrasp_module(surface
  SOURCES shapes.cpp poisson.cpp
  PUBLIC symgrasp::core
  PRIVATE CGAL::CGAL CGAL::Eigen3_support)
# The sanitizer build (SYMGRASP_SANITIZE) leaves the CGAL Poisson unit out of instrumentation and
# its tests out of the build unless SYMGRASP_SANITIZE_POISSON is set: it is the slowest unit to
# compile, and UBSan reports a harmless null reference inside CGAL's Poisson header there
# (docs/BUILDING.md, pitfall 3; tests/sanitizers/ubsan.supp suppresses it when it is instrumented).
option(SYMGRASP_SANITIZE_POISSON "Instrument and test CGAL Poisson in the sanitizer build too" OFF)
if(SYMGRASP_SANITIZE AND NOT SYMGRASP_SANITIZE_POISSON)
  set_source_files_properties(poisson.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all")
endif()
