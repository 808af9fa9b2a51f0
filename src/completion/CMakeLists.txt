# Shape completion: each method a library of its own (PCL's module layout), header
# completion/<method>/<method>.hpp. symmetry: mirror-plane search (Bohg et al. 2011);
# superquadric: Ceres fit (Solina & Bajcsy 1990, Duncan et al. 2013); later extrusion and surface.
foreach(method symmetry superquadric extrusion surface)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${method}/CMakeLists.txt")
    add_subdirectory(${method})
  endif()
endforeach()
