# The Blender round trip (ctest label `blender`), run as
#   cmake -DSOMA=<soma> -DSCRIPT=<soma_blender.py> -DPIPELINE=<body_stack.yaml> -DWORK=<dir>
#         -DEXPECTED_GRIDS=mapt_r0.040,...,jmapt,smapt -P blender_round_trip.cmake
# 1. soma writes a MAPT stack of the built-in body, its mesh, salient points and graph;
# 2. headless Blender loads them all and lists the grids: every expected name, each a FLOAT grid
#    with one channel, nothing else; the points and graph edges as many as their PLY headers say;
# 3. Blender renders the JMAPT volume over the body (Cycles, CPU, transparent background) and
#    reads the PNG back: the body covers part of the frame, and part of what is covered is
#    saturated colour, which only the volume's colour map gives (the body and graph are gray).
cmake_minimum_required(VERSION 3.19) # string(JSON)

foreach(var SOMA SCRIPT PIPELINE WORK EXPECTED_GRIDS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "blender_round_trip.cmake: -D${var}=... is required")
  endif()
endforeach()

find_program(BLENDER blender)
if(NOT BLENDER)
  message(FATAL_ERROR "blender is not installed (not on PATH): this test needs the Debian package 'blender' "
                      "(apt-get install --no-install-recommends blender; scripts/setup.sh --tests installs it)")
endif()

function(run_checked what output_var)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (exit ${rc}):\n${ARGN}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(${output_var} "${out}" PARENT_SCOPE)
endfunction()

# The one line of stdout that is a JSON object with `key` (Blender prints its own lines too).
function(json_line output key var)
  string(REGEX MATCH "\n?({\"${key}\"[^\n]*)" _ "${output}")
  if(NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "no JSON line with \"${key}\" in Blender's output:\n${output}")
  endif()
  set(${var} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${PIPELINE} DESTINATION ${WORK}) # vdb.export writes beside the pipeline file
get_filename_component(pipeline_name ${PIPELINE} NAME)
string(TIMESTAMP t0 "%s")

# --- 1. soma --------------------------------------------------------------------------------
run_checked("soma run" _ ${SOMA} run ${WORK}/${pipeline_name} --cache ${WORK}/cache --results ${WORK}/results --quiet --jobs 2)
set(results ${WORK}/results/blender_body)
set(vdb ${WORK}/body_mapt.vdb)
foreach(f ${vdb} ${results}/scan.truth.ply ${results}/cass.points.ply ${results}/graph.graph.ply)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "soma run did not write ${f}")
  endif()
endforeach()
string(TIMESTAMP t1 "%s")

# --- 2. Blender lists the grids and loads everything -------------------------------------------
set(png ${WORK}/body_jmapt.png)
run_checked("blender (load, list, render)" out
  ${BLENDER} -b --factory-startup --python-exit-code 1 --python ${SCRIPT} --
  --mesh ${results}/scan.truth.ply --vdb ${vdb} --points ${results}/cass.points.ply --graph ${results}/graph.graph.ply
  --list --render ${png} --transparent --resolution 120x160 --samples 8)
json_line("${out}" file listing)
message(STATUS "Blender listed: ${listing}")

string(JSON n_grids LENGTH "${listing}" grids)
set(listed "")
math(EXPR last "${n_grids} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${listing}" grids ${i} name)
  string(JSON type GET "${listing}" grids ${i} type)
  string(JSON channels GET "${listing}" grids ${i} channels)
  if(NOT type STREQUAL "FLOAT" OR NOT channels EQUAL 1)
    message(FATAL_ERROR "grid '${name}' is listed as ${type} with ${channels} channels; expected FLOAT with 1")
  endif()
  list(APPEND listed ${name})
endforeach()
string(REPLACE "," ";" expected "${EXPECTED_GRIDS}")
list(SORT listed)
list(SORT expected)
if(NOT listed STREQUAL expected)
  message(FATAL_ERROR "Blender lists grids [${listed}]; expected [${expected}]")
endif()

foreach(kind_file "points;cass.points.ply;points;vertex" "graph;graph.graph.ply;edges;edge")
  list(GET kind_file 0 kind)
  list(GET kind_file 1 file)
  list(GET kind_file 2 field)
  list(GET kind_file 3 element)
  file(STRINGS ${results}/${file} header REGEX "^element ${element} [0-9]+$" LIMIT_COUNT 1)
  string(REGEX REPLACE "^element ${element} " "" in_file "${header}")
  string(JSON n_objects LENGTH "${listing}" objects)
  set(found "")
  math(EXPR last "${n_objects} - 1")
  foreach(i RANGE ${last})
    string(JSON k GET "${listing}" objects ${i} kind)
    if(k STREQUAL kind)
      string(JSON found GET "${listing}" objects ${i} ${field})
    endif()
  endforeach()
  if(NOT found STREQUAL in_file OR in_file EQUAL 0)
    message(FATAL_ERROR "Blender loaded '${found}' ${field} from ${file}; its header says ${in_file} (expected > 0)")
  endif()
endforeach()
string(TIMESTAMP t2 "%s")

# --- 3. the render is not blank ------------------------------------------------------------------
if(NOT EXISTS ${png})
  message(FATAL_ERROR "Blender wrote no ${png}")
endif()
run_checked("blender (image statistics)" out
  ${BLENDER} -b --factory-startup --python-exit-code 1 --python ${SCRIPT} -- --image-stats ${png})
json_line("${out}" image stats)
message(STATUS "render ${png}: ${stats}")
string(JSON width GET "${stats}" image width)
string(JSON height GET "${stats}" image height)
string(JSON covered GET "${stats}" image covered_fraction)
string(JSON saturated GET "${stats}" image saturated_fraction_of_covered)
if(NOT width EQUAL 120 OR NOT height EQUAL 160)
  message(FATAL_ERROR "the render is ${width}x${height}; expected 120x160")
endif()
# A standing body framed with a 10% margin covers part of the frame (measured: 0.16).
if(covered LESS 0.05 OR covered GREATER 0.6)
  message(FATAL_ERROR "the body covers ${covered} of the frame; expected 0.05 .. 0.6 (blank or all drawn?)")
endif()
# Saturated pixels come from the JMAPT colour map only (measured: 0.20 of the covered pixels;
# 0.002, the coloured points, when the same scene is rendered without the volume).
if(saturated LESS 0.05)
  message(FATAL_ERROR "only ${saturated} of the body's pixels show the JMAPT colour map; expected >= 0.05")
endif()
string(TIMESTAMP t3 "%s")
math(EXPR soma_s "${t1} - ${t0}")
math(EXPR list_s "${t2} - ${t1}")
math(EXPR stats_s "${t3} - ${t2}")
message(STATUS "times: soma ${soma_s} s, blender load+list+render ${list_s} s, image check ${stats_s} s")
