# python: the `symgrasp` Python 3 package (docs/PYTHON.md), built with Debian's pybind11-dev for
# Debian's own interpreter /usr/bin/python3 (not the first python3 on PATH, which may be another).
# The extension _symgrasp and the pure-Python files go to ${CMAKE_BINARY_DIR}/python/symgrasp/;
# scripts/python runs /usr/bin/python3 with that folder on PYTHONPATH. Left out of the sanitizer and
# fuzzing builds, and when pybind11 or Python's headers are missing (with a message).
option(SYMGRASP_PYTHON "Build the symgrasp Python module (src/python; needs pybind11-dev, python3-dev)" ON)
if(NOT SYMGRASP_PYTHON OR SYMGRASP_SANITIZE OR SYMGRASP_FUZZ)
  return()
endif()

set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the symgrasp module (Debian's)")
find_package(Python3 COMPONENTS Interpreter Development)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "symgrasp Python module: not built (needs ${Python3_EXECUTABLE} with its headers and pybind11-dev: "
                 "scripts/setup installs them)")
  return()
endif()

set(SYMGRASP_PYTHON_DIR "${CMAKE_BINARY_DIR}/python" CACHE INTERNAL "Folder holding the built symgrasp package")
pybind11_add_module(symgrasp_python MODULE NO_EXTRAS module.cpp bind_geometry.cpp bind_pipeline.cpp bind_grasp.cpp)
target_link_libraries(symgrasp_python PRIVATE symgrasp::app symgrasp::pipeline symgrasp::sim symgrasp::perception
                      symgrasp::eval symgrasp::grasp symgrasp::physics symgrasp::report spdlog::spdlog fmt::fmt)
# The static modules' symbols stay inside the extension (as in the bench verbs library).
target_link_options(symgrasp_python PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(symgrasp_python PROPERTIES OUTPUT_NAME _symgrasp
                                                 LIBRARY_OUTPUT_DIRECTORY "${SYMGRASP_PYTHON_DIR}/symgrasp")
if(TARGET symgrasp-import)
  add_dependencies(symgrasp_python symgrasp-import)
endif()

# The pure-Python part, copied beside the extension at build time.
set(symgrasp_python_sources symgrasp/__init__.py symgrasp/results.py)
set(copied)
foreach(f ${symgrasp_python_sources})
  add_custom_command(OUTPUT "${SYMGRASP_PYTHON_DIR}/${f}"
                     COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/${f}" "${SYMGRASP_PYTHON_DIR}/${f}"
                     DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${f}" COMMENT "python: ${f}")
  list(APPEND copied "${SYMGRASP_PYTHON_DIR}/${f}")
endforeach()
add_custom_target(symgrasp_python_files ALL DEPENDS ${copied})
add_dependencies(symgrasp_python symgrasp_python_files)
