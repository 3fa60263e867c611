# ctest (label unit): vof_case writes the physical geometry where the
# scene's dimensions put it, independent of dx, and the lattice geometry
# where the ISPH lattice of dx does (errata E-18). No OpenFOAM needed: only
# the case files are written and read. Gate of §6.1 at dx = 3.5 mm: the
# physical upstream face at 0.15 m, the downstream face at 0.164 m, water
# to 0.15 m; the lattice's upstream face at 44 spacings, 0.154 m, and
# its water to the ISPH surface, 0.1522 m (E-18).
foreach(geometry physical lattice)
  set(dir "${WORK}/case_${geometry}")
  file(REMOVE_RECURSE "${dir}")
  execute_process(COMMAND "${VOF_CASE}" write "${ROOT}/reproduce/scenes/gate.json" "${dir}" --cell 0.0025
                          --geometry ${geometry} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "vof_case write --geometry ${geometry} failed: ${out} ${err}")
  endif()
  file(READ "${dir}/system/setFieldsDict" fields)
  file(READ "${dir}/isph_plate_x" plate)
  string(STRIP "${plate}" plate)
  if(geometry STREQUAL physical)
    set(want_box "(0.15 0.15 1)")
    set(want_plate "0.15 0.164")
  else()
    set(want_box "(0.154 0.15225 1)")
    set(want_plate "0.154 0.168")
  endif()
  string(FIND "${fields}" "${want_box}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${geometry}: the water box is not ${want_box}:\n${fields}")
  endif()
  if(NOT plate STREQUAL want_plate)
    message(FATAL_ERROR "${geometry}: the plate is at ${plate}, not ${want_plate}")
  endif()
endforeach()
execute_process(COMMAND "${VOF_CASE}" write "${ROOT}/reproduce/scenes/gate.json" "${WORK}/bad" --cell 0.0025
                        --geometry curved RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--geometry: lattice or physical")
  message(FATAL_ERROR "an unknown --geometry was not refused by name: ${err}")
endif()
# The lattice geometry is that of wall-line faces; half-spacing faces
# (walls.face, errata E-25) are refused there by name, the physical
# geometry being where they lie.
execute_process(COMMAND "${VOF_CASE}" write "${ROOT}/reproduce/scenes/gate.json" "${WORK}/half" --cell 0.0025
                        --geometry lattice --set walls.face=half_spacing --set numerics.dx=0.0025
                        --set gate.thickness=0.015 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "walls.face = half_spacing: --geometry lattice")
  message(FATAL_ERROR "the lattice geometry with half-spacing faces was not refused by name: ${err}")
endif()
# A bed shortened for an ISPH run's reach (domain.lay = reach) is not the
# VOF's: a gate to 0.04 s would lay its bed to x = 0.259 m, the VOF meshes
# the scene's to 0.464 m.
set(dir "${WORK}/case_short")
file(REMOVE_RECURSE "${dir}")
execute_process(COMMAND "${VOF_CASE}" write "${ROOT}/reproduce/scenes/gate.json" "${dir}" --cell 0.0025
                        --geometry physical --set numerics.end_time=0.04 --set numerics.output_times=[0,0.04]
                        RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vof_case write of the short gate failed: ${out} ${err}")
endif()
file(READ "${dir}/system/blockMeshDict" mesh)
if(NOT mesh MATCHES "0\\.464")
  message(FATAL_ERROR "the short gate's VOF mesh does not reach the scene's bed end 0.464 m:\n${mesh}")
endif()
message(STATUS "vof_case: physical and lattice geometries where they belong")
