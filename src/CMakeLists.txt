# The one library of the suite: the paper, section by section (paper/README.md lists it in reading order).
add_library(isph
  isph/sph/particles.cpp
  isph/sph/lattice.cpp
  isph/sph/neighbour_search.cpp
  isph/sph/sph_operators.cpp
  isph/boundaries/boundaries.cpp
  isph/boundaries/geometry.cpp
  isph/diagnostics/flow_diagnostics.cpp
  isph/boundaries/free_surface.cpp
  isph/boundaries/free_surface_pressure.cpp
  isph/projections/density_error_source.cpp
  isph/pressure/pressure_laplacian.cpp
  isph/pressure/ppe_multigrid.cpp
  isph/pressure/poisson_solver.cpp
  isph/pressure/ppe_source.cpp
  isph/diagnostics/error_index.cpp
  isph/projections/particle_shifting.cpp
  isph/projections/step_workspace.cpp
  isph/projections/projection_divergence_free.cpp
  isph/projections/projection_density_invariant.cpp
  isph/projections/scheme_weakly_compressible.cpp
  isph/simulation/simulation.cpp
  isph/diagnostics/failure_detectors.cpp
)
target_include_directories(isph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isph PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE isph_flags)

# Optional PPE backend: hypre's BoomerAMG (isph/pressure/ppe_solver_hypre.hpp), from
# Debian's libhypre-dev, which is built on OpenMPI. Off by default: the
# suite's own smoothed-aggregation multigrid (isph/pressure/ppe_multigrid.hpp) needs
# the same iterations and time on the suite's PPE at 2e3-1e5 unknowns
# (verification/benchmarks/ppe_solver_benchmark.cpp), uses OpenMP where
# hypre's Debian build is serial, and needs no MPI. Switch it on
# (apt-get install libhypre-dev; -DISPH_WITH_HYPRE=ON) to run that
# comparison. Not in the sanitizer build: OpenMPI's allocations at exit are
# reported by LeakSanitizer (see tests/lsan_openmpi.supp).
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY NAMES HYPRE)
set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only, not OpenMPI's deprecated C++ bindings
set(_hypre_default OFF)
option(ISPH_WITH_HYPRE "Build the hypre BoomerAMG backend of the PPE" ${_hypre_default})
if(ISPH_WITH_HYPRE)
  find_package(MPI COMPONENTS CXX)
  if(NOT (HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY AND MPI_CXX_FOUND))
    message(FATAL_ERROR "ISPH_WITH_HYPRE=ON but hypre or MPI was not found (apt-get install libhypre-dev)")
  endif()
  message(STATUS "hypre backend: on (${HYPRE_LIBRARY})")
  target_sources(isph PRIVATE isph/pressure/ppe_solver_hypre.cpp)
  target_include_directories(isph SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_link_libraries(isph PUBLIC ${HYPRE_LIBRARY} MPI::MPI_CXX)
  target_compile_definitions(isph PUBLIC ISPH_HAVE_HYPRE=1)
else()
  message(STATUS "hypre backend: off (-DISPH_WITH_HYPRE=ON to build it)")
endif()

add_executable(isph-demo cli/demo.cpp)
target_link_libraries(isph-demo PRIVATE isph isph_flags)

# Scene files (JSON) -> runs: the layer above the ISPH step.
add_library(isph_scene scene/scene.cpp scene/run_scene.cpp scene/checkpoint.cpp scene/sweep.cpp scene/plan.cpp scene/domain_reach.cpp io/output.cpp)
target_include_directories(isph_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isph_scene PUBLIC isph nlohmann_json::nlohmann_json PRIVATE isph_flags)
set_source_files_properties(scene/run_scene.cpp PROPERTIES COMPILE_DEFINITIONS
  "ISPH_VERSION=\"${PROJECT_VERSION}\"")
# The revision a run reports (run.json, every output file's provenance),
# read at each build: src/git_revision.cmake.
set(ISPH_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(isph_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${ISPH_GENERATED_DIR}/isph_git_revision.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_revision.cmake
  BYPRODUCTS ${ISPH_GENERATED_DIR}/isph_git_revision.hpp
  COMMENT "" VERBATIM)
add_dependencies(isph_scene isph_git_revision)
target_include_directories(isph_scene PRIVATE ${ISPH_GENERATED_DIR})

# The command line.
add_executable(isph_cli cli/isph.cpp)
set_target_properties(isph_cli PROPERTIES OUTPUT_NAME isph)
target_link_libraries(isph_cli PRIVATE isph_scene isph_flags)
# isph plan reads the chart the reproduction committed, by default from this tree.
target_compile_definitions(isph_cli PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
