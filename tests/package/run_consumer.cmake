# cmake -P script behind the ctest test cmake_package_consumer (see CMakeLists.txt here):
# installs the built project into WORK_DIR/prefix, checks what was installed, then
# configures, builds and runs consumer/ against that prefix and compares the peak it prints
# with the command line's summary.json for the same bridge and model.
cmake_minimum_required(VERSION 3.22)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

message(STATUS "installing ${BUILD_DIR} into ${prefix}")
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f ${LIBDIR}/libbridgepound.a
          ${INCLUDEDIR}/bridgepound/io/bridge_file.hpp
          ${INCLUDEDIR}/bridgepound/run/run.hpp
          ${LIBDIR}/cmake/bridgepound/bridgepound-config.cmake
          ${LIBDIR}/cmake/bridgepound/bridgepound-config-version.cmake
          ${LIBDIR}/cmake/bridgepound/bridgepound-targets.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
file(READ ${prefix}/${LIBDIR}/cmake/bridgepound/bridgepound-targets.cmake targets)
string(FIND "${targets}" "${BUILD_DIR}" in_build_tree)
if(targets MATCHES "bridgepound_warnings" OR NOT in_build_tree EQUAL -1)
  message(FATAL_ERROR "the exported targets refer to the build tree or to bridgepound_warnings:\n${targets}")
endif()

message(STATUS "configuring and building the consumer")
set(flags)
if(CXX_FLAGS)
  list(APPEND flags "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}")
endif()
run("configuring the consumer"
    ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${flags})
if(NOT out MATCHES "bridgepound_DIR=([^\n]*)")
  message(FATAL_ERROR "the consumer did not say where it found bridgepound:\n${out}")
endif()
if(NOT CMAKE_MATCH_1 STREQUAL "${prefix}/${LIBDIR}/cmake/bridgepound")
  message(FATAL_ERROR "the consumer found bridgepound in ${CMAKE_MATCH_1}, not in ${prefix}")
endif()
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)

run("running the consumer" ${WORK_DIR}/build/consumer ${EXAMPLE})
message(STATUS "consumer: ${out}")
if(NOT out MATCHES "model 1 peak deck displacement: ([^ ]+) m")
  message(FATAL_ERROR "unexpected output of the consumer:\n${out}")
endif()
set(peak ${CMAKE_MATCH_1})

run("the command line" ${CLI} run ${EXAMPLE} --model 1 --no-history --out ${WORK_DIR}/cli)
file(READ ${WORK_DIR}/cli/summary.json summary)
if(NOT summary MATCHES "\"peak_abs_displacement_m\": ([^,\n]+)")
  message(FATAL_ERROR "no peak_abs_displacement_m in ${WORK_DIR}/cli/summary.json")
endif()
if(NOT peak STREQUAL CMAKE_MATCH_1)
  message(FATAL_ERROR "the consumer's peak ${peak} differs from the command line's ${CMAKE_MATCH_1}")
endif()
message(STATUS "the installed package works: peak ${peak} m, as the command line's")
