symgrasp_module(sim
  SOURCES scene.cpp raycaster.cpp sensor.cpp
  PUBLIC symgrasp::core
  PRIVATE embree TBB::tbb)
