# The Python module's tests (pytest, Debian's python3-pytest on /usr/bin/python3) and the examples,
# each run with the built package on PYTHONPATH. Tests read meshes from $SYMGRASP_MESHES or
# ../shared/meshes and skip with a message where they are absent.
set(python_env "PYTHONPATH=${SYMGRASP_PYTHON_DIR}" "SYMGRASP_BENCH=$<TARGET_FILE:bench>"
               "SYMGRASP_MESHES=${SYMGRASP_SHARED_MESHES}" "SYMGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
               "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")

file(GLOB python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(test ${python_tests})
  get_filename_component(name ${test} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
endforeach()

# The examples run with a small argument set into a scratch folder, so that they cannot rot.
set(example_out "${CMAKE_BINARY_DIR}/python-examples")
add_test(NAME python.example_complete_ply
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/complete_ply.py --demo --out ${example_out}/complete_ply)
add_test(NAME python.example_noise_sweep
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/noise_sweep.py --quick --out ${example_out}/noise_sweep)
set_tests_properties(python.example_complete_ply python.example_noise_sweep PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
