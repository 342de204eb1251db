# An example program: one source file, linked against the library.
function(graindem_example name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE graindem::graindem)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

graindem_example(continue_dump continue_dump/continue_dump.cpp)
graindem_example(compare_dumps continue_dump/compare_dumps.cpp)
graindem_example(settle_channel settle_channel/settle_channel.cpp)
graindem_example(chain1d chain1d/chain1d.cpp)
target_compile_definitions(chain1d PRIVATE GRAINDEM_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

if(GRAINDEM_BUILD_TESTS)
  # The LIGGGHTS packing reference continued from its first frame: graindem's
  # frame at step 2000 must match LIGGGHTS' to 1e-9.
  set(_ref ${PROJECT_SOURCE_DIR}/tests/liggghts/reference)
  add_test(NAME example_continue_dump
           COMMAND continue_dump --dump ${_ref}/packing.dump --frame first --box 0 0.015 0 0.015 0 0.06
                   --wall zplane 0 --gravity 9.81 0 0 -1 --steps 2000 --dump-every 2000
                   --output ${CMAKE_CURRENT_BINARY_DIR}/packing_continued.dump)
  add_test(NAME example_continue_dump_matches_liggghts
           COMMAND compare_dumps ${CMAKE_CURRENT_BINARY_DIR}/packing_continued.dump ${_ref}/packing.dump
                   --tolerance 1e-9)
  set_tests_properties(example_continue_dump_matches_liggghts PROPERTIES DEPENDS example_continue_dump)
  set_tests_properties(example_continue_dump example_continue_dump_matches_liggghts PROPERTIES LABELS example)

  # The paper's full sweep at its own time steps (steel 1e-10 s): a few minutes.
  add_test(NAME example_chain1d_full_sweep COMMAND chain1d --out ${CMAKE_CURRENT_BINARY_DIR}/chain1d --no-plot)
  set_tests_properties(example_chain1d_full_sweep PROPERTIES LABELS "example;slow")
endif()
