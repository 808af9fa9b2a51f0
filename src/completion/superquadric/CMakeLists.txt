# superquadric: shape, sampling, meshing (geometry.cpp) and the Ceres fit (fit.cpp, the only
# translation unit that sees Ceres; Ceres stays private).
symgrasp_module(superquadric
  SOURCES geometry.cpp fit.cpp
  PUBLIC symgrasp::core
  PRIVATE Ceres::ceres)
