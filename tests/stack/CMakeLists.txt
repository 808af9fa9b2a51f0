# Canary for the library stack (../../docs/BUILDING.md): one small test file per library,
# each asserting known answers, each library's headers in its own translation unit (PCL's slow
# headers stay in pcl_test.cpp, ≈ 11.6 s to compile). The link lines follow docs/BUILDING.md:
# PCL by component target (pitfall 1), OpenCV by module (pitfall 10), OSMesa alone, never
# OpenGL::GL, GLEW or VTK (docs/BUILDING.md, pitfall 4). TBB and CGAL are exercised by the project's own modules.
symgrasp_test(test_stack
  SOURCES embree_test.cpp pcl_test.cpp ceres_test.cpp opencv_test.cpp osmesa_test.cpp
  LIBS symgrasp::core
       embree
       pcl_common pcl_sample_consensus pcl_segmentation pcl_features pcl_search pcl_kdtree
       pcl_filters
       Ceres::ceres
       opencv_core opencv_imgproc opencv_imgcodecs
       PkgConfig::OSMESA)
