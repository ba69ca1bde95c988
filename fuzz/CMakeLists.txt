# libFuzzer targets for the input parsers (issue 8). Configure with clang++ and
#   -DBRIDGEPOUND_FUZZ=ON
# see fuzz/README.md for how to run them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BRIDGEPOUND_FUZZ=ON needs clang++ (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
endif()

# The library is instrumented for coverage and checked by ASan and UBSan (every UBSan report
# is fatal, so libFuzzer stops on it); everything that links it links the sanitizer runtimes.
set(BRIDGEPOUND_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
target_compile_options(bridgepound PRIVATE -fsanitize=fuzzer-no-link ${BRIDGEPOUND_FUZZ_SANITIZERS})
target_link_options(bridgepound INTERFACE ${BRIDGEPOUND_FUZZ_SANITIZERS})

foreach(target motion bridge study journal export stripes)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE bridgepound bridgepound_warnings)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer ${BRIDGEPOUND_FUZZ_SANITIZERS})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer ${BRIDGEPOUND_FUZZ_SANITIZERS})
endforeach()
# The study target reads the study file itself too, to check the values of each range.
target_link_libraries(fuzz_study PRIVATE tomlplusplus::tomlplusplus)
