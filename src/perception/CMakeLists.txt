# perception: depth image -> table plane + one View per object (docs/CONVENTIONS.md §4). PCL is private and in
# one translation unit, pcl_backend.cpp; linked by component target, never ${PCL_LIBRARIES}
# (docs/BUILDING.md, pitfall 1: the project strips VTK from pcl_features/pcl_2d).
symgrasp_module(perception
  SOURCES perception.cpp normals.cpp organized.cpp pcl_backend.cpp
  PUBLIC symgrasp::core
  PRIVATE pcl_common pcl_kdtree pcl_search pcl_features pcl_filters pcl_sample_consensus
          pcl_segmentation)
