# completion/symmetry: mirror-symmetry plane search (Bohg et al. 2011, as the paper's authors
# implemented it; the paper §III-A). OpenCV only for the mask's distance transform.
symgrasp_module(symmetry
  SOURCES symmetry.cpp
  PUBLIC symgrasp::core
  PRIVATE opencv_core opencv_imgproc)
