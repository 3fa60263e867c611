# Unit tests (label `unit`): one file per source file, one property per TEST.
include(GoogleTest)
# The files sit in rooms named after those of src/isph/ (tests/README.md).
add_executable(isph_unit_tests
  sph/kernel_test.cpp
  sph/neighbour_search_test.cpp
  sph/particles_test.cpp
  sph/sph_operators_test.cpp
  sph/thread_choice_test.cpp
  sph/team_barrier_test.cpp
  sph/balanced_rows_test.cpp
  boundaries/boundaries_test.cpp
  boundaries/free_surface_test.cpp
  boundaries/free_surface_pressure_test.cpp
  diagnostics/error_index_test.cpp
  diagnostics/flow_diagnostics_test.cpp
  diagnostics/failure_detectors_test.cpp
  pressure/pressure_laplacian_test.cpp
  pressure/poisson_solver_test.cpp
  pressure/ppe_multigrid_test.cpp
  projections/density_error_source_test.cpp
  projections/projection_equivalence_test.cpp
  projections/scheme_weakly_compressible_test.cpp
  projections/step_workspace_test.cpp
  projections/particle_shifting_test.cpp
  simulation/simulation_test.cpp
  paper/paper_register_test.cpp
  paper/vof_reference_test.cpp
  test_states_test.cpp
)
target_include_directories(isph_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # test_states.hpp
target_link_libraries(isph_unit_tests PRIVATE isph isph_flags GTest::gtest_main)
if(ISPH_WITH_HYPRE)  # the BoomerAMG backend (src/CMakeLists.txt)
  target_sources(isph_unit_tests PRIVATE pressure/ppe_solver_hypre_test.cpp)
endif()
target_compile_definitions(isph_unit_tests PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# ctest -j2 runs two test processes on two cores: a short OpenMP spin, so
# that a thread waiting at a barrier does not starve the other process
# (src/cli/openmp_wait.hpp; the programs set it themselves).
# TIMEOUT: a barrier that loses a wake-up hangs rather than fails
# (tests/sph/team_barrier_test.cpp); the slowest test takes seconds.
gtest_discover_tests(isph_unit_tests TEST_PREFIX "unit." PROPERTIES LABELS unit TIMEOUT 600
                     ENVIRONMENT "GOMP_SPINCOUNT=10000" DISCOVERY_TIMEOUT 60)

# The scene reader (label unit: under a second).
add_executable(isph_scene_tests scene/scene_test.cpp scene/domain_reach_test.cpp io/output_test.cpp)
target_link_libraries(isph_scene_tests PRIVATE isph_scene isph_flags GTest::gtest_main)
target_compile_definitions(isph_scene_tests PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isph_scene_tests TEST_PREFIX "unit." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The sweep runner (label unit: a few seconds; runs two tiny points).
add_executable(isph_sweep_tests scene/sweep_test.cpp scene/plan_test.cpp)
target_link_libraries(isph_sweep_tests PRIVATE isph_scene isph_flags GTest::gtest_main)
target_compile_definitions(isph_sweep_tests PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isph_sweep_tests TEST_PREFIX "unit." PROPERTIES LABELS unit
                     ENVIRONMENT "GOMP_SPINCOUNT=10000;OMP_NUM_THREADS=1" DISCOVERY_TIMEOUT 60)

# A plan is kept: the command `isph plan` prints meets its accuracy target
# in a fresh run (tests/scene/plan_run_test.sh; a gate run of about 2 s).
add_test(NAME unit.plan_is_kept
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scene/plan_run_test.sh $<TARGET_FILE:isph_cli> $<TARGET_FILE:vof_case>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plan_run)
set_tests_properties(unit.plan_is_kept PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=1;GOMP_SPINCOUNT=10000")

# The command line, run as a user runs it (label unit: a few seconds).
add_executable(isph_cli_tests cli/cli_test.cpp)
target_link_libraries(isph_cli_tests PRIVATE isph_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(isph_cli_tests PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  ISPH_BINARY="$<TARGET_FILE:isph_cli>")
add_dependencies(isph_cli_tests isph_cli)
gtest_discover_tests(isph_cli_tests TEST_PREFIX "unit." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Checkpoints and resumed runs (src/scene/checkpoint.hpp): in one process
# (checkpoint_test) and through the binary (resume_test: reruns at 1 and 2
# threads, runs stopped by signals and resumed). Label unit: about 10 s.
add_executable(isph_resume_tests scene/checkpoint_test.cpp scene/resume_test.cpp)
target_link_libraries(isph_resume_tests PRIVATE isph_scene isph_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(isph_resume_tests PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     ISPH_BINARY="$<TARGET_FILE:isph_cli>")
add_dependencies(isph_resume_tests isph_cli)
gtest_discover_tests(isph_resume_tests TEST_PREFIX "unit." PROPERTIES LABELS unit
                     ENVIRONMENT "GOMP_SPINCOUNT=10000" DISCOVERY_TIMEOUT 60)

# The scene reader and --set parser under a seeded, structure-aware fuzzer
# (tests/scene/scene_fuzz_test.cpp) and the crashes it found
# (scene/scene_reader_regressions_test.cpp): label unit runs 3000 inputs (2 s; the
# sanitizer preset runs them too), label fuzz 20000 (13 s).
add_executable(isph_scene_fuzz_tests scene/scene_fuzz_test.cpp scene/scene_reader_regressions_test.cpp
                                     fuzz/scene_mutator.cpp fuzz/scene_reader_target.cpp)
target_include_directories(isph_scene_fuzz_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isph_scene_fuzz_tests PRIVATE isph_scene isph_flags GTest::gtest_main)
target_compile_definitions(isph_scene_fuzz_tests PRIVATE ISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(isph_scene_fuzz_tests TEST_PREFIX "unit." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
add_test(NAME fuzz.SceneFuzz.MutatedInputsAreReadOrRefused
         COMMAND isph_scene_fuzz_tests --gtest_filter=SceneFuzz.MutatedInputsAreReadOrRefused)
set_tests_properties(fuzz.SceneFuzz.MutatedInputsAreReadOrRefused PROPERTIES LABELS fuzz
                     ENVIRONMENT "ISPH_FUZZ_INPUTS=20000")

# The layers of the library's rooms and of the suite (src/isph/README.md):
# tests/check_layers.py fails naming each include that points to its own
# layer or above, a file loose in src/isph/ or missing from its room's
# README; the checker itself reports a planted fault of each kind. Label
# unit: under a second. Without python3 it is skipped (exit 77).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME unit.layers
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --root ${PROJECT_SOURCE_DIR})
  add_test(NAME unit.layers_checker COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --self-test)
  set_tests_properties(unit.layers_checker PROPERTIES LABELS unit)
else()
  add_test(NAME unit.layers COMMAND sh -c "echo 'SKIP: python3 was not found when this build was configured'; exit 77")
endif()
set_tests_properties(unit.layers PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# The mutation smoke suite (tests/mutation/README.md): on demand only, never
# part of ctest or of a preset; it builds a scratch copy of the tree (minutes).
add_custom_target(mutation-smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mutation/run_mutations.sh ${CMAKE_BINARY_DIR}/mutation-smoke
  USES_TERMINAL
  COMMENT "Mutation smoke suite: each deliberate bug of tests/mutation/mutations.txt against its test")
