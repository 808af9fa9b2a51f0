# Finds every library of the stack once, with the target names of docs/BUILDING.md.
# Modules link only what they use; PCL and CGAL stay inside the few .cpp files that need them.
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED CONFIG)
find_package(pugixml REQUIRED CONFIG)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Ceres REQUIRED)
# MuJoCo 2.2.2 (libmujoco-dev): its CMake config needs OpenGL (libgl-dev) and names libqhull_r's
# include folder (libqhull-dev); docs/BUILDING.md, pitfall 16.
find_package(mujoco 2.2 REQUIRED CONFIG)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs plot)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)

find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features filters sample_consensus segmentation)
# docs/BUILDING.md, pitfall 1: pcl_2d and pcl_features carry VTK (and through it Qt, system GL, static FLANN) in their
# interface. Nothing here needs VTK, so strip those entries.
foreach(pcl_target pcl_2d pcl_features)
  if(TARGET ${pcl_target})
    get_target_property(pcl_iface ${pcl_target} INTERFACE_LINK_LIBRARIES)
    if(pcl_iface)
      list(FILTER pcl_iface EXCLUDE REGEX "^VTK::")
      set_target_properties(${pcl_target} PROPERTIES INTERFACE_LINK_LIBRARIES "${pcl_iface}")
    endif()
  endif()
endforeach()

if(SYMGRASP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(SYMGRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
