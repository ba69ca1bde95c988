# A program outside the project that uses the installed package, as a user's would.
cmake_minimum_required(VERSION 3.22)
project(bridgepound_consumer LANGUAGES CXX)

find_package(bridgepound 0.1 REQUIRED)
message(STATUS "bridgepound_DIR=${bridgepound_DIR}")

# No C++ standard set here: bridgepound::bridgepound asks for C++20 itself.
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bridgepound::bridgepound)
