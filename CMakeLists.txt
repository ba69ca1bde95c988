cmake_minimum_required(VERSION 3.22)
project(bridgepound VERSION 0.1.0 LANGUAGES CXX)

# Sanitizer build of everything (the test suite under ASan and UBSan; see .ci/run). Before
# any target, so every target is compiled and linked with it.
option(BRIDGEPOUND_SANITIZE "Build with ASan and UBSan" OFF)
if(BRIDGEPOUND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BRIDGEPOUND_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BRIDGEPOUND_BUILD_BENCH "Build the Google Benchmark suite" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.71 REQUIRED)

add_library(bridgepound_warnings INTERFACE)
target_compile_options(bridgepound_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict falsely inside libstdc++ for "literal" + std::string at -O2
# (GCC bug 105651, fixed in GCC 13); the code is correct, so that one warning is off there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(bridgepound_warnings INTERFACE -Wno-restrict)
endif()

# The engine (src/integrate/, docs/theory.md): one object library, every file without fused
# multiply-add contraction, so its results are the same to the last bit with every compiler
# and on every machine (the kernels' AVX builds included).
add_library(bridgepound_integrate OBJECT
  src/integrate/simulate.cpp
  src/integrate/drive.cpp
  src/integrate/assembly.cpp
  src/integrate/general_step.cpp
  src/integrate/recurrence_build.cpp
  src/integrate/kernels.cpp
  src/integrate/shared_start.cpp
  src/integrate/elements/registry.cpp
  src/integrate/elements/ground_spring.cpp
  src/integrate/elements/ground_dashpot.cpp
  src/integrate/elements/gap_spring.cpp
  src/integrate/elements/impact_pair.cpp
  src/integrate/elements/spring_dashpot.cpp
  src/integrate/elements/cable.cpp
  src/integrate/elements/elastoplastic_spring.cpp
  src/integrate/elements/yielding_gap.cpp
  src/integrate/elements/hyperbolic_gap.cpp
)
# (-fno-semantic-interposition: the engine's functions are not replaced at run time, so the
# compiler may inline and specialise them within a file although they are not file-local.)
target_compile_options(bridgepound_integrate PRIVATE -ffp-contract=off -fno-semantic-interposition)
target_include_directories(bridgepound_integrate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bridgepound_integrate PRIVATE bridgepound_warnings Eigen3::Eigen fmt::fmt)
set_target_properties(bridgepound_integrate PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(bridgepound
  $<TARGET_OBJECTS:bridgepound_integrate>
  src/core/error.cpp
  src/core/input_file.cpp
  src/core/interrupt.cpp
  src/core/statistics.cpp
  src/units/units.cpp
  src/motion/ground_motion.cpp
  src/motion/readers.cpp
  src/motion/builtin.cpp
  src/motion/spectrum.cpp
  src/motion/suite.cpp
  src/fragility/fragility.cpp
  src/model/bridge_spec.cpp
  src/model/model.cpp
  src/model/element_model.cpp
  src/model/hyperbolic_fit.cpp
  src/model/frames_model.cpp
  src/io/bridge_file.cpp
  src/io/bridge_schema.cpp
  src/io/frames_schema.cpp
  src/io/bearing_schema.cpp
  src/io/overrides.cpp
  src/io/toml_reader.cpp
  src/io/outputs.cpp
  src/io/frames_outputs.cpp
  src/run/run.cpp
  src/run/agreement.cpp
  src/run/response.cpp
  src/run/frames_response.cpp
  src/calibrate/calibrate.cpp
  src/report/plot.cpp
  src/report/statistics_figure.cpp
  src/study/study.cpp
  src/study/study_file.cpp
  src/study/statistics.cpp
  src/study/sensitivity.cpp
  src/study/ida.cpp
  src/study/journal.cpp
  src/report/paper.cpp
  src/report/paper_study.cpp
  src/report/paper_beyond.cpp
  src/report/paper_inverse.cpp
  src/report/paper_suite.cpp
  src/export/opensees.cpp
  src/export/plan.cpp
  src/export/contact_laws.cpp
  src/export/frames_plan.cpp
  src/export/python_writer.cpp
  src/export/tcl_writer.cpp
  src/report/verify.cpp
  src/contact/contact.cpp
  src/contact/simulate_contact.cpp
  src/contact/analysis.cpp
  src/contact/compare.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/example_bridge.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/two_frame_bridge.cpp
  src/report/paper_frames.cpp
)
# The example bridge is compiled in, so `bridgepound paper` needs no file beside it.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/examples/two-span-overcrossing.toml BRIDGEPOUND_EXAMPLE_TOML)
configure_file(cmake/example_bridge.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/example_bridge.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS examples/two-span-overcrossing.toml)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/examples/two-frame-bridge.toml BRIDGEPOUND_TWO_FRAME_TOML)
configure_file(cmake/two_frame_bridge.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/two_frame_bridge.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS examples/two-frame-bridge.toml)
target_include_directories(bridgepound PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Real records are read beside the repository (../shared), never copied into it; a build of
# a copy elsewhere (tools/mutate) names the folder.
set(BRIDGEPOUND_MOTIONS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/ground-motions" CACHE PATH
    "The folder of real ground-motion records that `paper`, the tests and the benchmarks read")
target_compile_definitions(bridgepound PRIVATE BRIDGEPOUND_DEFAULT_MOTIONS="${BRIDGEPOUND_MOTIONS_DIR}")
target_link_libraries(bridgepound
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:bridgepound_warnings> tomlplusplus::tomlplusplus fmt::fmt Boost::headers)
# The synthetic record must be identical to the last bit with every compiler: no fused
# multiply-add contraction in the code that draws it.
set_source_files_properties(src/motion/builtin.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

add_executable(bridgepound_cli app/main.cpp app/export_command.cpp app/contacts_command.cpp app/sweep_command.cpp app/sensitivity_command.cpp app/ida_fragility_command.cpp
               app/spectrum_command.cpp app/fragility_command.cpp app/hysteresis_command.cpp
               app/signals.cpp app/run_summary.cpp)
set_target_properties(bridgepound_cli PROPERTIES OUTPUT_NAME bridgepound)
target_link_libraries(bridgepound_cli PRIVATE bridgepound bridgepound_warnings CLI11::CLI11 fmt::fmt)

# `mpirun -np N bridgepound sweep STUDY.toml` (docs/cluster.md): the command line is linked with
# MPI and gains app/mpi/ (coordinator, worker, transport, wire format); the library is the
# same. AUTO: when MPI is found (Debian: libopenmpi-dev openmpi-bin), ON: required, OFF: never.
# Started without mpirun, the MPI build is one process and never initialises MPI.
set(BRIDGEPOUND_MPI AUTO CACHE STRING "Sweeps over MPI ranks: AUTO (when MPI is found), ON (required) or OFF")
set_property(CACHE BRIDGEPOUND_MPI PROPERTY STRINGS AUTO ON OFF)
set(BRIDGEPOUND_HAVE_MPI OFF)
if(NOT BRIDGEPOUND_MPI STREQUAL "AUTO" AND NOT BRIDGEPOUND_MPI)
  message(STATUS "bridgepound: sweeps over MPI ranks off (BRIDGEPOUND_MPI=${BRIDGEPOUND_MPI})")
else()
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the deprecated C++ bindings
  if(BRIDGEPOUND_MPI STREQUAL "AUTO")
    find_package(MPI COMPONENTS CXX QUIET)
  else()
    find_package(MPI COMPONENTS CXX REQUIRED)
  endif()
  if(MPI_CXX_FOUND)
    set(BRIDGEPOUND_HAVE_MPI ON)
    message(STATUS "bridgepound: sweeps over MPI ranks (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE})")
    target_sources(bridgepound_cli PRIVATE app/mpi/coordinator.cpp app/mpi/worker.cpp app/mpi/transport.cpp
                                           app/mpi/failure.cpp app/mpi/fault_hook.cpp)
    target_compile_definitions(bridgepound_cli PRIVATE BRIDGEPOUND_WITH_MPI=1)
    target_link_libraries(bridgepound_cli PRIVATE MPI::MPI_CXX)
  else()
    message(STATUS "bridgepound: sweeps over MPI ranks skipped: MPI not found "
                   "(Debian: apt-get install libopenmpi-dev openmpi-bin)")
  endif()
endif()

if(BRIDGEPOUND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BRIDGEPOUND_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer targets for the input parsers (clang++ only; fuzz/README.md).
option(BRIDGEPOUND_FUZZ "Build the libFuzzer targets in fuzz/ (clang++)" OFF)
if(BRIDGEPOUND_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- Install rules and the CMake package ---------------------------------------------------
# `cmake --install build [--prefix P]` installs libbridgepound.a, the public headers, the
# command line and bridgepound-config.cmake, so that a consumer's find_package(bridgepound)
# and target_link_libraries(app bridgepound::bridgepound) work (tests/package/).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Position-independent objects, so the static library can go into a shared library or a
# Python module (python/).
set_target_properties(bridgepound PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Consumers of the installed package compile the headers as C++20 too.
target_compile_features(bridgepound PUBLIC cxx_std_20)
set(BRIDGEPOUND_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/bridgepound"
    CACHE STRING "Where bridgepound-config.cmake is installed (relative to the prefix)")
install(TARGETS bridgepound EXPORT bridgepound-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS bridgepound_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/bridgepound DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT bridgepound-targets NAMESPACE bridgepound:: FILE bridgepound-targets.cmake
        DESTINATION ${BRIDGEPOUND_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/bridgepound-config.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/bridgepound-config.cmake
                              INSTALL_DESTINATION ${BRIDGEPOUND_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bridgepound-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bridgepound-config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bridgepound-config-version.cmake
        DESTINATION ${BRIDGEPOUND_INSTALL_CMAKEDIR})

# ---- Python module (python/) ----------------------------------------------------------------
# `import bridgepound` from build/python. Built when pybind11 and the Python headers are found
# (Debian: pybind11-dev python3-dev python3-numpy), for Debian's /usr/bin/python3 unless
# Python3_EXECUTABLE says otherwise; skipped with a message otherwise.
option(BRIDGEPOUND_PYTHON "Build the Python module (pybind11) when pybind11 is found" ON)
if(BRIDGEPOUND_PYTHON AND (BRIDGEPOUND_SANITIZE OR BRIDGEPOUND_FUZZ))
  message(STATUS "bridgepound: Python module skipped in the sanitizer and fuzzing builds "
                 "(a module built with ASan cannot be loaded by a plain python3)")
elseif(BRIDGEPOUND_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "bridgepound: Python module for ${Python3_EXECUTABLE} (pybind11 ${pybind11_VERSION})")
    add_subdirectory(python)
  else()
    message(STATUS "bridgepound: Python module skipped: pybind11 or the Python headers not found "
                   "(Debian: apt-get install pybind11-dev python3-dev python3-numpy)")
  endif()
endif()
