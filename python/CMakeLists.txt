# The Python module `bridgepound` (pybind11). Added by the top-level CMakeLists.txt when
# BRIDGEPOUND_PYTHON is on and pybind11 and the Python headers were found.

# No link-time optimisation (pybind11's default in Release): the engine is in the static
# library, compiled without it, and LTO only slows the link.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(bridgepound_python MODULE bridgepound_py.cpp)
set_target_properties(bridgepound_python PROPERTIES OUTPUT_NAME bridgepound)
target_link_libraries(bridgepound_python PRIVATE bridgepound $<BUILD_INTERFACE:bridgepound_warnings>
                      nlohmann_json::nlohmann_json)
target_compile_definitions(bridgepound_python PRIVATE BRIDGEPOUND_VERSION="${PROJECT_VERSION}")

# Installed beside Debian's own site packages under the prefix (/usr/local/lib/python3.X/
# dist-packages is on Debian's sys.path).
set(BRIDGEPOUND_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS bridgepound_python LIBRARY DESTINATION ${BRIDGEPOUND_PYTHON_INSTALL_DIR} COMPONENT python)

if(BRIDGEPOUND_BUILD_TESTS)
  # The module's results against the command line's, its errors and its arrays.
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m unittest -v test_module
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES
    TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:bridgepound_python>;BRIDGEPOUND_CLI=$<TARGET_FILE:bridgepound_cli>;BRIDGEPOUND_EXAMPLE=${PROJECT_SOURCE_DIR}/examples/two-span-overcrossing.toml;PYTHONDONTWRITEBYTECODE=1")
  # The example study runs (the table only: matplotlib is not needed).
  add_test(NAME python_study_example
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python_study.py --no-plot --points 4
                   --out ${CMAKE_CURRENT_BINARY_DIR}/study-example)
  set_tests_properties(python_study_example PROPERTIES
    TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:bridgepound_python>;PYTHONDONTWRITEBYTECODE=1")
endif()
