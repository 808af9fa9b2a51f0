# Google Benchmark micro-benchmarks of core (Philox streams) and eval (distances, surface metrics).
# docs/BUILDING.md, pitfall 9: Debian's libbenchmark reports itself as a DEBUG build; compare figures between runs only.
add_executable(bench_core_eval bench_core_eval.cpp)
target_link_libraries(bench_core_eval PRIVATE benchmark::benchmark symgrasp::core symgrasp::eval)
set_target_properties(bench_core_eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Ray casting: the project's caster against a plain rtcIntersect16 loop, and a full simulated frame.
add_executable(bench_raycast bench_raycast.cpp)
target_link_libraries(bench_raycast PRIVATE benchmark::benchmark symgrasp::sim symgrasp::io embree TBB::tbb)
set_target_properties(bench_raycast PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Superquadric fit time against points, plain and mirrored.
add_executable(bench_superquadric bench_superquadric.cpp)
target_link_libraries(bench_superquadric PRIVATE benchmark::benchmark symgrasp::superquadric)
set_target_properties(bench_superquadric PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Rotational extrusion analysis time against points; grid energy against exact KDE.
add_executable(bench_extrusion bench_extrusion.cpp)
target_link_libraries(bench_extrusion PRIVATE benchmark::benchmark symgrasp::extrusion symgrasp::sim symgrasp::perception)
set_target_properties(bench_extrusion PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# LWA3 kinematics: one closed-form IK solve, the Jacobian and manipulability, feasible arm-angle intervals.
add_executable(bench_arm bench_arm.cpp)
target_link_libraries(bench_arm PRIVATE benchmark::benchmark symgrasp::arm)
set_target_properties(bench_arm PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Offscreen figures on OSMesa/llvmpipe: a 1024 x 768 figure (50k triangles, 5k points, boxes), read() + write_png.
add_executable(bench_report bench_report.cpp)
target_link_libraries(bench_report PRIVATE benchmark::benchmark symgrasp::report)
set_target_properties(bench_report PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Grasp planning: all grasps of a can (families, collisions, IK), the eq. 4 search, one execution.
add_executable(bench_grasp bench_grasp.cpp)
target_link_libraries(bench_grasp PRIVATE benchmark::benchmark symgrasp::grasp)
set_target_properties(bench_grasp PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# One physics trial (MuJoCo) of Table II's physics judge, on household objects.
add_executable(bench_physics bench_physics.cpp)
target_link_libraries(bench_physics PRIVATE benchmark::benchmark symgrasp::physics symgrasp::io)
target_compile_definitions(bench_physics PRIVATE SYMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_physics PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# The view -> completion chain on the five Table I stand-ins: simulate, perceive, complete by each method.
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE benchmark::benchmark symgrasp::pipeline symgrasp::sim symgrasp::perception symgrasp::io)
target_compile_definitions(bench_pipeline PRIVATE SYMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_pipeline PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
