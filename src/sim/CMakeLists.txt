symgrasp_module(sim
  SOURCES scene.cpp raycaster.cpp sensor.cpp cut.cpp
  PUBLIC symgrasp::core
  PRIVATE symgrasp::eval embree TBB::tbb)
