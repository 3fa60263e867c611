# isph-gate: a literate ISPH reproduction and verification suite for
# Ghadampour, Hashemi, Talebbeydokhti & Nikseresht, "Comparison of two
# projection methods in SPH for modeling flow under a gate".
cmake_minimum_required(VERSION 3.25)
project(isph_gate VERSION 0.1.0 DESCRIPTION "ISPH under a gate: reproduction suite" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# CI sets CI=true: warnings are errors there, and only there, so that a user
# with a newer compiler is not stopped by a new warning.
if(DEFINED ENV{CI})
  set(_werror_default ON)
else()
  set(_werror_default OFF)
endif()
option(ISPH_WERROR "Treat compiler warnings as errors" ${_werror_default})
option(ISPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISPH_BENCHMARKS "Build the Google Benchmark targets" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Warning and sanitizer flags, applied to every target of the project.
add_library(isph_flags INTERFACE)
target_compile_options(isph_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                            -Wno-sign-conversion)
# No errno from the math functions: nothing reads it, and without it each
# sqrt of the pair loops is one instruction, not one and a test for a
# negative argument with a call to set errno. The same values (IEEE sqrt
# either way): the state checksums of the dam break and the gate are those
# of the build without it (commit message).
target_compile_options(isph_flags INTERFACE -fno-math-errno)
if(ISPH_WERROR)
  target_compile_options(isph_flags INTERFACE -Werror)
endif()
if(ISPH_SANITIZE)
  target_compile_options(isph_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
  target_link_options(isph_flags INTERFACE -fsanitize=address,undefined)
  # GCC 12 reports false "may be used uninitialized" inside libstdc++'s
  # <regex> and <functional> when the sanitizers instrument them.
  target_compile_options(isph_flags INTERFACE -Wno-maybe-uninitialized)
endif()

enable_testing()

add_subdirectory(src)
add_subdirectory(tests)
add_subdirectory(verification)
add_subdirectory(reproduce)
add_subdirectory(paper)

# `demo`: the main job until the reproduction exists (README, command 1).
add_custom_target(demo
  COMMAND isph-demo
  DEPENDS isph-demo
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  COMMENT "Demonstration run of the SPH core"
  USES_TERMINAL)
