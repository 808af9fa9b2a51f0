symgrasp_test(test_symmetry SOURCES test_symmetry.cpp
  LIBS symgrasp::symmetry symgrasp::sim symgrasp::perception symgrasp::io)
