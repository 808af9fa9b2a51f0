# eval: distances to meshes (Embree point queries, mesh_distance.cpp) and point sets, surface
# sampling, surface metrics. CGAL (and the -frounding-math it carries) stays private and in one
# translation unit, nearest_distance.cpp.
symgrasp_module(eval
  SOURCES distance_stats.cpp mesh_triangles.cpp surface_sampling.cpp nearest_distance.cpp mesh_distance.cpp
          surface_metrics.cpp
  PUBLIC symgrasp::core
  PRIVATE CGAL::CGAL embree TBB::tbb)
