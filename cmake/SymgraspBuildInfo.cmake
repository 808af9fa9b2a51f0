# Library versions as found at configure time, and the git revision refreshed at every build,
# for results.json ("which code and which libraries made these numbers").
set(SYMGRASP_LIBRARY_VERSIONS
  "Eigen=${Eigen3_VERSION};PCL=${PCL_VERSION};CGAL=${CGAL_VERSION};assimp=${assimp_VERSION};\
Embree=${embree_VERSION};Ceres=${Ceres_VERSION};OpenCV=${OpenCV_VERSION};OSMesa-API=${OSMESA_VERSION};\
yaml-cpp=${yaml-cpp_VERSION};CLI11=${CLI11_VERSION};fmt=${fmt_VERSION};spdlog=${spdlog_VERSION};TBB=${TBB_VERSION}")
string(REPLACE ";" "|" SYMGRASP_LIBRARY_VERSIONS "${SYMGRASP_LIBRARY_VERSIONS}")
set(SYMGRASP_BUILD_INFO_CPP "${CMAKE_BINARY_DIR}/generated/build_info.cpp")
add_custom_target(symgrasp_build_info
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${SYMGRASP_BUILD_INFO_CPP}
          -DVERSION=${PROJECT_VERSION} "-DLIBRARIES=${SYMGRASP_LIBRARY_VERSIONS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${SYMGRASP_BUILD_INFO_CPP}
  COMMENT "Recording git revision and library versions"
  VERBATIM)
