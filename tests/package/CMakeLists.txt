# The installed CMake package: `cmake --install` into a fresh prefix, then a consumer outside
# the project (consumer/) finds it with find_package(bridgepound), builds and runs.
include(GNUInstallDirs)  # the same directories the install rules use
set(BRIDGEPOUND_CONSUMER_FLAGS "")
if(BRIDGEPOUND_SANITIZE)
  set(BRIDGEPOUND_CONSUMER_FLAGS "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
add_test(NAME cmake_package_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DINCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DCXX_FLAGS=${BRIDGEPOUND_CONSUMER_FLAGS}
                 -DCLI=$<TARGET_FILE:bridgepound_cli>
                 -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/two-span-overcrossing.toml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(cmake_package_consumer PROPERTIES TIMEOUT 180)
