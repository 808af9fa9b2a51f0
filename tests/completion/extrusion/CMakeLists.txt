symgrasp_test(test_extrusion SOURCES test_rotational.cpp test_hill_climbing.cpp test_linear.cpp
  LIBS symgrasp::extrusion symgrasp::sim symgrasp::perception symgrasp::io symgrasp::eval)
