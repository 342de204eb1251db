# Fuzzing of the file readers.
#
# Always: each fuzz target is built with an ordinary main that replays the
# committed corpus (tests/fuzz/corpus/<target>/), and that replay is a test
# of the default suite.
# With -DGRAINDEM_BUILD_FUZZERS=ON and Clang: the libFuzzer executables
# fuzz_<target> (with AddressSanitizer and UndefinedBehaviorSanitizer), run
# by scripts/fuzz.sh.
set(_fuzz_targets checkpoint dump data_file config model_words sensor_record)

foreach(t ${_fuzz_targets})
  add_executable(replay_${t} replay_main.cpp fuzz_${t}.cpp)
  target_link_libraries(replay_${t} PRIVATE graindem::graindem)
  target_compile_options(replay_${t} PRIVATE -Wall -Wextra -Wpedantic)
  add_test(NAME fuzz_corpus_${t} COMMAND replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz_corpus_${t} PROPERTIES LABELS unit)
endforeach()

add_executable(make_fuzz_seeds make_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE graindem::graindem)

option(GRAINDEM_BUILD_FUZZERS "Build the libFuzzer targets (needs Clang)" OFF)
if(GRAINDEM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRAINDEM_BUILD_FUZZERS needs Clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  foreach(t ${_fuzz_targets})
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE graindem::graindem)
    target_compile_options(fuzz_${t} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
