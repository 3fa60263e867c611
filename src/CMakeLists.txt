# The one library of the suite: the paper, section by section (see src/README.md).
add_library(isph
  isph/particles.cpp
  isph/lattice.cpp
  isph/neighbour_search.cpp
  isph/sph_operators.cpp
  isph/boundaries.cpp
  isph/geometry.cpp
  isph/flow_diagnostics.cpp
  isph/free_surface.cpp
  isph/free_surface_pressure.cpp
  isph/density_error_source.cpp
  isph/pressure_laplacian.cpp
  isph/poisson_solver.cpp
  isph/ppe_source.cpp
  isph/error_index.cpp
  isph/step_workspace.cpp
  isph/projection_divergence_free.cpp
  isph/projection_density_invariant.cpp
  isph/simulation.cpp
)
target_include_directories(isph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isph PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE isph_flags)

add_executable(isph-demo cli/demo.cpp)
target_link_libraries(isph-demo PRIVATE isph isph_flags)

# Scene files (JSON) -> runs: the layer above the ISPH step.
add_library(isph_scene scene/scene.cpp scene/run_scene.cpp io/output.cpp)
target_include_directories(isph_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isph_scene PUBLIC isph nlohmann_json::nlohmann_json PRIVATE isph_flags)
set_source_files_properties(scene/run_scene.cpp PROPERTIES COMPILE_DEFINITIONS
  "ISPH_VERSION=\"${PROJECT_VERSION}\";ISPH_GIT_REVISION=\"${ISPH_GIT_REVISION}\"")

# The command line.
add_executable(isph_cli cli/isph.cpp)
set_target_properties(isph_cli PROPERTIES OUTPUT_NAME isph)
target_link_libraries(isph_cli PRIVATE isph_scene isph_flags)
