find_package(GTest REQUIRED)
file(GLOB BRIDGEPOUND_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The sweep over MPI ranks is tested where the command line was built with MPI: the MpiSweep
# tests exist only there (they run mpirun, BRIDGEPOUND_MPIEXEC).
list(FILTER BRIDGEPOUND_TEST_SOURCES EXCLUDE REGEX "/test_mpi_sweep\\.cpp$")
if(BRIDGEPOUND_HAVE_MPI)
  list(APPEND BRIDGEPOUND_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_sweep.cpp)
endif()
# (The sweep's wire format is tested without MPI: its failure codec is compiled in.)
add_executable(bridgepound_tests ${BRIDGEPOUND_TEST_SOURCES} ${CMAKE_SOURCE_DIR}/app/mpi/failure.cpp)
target_link_libraries(bridgepound_tests PRIVATE bridgepound bridgepound_warnings GTest::gtest_main
                      nlohmann_json::nlohmann_json fmt::fmt)
# Real records live beside the repository (../shared); tests that need them skip, saying so,
# where that folder is absent.
target_compile_definitions(bridgepound_tests PRIVATE
  BRIDGEPOUND_SHARED_MOTIONS="${BRIDGEPOUND_MOTIONS_DIR}"
  BRIDGEPOUND_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  BRIDGEPOUND_CLI="$<TARGET_FILE:bridgepound_cli>")
add_dependencies(bridgepound_tests bridgepound_cli)
if(BRIDGEPOUND_HAVE_MPI)
  target_compile_definitions(bridgepound_tests PRIVATE BRIDGEPOUND_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  # The sweep on a real single-node Slurm cluster the test starts itself (docs/cluster.md);
  # alone, as it kills and times jobs; skipped (77), saying why, where it cannot run.
  add_test(NAME slurm_cluster COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/cluster.sh
           $<TARGET_FILE:bridgepound_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(slurm_cluster PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
endif()
include(GoogleTest)
gtest_discover_tests(bridgepound_tests DISCOVERY_TIMEOUT 60)

# The installed CMake package, used by a consumer outside the project (package/).
add_subdirectory(package)

# The no-allocation check replaces the global operator new: its own executable, and not
# under the sanitizers, which replace it themselves.
if(NOT BRIDGEPOUND_SANITIZE)
  add_executable(bridgepound_alloc_tests alloc/test_no_allocation.cpp)
  target_link_libraries(bridgepound_alloc_tests PRIVATE bridgepound bridgepound_warnings GTest::gtest_main)
  target_compile_definitions(bridgepound_alloc_tests PRIVATE
    BRIDGEPOUND_SHARED_MOTIONS="${BRIDGEPOUND_MOTIONS_DIR}")
  gtest_discover_tests(bridgepound_alloc_tests DISCOVERY_TIMEOUT 60)
endif()

# The mutation harness's list (tools/mutate) is kept current: each pattern must still occur
# exactly once in its file, so a move of the code shows here, not at the next mutation run.
add_test(NAME mutation_list_current COMMAND ${CMAKE_SOURCE_DIR}/tools/mutate/run --check)
