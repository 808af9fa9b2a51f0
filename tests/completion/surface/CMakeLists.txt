symgrasp_test(test_surface SOURCES test_surface.cpp
  LIBS symgrasp::surface symgrasp::eval)
