# completion/surface: meshes of completed shapes (paper §III-B). lathe_mesh and extrusion_mesh
# (shapes.cpp) use core only; poisson.cpp is the only CGAL translation unit (Poisson + surface
# mesher: ≈ 1 min and ≈ 1.7 GB of compiler memory). CGAL, its Eigen support and the
# -frounding-math it carries stay PRIVATE to this library.
symgrasp_module(surface
  SOURCES shapes.cpp poisson.cpp
  PUBLIC symgrasp::core
  PRIVATE CGAL::CGAL CGAL::Eigen3_support)
