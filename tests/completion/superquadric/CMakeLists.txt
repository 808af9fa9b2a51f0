symgrasp_test(test_superquadric SOURCES test_superquadric.cpp
  LIBS symgrasp::superquadric symgrasp::eval)
