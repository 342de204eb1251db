# The example programs are portable by default (results equal on every x86-64
# machine); long campaigns build them for the machine they run on.
option(GRAINDEM_EXAMPLES_NATIVE "build the example programs with -march=native (faster, round-off differs)" OFF)
if(GRAINDEM_EXAMPLES_NATIVE)
  set(_graindem_example_target graindem::native)
else()
  set(_graindem_example_target graindem::graindem)
endif()

# An example program: one source file, linked against the library.
function(graindem_example name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${_graindem_example_target})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

# The programs' command line (examples/common/command_line.hpp) is CLI11's;
# --version gives the commit they were built from, written at every build
# into one small source file (only it recompiles when the commit changes).
find_package(CLI11 CONFIG REQUIRED)
set(_build_info ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(graindem_build_info_source
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${_build_info}
                          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
                  BYPRODUCTS ${_build_info}
                  COMMENT "the commit for --version"
                  VERBATIM)
add_library(graindem_build_info STATIC ${_build_info})
add_dependencies(graindem_build_info graindem_build_info_source)
function(graindem_program_cli name)
  target_link_libraries(${name} PRIVATE CLI11::CLI11 graindem_build_info)
endfunction()

graindem_example(continue_dump continue_dump/continue_dump.cpp)
graindem_example(compare_dumps continue_dump/compare_dumps.cpp)
graindem_example(settle_channel settle_channel/settle_channel.cpp)
graindem_example(chain1d chain1d/chain1d.cpp)
graindem_example(prepare channel/prepare.cpp)
graindem_example(shock channel/shock.cpp)
graindem_example(sweep channel/sweep.cpp)
graindem_example(analyze channel/analyze.cpp)
graindem_example(minimal channel/minimal.cpp)
# Extending graindem (docs/extending.md): a new normal law, a new external
# force, a cohesion law acting beyond contact, each against its closed form.
graindem_example(extend_linear_spring extend/linear_spring.cpp)
graindem_example(extend_drag extend/drag.cpp)
graindem_example(extend_capillary_bridge extend/capillary_bridge.cpp)
foreach(_t compare_dumps continue_dump settle_channel chain1d prepare shock sweep analyze)
  graindem_program_cli(${_t})
endforeach()
# The plot scripts and the paper's tables the programs read, in the layout
# they look for beside their own folder (examples/common/gnuplot.hpp):
# build/share/graindem/ in the build tree, PREFIX/share/graindem/ installed.
set(GRAINDEM_PLOT_SCRIPTS channel/plot_packing.gp channel/plot_shock.gp channel/plot_sweep.gp)
file(GLOB GRAINDEM_PAPER_TABLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/paper/*.csv)
foreach(_f ${GRAINDEM_PLOT_SCRIPTS})
  get_filename_component(_name ${_f} NAME)
  configure_file(${_f} ${PROJECT_BINARY_DIR}/share/graindem/plots/${_name} COPYONLY)
endforeach()
foreach(_f ${GRAINDEM_PAPER_TABLES})
  get_filename_component(_name ${_f} NAME)
  configure_file(${_f} ${PROJECT_BINARY_DIR}/share/graindem/paper/${_name} COPYONLY)
endforeach()
install(TARGETS prepare shock sweep analyze chain1d continue_dump compare_dumps settle_channel
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs)
install(FILES ${GRAINDEM_PLOT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/graindem/plots COMPONENT programs)
install(FILES ${GRAINDEM_PAPER_TABLES} DESTINATION ${CMAKE_INSTALL_DATADIR}/graindem/paper COMPONENT programs)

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
  # LIGGGHTS' `model hooke` (tests/liggghts/in.hooke) continued option by
  # option: every dumped step equal to LIGGGHTS' to the bit (docs/model.md)
  add_test(NAME example_continue_dump_hooke
           COMMAND continue_dump --dump ${_ref}/hooke.dump --frame first --box -0.02 0.02 -0.02 0.02 -0.01 0.03
                   --model hooke --characteristicVelocity 0.5 --coefficientFriction 0.6
                   --coefficientRollingFriction 0.3 --coefficientRollingViscousDamping 0.5 --wall zplane 0
                   --gravity 9.81 0 0 -1 --steps 50000 --dump-every 250
                   --output ${CMAKE_CURRENT_BINARY_DIR}/hooke_continued.dump)
  add_test(NAME example_continue_dump_hooke_matches_liggghts
           COMMAND compare_dumps ${CMAKE_CURRENT_BINARY_DIR}/hooke_continued.dump ${_ref}/hooke.dump
                   --tolerance 0)
  set_tests_properties(example_continue_dump_hooke_matches_liggghts PROPERTIES
                       DEPENDS example_continue_dump_hooke LABELS example)
  set_tests_properties(example_continue_dump_hooke PROPERTIES LABELS example)
  # LAMMPS' granular models taken as its scripts write them
  # (tests/lammps/in.hertz_material_mindlin, in.wall_jkr_rescale): every
  # dumped step equal to the bit to Debian's lmp
  set(_lref ${PROJECT_SOURCE_DIR}/tests/lammps/reference)
  add_test(NAME example_continue_dump_lammps
           COMMAND continue_dump --dump ${_lref}/hertz_material_mindlin.dump.gz --frame first --dt 1e-4 --skin 0.2
                   --steps 3000 --dump-every 10
                   --pair-granular "hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 rolling sds 500 200 0.3 twisting marshall"
                   --output ${CMAKE_CURRENT_BINARY_DIR}/lammps_continued.dump)
  add_test(NAME example_continue_dump_lammps_matches_lammps
           COMMAND compare_dumps ${CMAKE_CURRENT_BINARY_DIR}/lammps_continued.dump ${_lref}/hertz_material_mindlin.dump.gz
                   --tolerance 0)
  add_test(NAME example_continue_dump_lammps_wall
           COMMAND continue_dump --dump ${_lref}/wall_jkr_rescale.dump.gz --frame first --dt 1e-4 --skin 0.2
                   --steps 6000 --dump-every 20 --gravity 1 0 0 -1
                   --pair-granular "hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5"
                   --wall-granular "jkr 1e5 0.3 0.3 10 tangential mindlin_rescale NULL 1.0 0.5 rolling sds 500 200 0.3 twisting sds 10 5 0.2 zplane -5.0 NULL"
                   --output ${CMAKE_CURRENT_BINARY_DIR}/lammps_wall_continued.dump)
  add_test(NAME example_continue_dump_lammps_wall_matches_lammps
           COMMAND compare_dumps ${CMAKE_CURRENT_BINARY_DIR}/lammps_wall_continued.dump ${_lref}/wall_jkr_rescale.dump.gz
                   --tolerance 0)
  add_test(NAME example_continue_dump_lammps_refuses_unknown_words
           COMMAND continue_dump --dump ${_lref}/hertz_material_mindlin.dump.gz --steps 10
                   --pair-granular "hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 rolling epsd 1 2 3")
  set_tests_properties(example_continue_dump_lammps_refuses_unknown_words PROPERTIES LABELS example
                       PASS_REGULAR_EXPRESSION "unknown rolling model 'epsd' \\(none or sds\\)")
  set_tests_properties(example_continue_dump_lammps_matches_lammps PROPERTIES
                       DEPENDS example_continue_dump_lammps LABELS example)
  set_tests_properties(example_continue_dump_lammps_wall_matches_lammps PROPERTIES
                       DEPENDS example_continue_dump_lammps_wall LABELS example)
  set_tests_properties(example_continue_dump_lammps example_continue_dump_lammps_wall PROPERTIES LABELS example)
  add_test(NAME example_continue_dump_hooke_needs_velocity
           COMMAND continue_dump --dump ${_ref}/hooke.dump --model hooke --steps 10)
  set_tests_properties(example_continue_dump_hooke_needs_velocity PROPERTIES LABELS example
                       PASS_REGULAR_EXPRESSION "--model hooke needs --characteristicVelocity")
  # LIGGGHTS' `fix nve/sphere` on a subgroup (tests/liggghts/in.unintegrated):
  # spheres 1 and 4 left unintegrated match LIGGGHTS at every dumped step;
  # frozen instead (fix freeze) they must not
  set(_held_region -0.003 0.001 -0.001 0.001 -0.001 0.001)
  set(_held_common --dump ${_ref}/unintegrated.dump --frame first --gravity 9.81 0 0 -1 --steps 60000
                   --dump-every 250)
  add_test(NAME example_continue_dump_unintegrated
           COMMAND continue_dump ${_held_common} --unintegrated ${_held_region}
                   --output ${CMAKE_CURRENT_BINARY_DIR}/unintegrated_continued.dump)
  set_tests_properties(example_continue_dump_unintegrated PROPERTIES LABELS example
                       PASS_REGULAR_EXPRESSION "0 frozen, 2 left unintegrated")
  add_test(NAME example_continue_dump_unintegrated_matches_liggghts
           COMMAND compare_dumps ${CMAKE_CURRENT_BINARY_DIR}/unintegrated_continued.dump ${_ref}/unintegrated.dump
                   --tolerance 1e-9)
  add_test(NAME example_continue_dump_frozen_is_not_unintegrated
           COMMAND continue_dump ${_held_common} --freeze ${_held_region}
                   --output ${CMAKE_CURRENT_BINARY_DIR}/unintegrated_frozen.dump)
  # exit status 1 (beyond the tolerance) passes; 0 (alike) or 2 (unreadable) fails
  add_test(NAME example_continue_dump_frozen_differs_from_liggghts
           COMMAND bash -c "\"$0\" \"$@\"; test $? -eq 1" $<TARGET_FILE:compare_dumps>
                   ${CMAKE_CURRENT_BINARY_DIR}/unintegrated_frozen.dump ${_ref}/unintegrated.dump --tolerance 1e-3)
  set_tests_properties(example_continue_dump_unintegrated_matches_liggghts PROPERTIES
                       DEPENDS example_continue_dump_unintegrated LABELS example)
  set_tests_properties(example_continue_dump_frozen_is_not_unintegrated PROPERTIES LABELS example)
  set_tests_properties(example_continue_dump_frozen_differs_from_liggghts PROPERTIES
                       DEPENDS example_continue_dump_frozen_is_not_unintegrated LABELS example)
  # two spheres inserted 98 % of a diameter into one another: refused, the pair
  # and its overlap named; allowed, run with the overlap reported
  set(_pair ${PROJECT_SOURCE_DIR}/tests/programs/overlapping_pair.dump)
  add_test(NAME example_continue_dump_start_overlap_refused
           COMMAND continue_dump --dump ${_pair} --steps 1 --output ${CMAKE_CURRENT_BINARY_DIR}/overlap_refused.dump)
  set_tests_properties(example_continue_dump_start_overlap_refused PROPERTIES LABELS example PASS_REGULAR_EXPRESSION
    "start state: particles 1 and 2 overlap by 0.00245 m, 196 % of the smaller radius, beyond the 10 % allowed")
  add_test(NAME example_continue_dump_start_overlap_allowed
           COMMAND continue_dump --dump ${_pair} --steps 1 --allow-start-overlap
                   --output ${CMAKE_CURRENT_BINARY_DIR}/overlap_allowed.dump)
  set_tests_properties(example_continue_dump_start_overlap_allowed PROPERTIES LABELS example PASS_REGULAR_EXPRESSION
    "start state: largest overlap 0.00245 m \\(196 % of the smaller radius\\), particles 1 and 2; 1 pairs overlap \\(beyond")

  # The shared command line (examples/common/command_line.hpp), program by
  # program: --help, --version, an unknown option, a bad value, and for the
  # quick ones the --write-config / --config round trip and an override.
  set(_cli bash ${PROJECT_SOURCE_DIR}/tests/programs/cli_checks.sh)
  set(_cli_dir ${CMAKE_CURRENT_BINARY_DIR}/cli)
  add_test(NAME cli_compare_dumps
           COMMAND ${_cli} $<TARGET_FILE:compare_dumps> ${_cli_dir}/compare_dumps --tolerance nan --tolerance 0.5
                   ${_ref}/packing.dump ${_ref}/packing.dump --tolerance 1e-9)
  add_test(NAME cli_continue_dump
           COMMAND ${_cli} $<TARGET_FILE:continue_dump> ${_cli_dir}/continue_dump --dt 1e-6x --steps 3
                   --dump ${_ref}/packing.dump --frame first --box 0 0.015 0 0.015 0 0.06 --wall zplane 0
                   --gravity 9.81 0 0 -1 --steps 2 --output out.dump)
  add_test(NAME cli_settle_channel
           COMMAND ${_cli} $<TARGET_FILE:settle_channel> ${_cli_dir}/settle_channel --seed -3 --length 0.02
                   out --time 0.002 --length 0.01 --height 0.005)
  add_test(NAME cli_chain1d COMMAND ${_cli} $<TARGET_FILE:chain1d> ${_cli_dir}/chain1d --vmin nan --out run2
                   --material soft --vmin 1 --vmax 10 --per-decade 1 --no-straight --no-plot --out run)
  set_tests_properties(cli_compare_dumps cli_continue_dump cli_settle_channel cli_chain1d PROPERTIES LABELS "example;cli")
  # a typo in an option is refused, never ignored (it once passed any comparison)
  add_test(NAME cli_compare_dumps_refuses_a_typo
           COMMAND compare_dumps ${_ref}/packing.dump ${_ref}/bounce_fixed.dump --tol 1e-9)
  set_tests_properties(cli_compare_dumps_refuses_a_typo PROPERTIES LABELS "example;cli"
    PASS_REGULAR_EXPRESSION "compare_dumps: The following arguments were not expected: 1e-9 --tol")

  # The whole preparation chain on a tiny bed with a coarse time step (a
  # smoke test of the program: pour, stop and resume, trim, tap, settle, files).
  set(_smoke ${CMAKE_CURRENT_BINARY_DIR}/prepare_smoke)
  set(_smoke_args --length 0.06 --height 0.015 --dt 4e-6 --settle-limit 0.05 --no-plot)
  add_test(NAME example_prepare_stop COMMAND prepare --out ${_smoke} ${_smoke_args} --stop-after 1)
  add_test(NAME example_prepare_resume COMMAND prepare --out ${_smoke} ${_smoke_args} --resume ${_smoke}/partial.gdck)
  add_test(NAME example_prepare_tap COMMAND prepare --out ${_smoke}_tapped ${_smoke_args} --from ${_smoke}/poured.gdck
                   --tap 0.05)
  # a shallower bed cut from the settled one (--from BED --trim --height H)
  add_test(NAME example_prepare_trim COMMAND prepare --out ${_smoke}_trimmed ${_smoke_args} --from ${_smoke}/bed.gdck
                   --trim --height 0.01)
  set_tests_properties(example_prepare_trim PROPERTIES DEPENDS example_prepare_resume
    PASS_REGULAR_EXPRESSION "trim to 0.01 m: [1-9][0-9]* particles removed, [1-9][0-9]* remain")
  set_tests_properties(example_prepare_resume PROPERTIES DEPENDS example_prepare_stop)
  set_tests_properties(example_prepare_tap PROPERTIES DEPENDS example_prepare_resume)
  set_tests_properties(example_prepare_stop example_prepare_resume example_prepare_tap example_prepare_trim
                       PROPERTIES LABELS example)

  # Shock, sweep and the minimal composition on those tiny beds: a checkpoint
  # and a dump (re-settled: no contact history), full dumps and VTK, tracers.
  add_test(NAME example_shock_checkpoint
           COMMAND shock --bed ${_smoke}/bed.gdck --dt 4e-6 --speed 1 --duration 0.01 --dump-at 0,0.002,0.004 --vtk
                   --tracers 1,2,3 --out ${CMAKE_CURRENT_BINARY_DIR}/shock_smoke --no-plot)
  add_test(NAME example_shock_dump
           COMMAND shock --bed ${_smoke}/bed.dump --dt 4e-6 --wave S --speed 1 --duration 0.005 --resettle 0.002
                   --out ${CMAKE_CURRENT_BINARY_DIR}/shock_smoke_dump --no-plot)
  add_test(NAME example_sweep
           COMMAND sweep --beds ${_smoke}/bed.gdck,${_smoke}_tapped/bed.gdck --speeds 0.5,2 --dt 4e-6 --duration 0.005
                   --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_smoke --no-plot)
  # Long runs in pieces: shock and sweep stopped at a tiny wall-time budget and
  # resumed until done equal the unbroken runs bit for bit.
  add_test(NAME example_shock_sweep_resume
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/channel/test_resume.sh $<TARGET_FILE:shock> $<TARGET_FILE:sweep>
                   ${_smoke}/bed.gdck ${CMAKE_CURRENT_BINARY_DIR}/resume_smoke)
  set_tests_properties(example_shock_sweep_resume PROPERTIES DEPENDS example_prepare_resume LABELS example)
  # Stopped by a signal or killed at random moments, resumed: equal to the
  # unbroken runs bit for bit (four runs of each program here; twenty with
  # the label faults, docs/reliability.md).
  add_test(NAME example_kill_resume
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/kill_resume.sh $<TARGET_FILE:prepare> $<TARGET_FILE:shock>
                   ${_smoke}/bed.gdck ${CMAKE_CURRENT_BINARY_DIR}/kill_resume 4 1)
  set_tests_properties(example_kill_resume PROPERTIES DEPENDS example_prepare_resume LABELS example
                       PASS_REGULAR_EXPRESSION "kill and resume: all 4 shock and 4 prepare runs equal")
  # A full disk under the sensor record and under a checkpoint, a read-only
  # output folder (size-limited tmpfs mounts; skipped, with the reason, where
  # the test cannot mount them).
  add_test(NAME example_full_disk
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/full_disk.sh $<TARGET_FILE:prepare> $<TARGET_FILE:shock>
                   ${_smoke}/bed.gdck ${CMAKE_CURRENT_BINARY_DIR}/full_disk)
  set_tests_properties(example_full_disk PROPERTIES DEPENDS example_prepare_resume LABELS example SKIP_RETURN_CODE 77)
  add_test(NAME example_kill_resume_twenty
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/kill_resume.sh $<TARGET_FILE:prepare> $<TARGET_FILE:shock>
                   ${_smoke}/bed.gdck ${CMAKE_CURRENT_BINARY_DIR}/kill_resume_twenty 20 7)
  set_tests_properties(example_kill_resume_twenty PROPERTIES DEPENDS example_prepare_resume LABELS "slow;faults"
                       PASS_REGULAR_EXPRESSION "kill and resume: all 20 shock and 20 prepare runs equal")
  # The authors' piston: ploughs removed past the far wall, counted, and resumable.
  add_test(NAME example_shock_ploughs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/channel/test_ploughs.sh $<TARGET_FILE:shock> ${_smoke}/bed.gdck
                   ${CMAKE_CURRENT_BINARY_DIR}/ploughs_smoke)
  set_tests_properties(example_shock_ploughs PROPERTIES DEPENDS example_prepare_resume LABELS example)
  add_test(NAME example_shock_zero_velocities
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/channel/test_zero_velocities.sh $<TARGET_FILE:shock>
                   ${_smoke}/bed.gdck ${CMAKE_CURRENT_BINARY_DIR}/zero_velocities_smoke)
  set_tests_properties(example_shock_zero_velocities PROPERTIES DEPENDS example_prepare_resume LABELS example)
  add_test(NAME example_shock_torsion_torque
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/channel/test_torsion.sh $<TARGET_FILE:shock>
                   ${_smoke}/bed.gdck ${CMAKE_CURRENT_BINARY_DIR}/torsion_smoke)
  set_tests_properties(example_shock_torsion_torque PROPERTIES DEPENDS example_prepare_resume LABELS example)
  # The material and the world as options: the shipped configs (examples/configs),
  # a bed under Earth gravity with another E shocked and analysed, the
  # time-step guard on the material given (tests/programs/world_checks.sh).
  add_test(NAME example_world_options
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/world_checks.sh $<TARGET_FILE:prepare> $<TARGET_FILE:shock>
                   $<TARGET_FILE:analyze> ${PROJECT_SOURCE_DIR}/examples/configs ${CMAKE_CURRENT_BINARY_DIR}/world_checks)
  set_tests_properties(example_world_options PROPERTIES LABELS "example;cli"
                       PASS_REGULAR_EXPRESSION "material and world options: all checks passed")
  # LAMMPS' granular models chosen at run time by prepare and shock
  add_test(NAME example_lammps_models
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/lammps_models.sh $<TARGET_FILE:prepare> $<TARGET_FILE:shock>
                   ${_smoke}/bed.gdck ${CMAKE_CURRENT_BINARY_DIR}/lammps_models)
  set_tests_properties(example_lammps_models PROPERTIES DEPENDS example_prepare_resume LABELS "example;cli"
                       PASS_REGULAR_EXPRESSION "LAMMPS models in the channel programs: all checks passed")
  add_test(NAME example_shock_gzip_dumps
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/gzip_dumps.sh $<TARGET_FILE:shock>
                   $<TARGET_FILE:compare_dumps> $<TARGET_FILE:continue_dump> ${_smoke}/bed.gdck
                   ${CMAKE_CURRENT_BINARY_DIR}/gzip_dumps)
  set_tests_properties(example_shock_gzip_dumps PROPERTIES DEPENDS example_prepare_resume LABELS example)
  add_test(NAME example_write_errors
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/write_errors.sh $<TARGET_FILE:analyze>
                   ${CMAKE_CURRENT_BINARY_DIR}/shock_smoke/sensors.gdsn ${CMAKE_CURRENT_BINARY_DIR}/write_errors)
  set_tests_properties(example_write_errors PROPERTIES DEPENDS example_shock_checkpoint LABELS example)
  # Installed, moved, run with an output folder named with quotes and shell
  # characters: the figures come from the moved share/graindem/plots
  add_test(NAME example_programs_relocatable
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/programs/relocatable.sh ${PROJECT_BINARY_DIR} ${_smoke}/bed.gdck
                   ${CMAKE_CURRENT_BINARY_DIR}/relocatable)
  set_tests_properties(example_programs_relocatable PROPERTIES DEPENDS example_prepare_resume LABELS "example;cli")
  # docs/options.md is the programs' --help as tables (scripts/docs/option_tables.py)
  add_test(NAME docs_options_current
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/docs/option_tables.py --bin ${CMAKE_CURRENT_BINARY_DIR}
                   --source ${PROJECT_SOURCE_DIR} --check ${PROJECT_SOURCE_DIR}/docs/options.md)
  set_tests_properties(docs_options_current PROPERTIES LABELS "example;cli")
  # a restitution while pouring outside [0, 1] is refused (the material itself: test_materials)
  add_test(NAME example_prepare_pour_restitution_refused
           COMMAND prepare --out ${_smoke}_e15 ${_smoke_args} --pour-restitution 1.5)
  set_tests_properties(example_prepare_pour_restitution_refused PROPERTIES LABELS example
                       PASS_REGULAR_EXPRESSION "--pour-restitution: Value 1.5 not in range 0[.0]* to 1")
  # an option that cannot act in the run it is given to is refused, never left unused
  add_test(NAME example_prepare_refuses_unused_option
           COMMAND prepare --out ${_smoke}_unused ${_smoke_args} --tap-height 0.01)
  set_tests_properties(example_prepare_refuses_unused_option PROPERTIES LABELS "example;cli" PASS_REGULAR_EXPRESSION
    "--tap-height is the height a tapped bed is trimmed to; without --tap nothing is tapped")
  # a bed from --from was poured already: the pour's options are its own
  add_test(NAME example_prepare_from_refuses_another_seed
           COMMAND prepare --out ${_smoke}_seed ${_smoke_args} --from ${_smoke}/poured.gdck --seed 7)
  set_tests_properties(example_prepare_from_refuses_another_seed PROPERTIES DEPENDS example_prepare_resume
    LABELS "example;cli" PASS_REGULAR_EXPRESSION "--seed 7 seeds a pour; the bed of --from .*poured.gdck was poured with seed 1")
  add_test(NAME example_prepare_from_refuses_another_height
           COMMAND prepare --out ${_smoke}_height --length 0.06 --height 0.05 --dt 4e-6 --settle-limit 0.05 --no-plot
                   --from ${_smoke}/bed.gdck)
  set_tests_properties(example_prepare_from_refuses_another_height PROPERTIES DEPENDS example_prepare_resume
    LABELS "example;cli" PASS_REGULAR_EXPRESSION "--height 0.05 m is not the height of the bed of --from .*bed.gdck \\(0.015 m\\); --trim cuts it down")
  add_test(NAME example_prepare_from_refuses_pour_options
           COMMAND prepare --out ${_smoke}_pour ${_smoke_args} --from ${_smoke}/poured.gdck --pour-restitution 0.06)
  set_tests_properties(example_prepare_from_refuses_pour_options PROPERTIES DEPENDS example_prepare_resume
    LABELS "example;cli" PASS_REGULAR_EXPRESSION "--pour-restitution acts while pouring; a bed from --from is not poured")
  # --profile: where a piece's wall time went, per step, in its log
  add_test(NAME example_shock_profile
           COMMAND shock --bed ${_smoke}/bed.gdck --dt 4e-6 --speed 1 --duration 0.002 --profile
                   --out ${CMAKE_CURRENT_BINARY_DIR}/shock_profile --no-plot)
  set_tests_properties(example_shock_profile PROPERTIES DEPENDS example_prepare_resume LABELS example
    PASS_REGULAR_EXPRESSION "step profile \\(ms per step over this piece's [0-9]+ steps\\): first pass [0-9.]+, rebuild check [0-9.]+, rebuild [0-9.]+, pair forces [0-9.]+ \\(search [0-9.]+, evaluation [0-9.]+, sums [0-9.]+\\)")
  add_test(NAME example_shock_refuses_unused_option
           COMMAND shock --bed ${_smoke}/bed.gdck --dt 4e-6 --speed 1 --duration 0.001 --dump-at 0.5
                   --out ${CMAKE_CURRENT_BINARY_DIR}/shock_unused --no-plot)
  set_tests_properties(example_shock_refuses_unused_option PROPERTIES DEPENDS example_prepare_resume LABELS "example;cli"
    PASS_REGULAR_EXPRESSION "--dump-at 0.5 s is past the run's end \\(--duration 0.001 s\\): that dump would never be written")
  # The channel programs' command line, as for the others above; prepare and
  # shock with a short run for the --write-config / --config round trip.
  add_test(NAME cli_prepare
           COMMAND ${_cli} $<TARGET_FILE:prepare> ${_cli_dir}/prepare --threshold -1e-9 --height 0.009
                   --from ${_smoke}/bed.gdck --trim --length 0.06 --height 0.01 --settle-limit 0.001 --dt 4e-6 --out trimmed
                   --no-plot)
  add_test(NAME cli_shock
           COMMAND ${_cli} $<TARGET_FILE:shock> ${_cli_dir}/shock --speed inf --duration 0.002
                   --bed ${_smoke}/bed.gdck --dt 4e-6 --speed 1 --duration 0.001 --out run --no-plot)
  add_test(NAME cli_sweep
           COMMAND ${_cli} $<TARGET_FILE:sweep> ${_cli_dir}/sweep --speeds 1,x --duration 0.002
                   --beds ${_smoke}/bed.gdck --speeds 1 --dt 4e-6 --duration 0.001 --out run --no-plot)
  add_test(NAME cli_analyze COMMAND ${_cli} $<TARGET_FILE:analyze> ${_cli_dir}/analyze --measures median --fit time
                   --record ${CMAKE_CURRENT_BINARY_DIR}/shock_smoke/sensors.gdsn --margin 0.01 --out run --no-plot)
  set_tests_properties(cli_analyze PROPERTIES DEPENDS example_shock_checkpoint)
  set_tests_properties(cli_prepare cli_shock cli_sweep PROPERTIES DEPENDS example_prepare_resume)
  set_tests_properties(cli_prepare cli_shock cli_sweep cli_analyze PROPERTIES LABELS "example;cli")
  # The seed paper's sweep end to end at the smallest scale, with the table beside the paper's.
  add_test(NAME reproduce_smoke
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/reproduce.sh smoke ${CMAKE_CURRENT_BINARY_DIR}/reproduce_smoke 1)
  set_tests_properties(reproduce_smoke PROPERTIES LABELS example ENVIRONMENT "GRAINDEM_BIN=$<TARGET_FILE_DIR:sweep>"
                       PASS_REGULAR_EXPRESSION "\\| 1 \\| Delta z")
  # The campaign at metre scale (label metre, kept out of the default suite:
  # hours on two cores, in pieces; run it again to go on, it passes once the
  # comparison with the paper's table is written)
  add_test(NAME reproduce_metre
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/reproduce.sh metre ${CMAKE_CURRENT_BINARY_DIR}/reproduce_metre 2)
  set_tests_properties(reproduce_metre PROPERTIES LABELS "example;slow;metre" TIMEOUT 86400
                       ENVIRONMENT "GRAINDEM_BIN=$<TARGET_FILE_DIR:sweep>" PASS_REGULAR_EXPRESSION "files: .*comparison.md")
  set_tests_properties(example_shock_checkpoint example_shock_dump PROPERTIES DEPENDS example_prepare_resume)
  set_tests_properties(example_sweep PROPERTIES DEPENDS example_prepare_tap)
  set(_shock ${CMAKE_CURRENT_BINARY_DIR}/shock_smoke)
  add_test(NAME example_analyze_record
           COMMAND analyze --record ${CMAKE_CURRENT_BINARY_DIR}/shock_smoke/sensors.gdsn --margin 0.01
                   --out ${CMAKE_CURRENT_BINARY_DIR}/analyze_smoke --no-plot)
  add_test(NAME example_analyze_dumps
           COMMAND analyze --dumps ${_shock}/dump_0.000000.dump,${_shock}/dump_0.002000.dump,${_shock}/dump_0.004000.dump
                   --dt 4e-6 --margin 0.01 --out ${CMAKE_CURRENT_BINARY_DIR}/analyze_smoke_dumps --no-plot)
  set_tests_properties(example_analyze_record example_analyze_dumps PROPERTIES DEPENDS example_shock_checkpoint
                       LABELS example)
  # Python reads the same outputs (python/graindem): the record's bins and
  # values against the C++ analysis of it, checksums, a truncated tail; the
  # dumps of LIGGGHTS; the tables and figures of the smoke shock and sweep.
  # Debian's python3 with numpy and matplotlib.
  find_program(GRAINDEM_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(GRAINDEM_SYSTEM_PYTHON3)
    add_test(NAME python_package
             COMMAND ${GRAINDEM_SYSTEM_PYTHON3} -W error::ResourceWarning -m unittest discover
                     -s ${PROJECT_SOURCE_DIR}/python/tests -v)
    set_tests_properties(python_package PROPERTIES DEPENDS "example_shock_checkpoint;example_sweep"
      LABELS "example;python" FAIL_REGULAR_EXPRESSION "skipped"
      ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/python;GRAINDEM_PREPARE_DIR=${_smoke};GRAINDEM_SHOCK_DIR=${CMAKE_CURRENT_BINARY_DIR}/shock_smoke;GRAINDEM_SWEEP_DIR=${CMAKE_CURRENT_BINARY_DIR}/sweep_smoke;MPLBACKEND=Agg")
    # ParaView's own PVD reader on the smoke run's series (where Debian's
    # paraview is installed: its pvpython): every frame with its grains,
    # walls and source sheet, equal to the text dumps to the bit
    find_program(GRAINDEM_PVPYTHON pvpython)
    if(GRAINDEM_PVPYTHON)
      add_test(NAME paraview_reads_series
               COMMAND ${GRAINDEM_PVPYTHON} ${PROJECT_SOURCE_DIR}/scripts/docs/paraview_series.py
                       ${CMAKE_CURRENT_BINARY_DIR}/shock_smoke)
      set_tests_properties(paraview_reads_series PROPERTIES DEPENDS example_shock_checkpoint
        LABELS "example;python" PASS_REGULAR_EXPRESSION "ParaView's reader opens the series: every check holds"
        ENVIRONMENT "DISPLAY=")
    endif()
    # pip installs it from the checkout (offline: Debian's setuptools)
    add_test(NAME python_package_installs
             COMMAND bash ${PROJECT_SOURCE_DIR}/python/tests/install_check.sh ${GRAINDEM_SYSTEM_PYTHON3}
                     ${PROJECT_SOURCE_DIR}/python ${CMAKE_CURRENT_BINARY_DIR}/python_install)
    set_tests_properties(python_package_installs PROPERTIES LABELS "example;python"
      PASS_REGULAR_EXPRESSION "installed: .*python_install/site/graindem/__init__.py")
  endif()
  # the report gives the run's own time step, read from the record or given for dumps
  set_tests_properties(example_analyze_record example_analyze_dumps PROPERTIES PASS_REGULAR_EXPRESSION
                       "time step 4e-06 s")
  add_test(NAME example_minimal COMMAND minimal)
  add_test(NAME example_extend_linear_spring COMMAND extend_linear_spring)
  add_test(NAME example_extend_drag COMMAND extend_drag)
  add_test(NAME example_extend_capillary_bridge COMMAND extend_capillary_bridge)
  set_tests_properties(example_extend_linear_spring example_extend_drag example_extend_capillary_bridge
                       PROPERTIES LABELS example)

  # The same P wave through the smoke bed on 1 and 2 MPI processes: the
  # analysed wave speeds agree.
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    # mpi_shock, mpi_sweep: shock and sweep built with MPI (every run distributed, process 0 writes the files)
    foreach(_p shock sweep)
      add_executable(mpi_${_p} channel/${_p}.cpp)
      target_link_libraries(mpi_${_p} PRIVATE ${_graindem_example_target} MPI::MPI_CXX)
      graindem_program_cli(mpi_${_p})
      target_compile_options(mpi_${_p} PRIVATE -Wall -Wextra)
      target_compile_definitions(mpi_${_p} PRIVATE GRAINDEM_EXAMPLE_MPI)
    endforeach()
    # 1 process, 2 slabs along y, 2 boxes along z: the same c_w and c_p, the same dumps to round-off
    foreach(layout "1;0,0,0" "2;0,0,0" "2;1,1,2")
      list(GET layout 0 np)
      list(GET layout 1 grid)
      string(REPLACE "," "" _g ${grid})
      set(_name example_mpi_shock_np${np}_${_g})
      add_test(NAME ${_name}
               COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${np}
                       $<TARGET_FILE:mpi_shock> --bed ${_smoke}/bed.gdck --dt 4e-6 --speed 1 --duration 0.01
                       --grid ${grid} --dump-at 0.004 --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_shock_np${np}_${_g} --no-plot)
      set_tests_properties(${_name} PROPERTIES DEPENDS example_prepare_resume LABELS "example;mpi"
                           ENVIRONMENT "OMP_NUM_THREADS=1")
    endforeach()
    foreach(_g 000 112)
      add_test(NAME example_mpi_shock_dumps_np2_${_g}
               COMMAND compare_dumps ${CMAKE_CURRENT_BINARY_DIR}/mpi_shock_np1_000/dump_0.004000.dump
                       ${CMAKE_CURRENT_BINARY_DIR}/mpi_shock_np2_${_g}/dump_0.004000.dump --tolerance 1e-9)
      set_tests_properties(example_mpi_shock_dumps_np2_${_g} PROPERTIES
                           DEPENDS "example_mpi_shock_np1_000;example_mpi_shock_np2_${_g}" LABELS "example;mpi")
    endforeach()
    # a sweep of two speeds on 2 processes against the serial sweep's rows (example_sweep): its 5 ms runs
    # fit c_p over one or two depths, so c_p can be found on one side and not the other; phi0, delta0 and
    # c_w are compared (the shock tests above compare c_p)
    add_test(NAME example_mpi_sweep
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
                     $<TARGET_FILE:mpi_sweep> --beds ${_smoke}/bed.gdck,${_smoke}_tapped/bed.gdck --speeds 0.5,2 --dt 4e-6
                     --duration 0.005 --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_sweep_smoke --no-plot)
    set_tests_properties(example_mpi_sweep PROPERTIES DEPENDS example_prepare_tap LABELS "example;mpi"
                         ENVIRONMENT "OMP_NUM_THREADS=1")
    foreach(_run bed0_vp0.5 bed0_vp2 bed1_vp0.5 bed1_vp2)
      add_test(NAME example_mpi_sweep_${_run}
               COMMAND shock --compare ${CMAKE_CURRENT_BINARY_DIR}/sweep_smoke/${_run}
                       ${CMAKE_CURRENT_BINARY_DIR}/mpi_sweep_smoke/${_run} 1e-6 phi0_pct,delta0_um,cw_mean)
      set_tests_properties(example_mpi_sweep_${_run} PROPERTIES DEPENDS "example_mpi_sweep;example_sweep"
                           LABELS "example;mpi")
    endforeach()
    # The preparation on 2 processes (mpi_prepare: prepare's source built with MPI):
    # pour, stop and resume, trim, settle, within 2 points of the serial smoke
    # bed's interior packing fraction (53.28 %); then the P wave through its bed
    add_executable(mpi_prepare channel/prepare.cpp)
    target_link_libraries(mpi_prepare PRIVATE ${_graindem_example_target} MPI::MPI_CXX)
    graindem_program_cli(mpi_prepare)
    target_compile_options(mpi_prepare PRIVATE -Wall -Wextra)
    target_compile_definitions(mpi_prepare PRIVATE GRAINDEM_EXAMPLE_MPI)
    set(_mpi_smoke ${CMAKE_CURRENT_BINARY_DIR}/mpi_prepare_smoke)
    set(_mpirun2 ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2)
    add_test(NAME example_mpi_prepare_stop
             COMMAND ${_mpirun2} $<TARGET_FILE:mpi_prepare> --out ${_mpi_smoke} ${_smoke_args} --stop-after 1)
    add_test(NAME example_mpi_prepare_resume
             COMMAND ${_mpirun2} $<TARGET_FILE:mpi_prepare> --out ${_mpi_smoke} ${_smoke_args}
                     --resume ${_mpi_smoke}/partial.gdck --expect-phi 53.3 --tolerance 2)
    add_test(NAME example_mpi_prepare_shock
             COMMAND ${_mpirun2} $<TARGET_FILE:mpi_shock> --bed ${_mpi_smoke}/bed.gdck --dt 4e-6 --speed 1 --duration 0.01
                     --out ${CMAKE_CURRENT_BINARY_DIR}/mpi_prepare_shock --no-plot)
    set_tests_properties(example_mpi_prepare_resume PROPERTIES DEPENDS example_mpi_prepare_stop)
    set_tests_properties(example_mpi_prepare_shock PROPERTIES DEPENDS example_mpi_prepare_resume)
    set_tests_properties(example_mpi_prepare_stop example_mpi_prepare_resume example_mpi_prepare_shock PROPERTIES
                         LABELS "example;mpi" ENVIRONMENT "OMP_NUM_THREADS=1")
    foreach(_g 000 112)
      add_test(NAME example_mpi_shock_compare_np2_${_g}
               COMMAND shock --compare ${CMAKE_CURRENT_BINARY_DIR}/mpi_shock_np1_000 ${CMAKE_CURRENT_BINARY_DIR}/mpi_shock_np2_${_g})
      set_tests_properties(example_mpi_shock_compare_np2_${_g} PROPERTIES
                           DEPENDS "example_mpi_shock_np1_000;example_mpi_shock_np2_${_g}" LABELS "example;mpi")
    endforeach()
  endif()

  # The bundled compact bed (data/beds): the acoustic limit in the default
  # suite (about half a minute), the paper's wave targets as slow tests.
  set(_bed ${CMAKE_CURRENT_BINARY_DIR}/compact_10cm)
  file(MAKE_DIRECTORY ${_bed})
  add_test(NAME example_unpack_compact_bed
           COMMAND ${CMAKE_COMMAND} -E chdir ${_bed} ${CMAKE_COMMAND} -E tar xf ${PROJECT_SOURCE_DIR}/data/beds/compact_10cm.tar.xz)
  set_tests_properties(example_unpack_compact_bed PROPERTIES FIXTURES_SETUP compact_bed LABELS example)
  # v_p = 0.01 m/s: c_w within 10 % of (sqrt(3)/2) c0(delta0)
  add_test(NAME example_shock_acoustic
           COMMAND shock --bed ${_bed}/bed.gdck --speed 0.01 --duration 0.03 --expect-acoustic 0.10
                   --out ${CMAKE_CURRENT_BINARY_DIR}/shock_acoustic --no-plot)
  set_tests_properties(example_shock_acoustic PROPERTIES FIXTURES_REQUIRED compact_bed LABELS "example;physics")
  # P and S waves at 10 m/s: the P wave dilates the surface, the S wave does not
  add_test(NAME example_shock_p10
           COMMAND shock --bed ${_bed}/bed.gdck --wave P --speed 10 --duration 0.4 --expect-dz-above 1.0
                   --out ${CMAKE_CURRENT_BINARY_DIR}/shock_p10 --no-plot)
  add_test(NAME example_shock_s10
           COMMAND shock --bed ${_bed}/bed.gdck --wave S --speed 10 --duration 0.4 --expect-dz-below 0.05
                   --out ${CMAKE_CURRENT_BINARY_DIR}/shock_s10 --no-plot)
  # the paper's v_p sweep: c_w ~ v_p^a for v_p >= 1 m/s with a near 1/5
  add_test(NAME example_sweep_compact
           COMMAND sweep --beds ${_bed}/bed.gdck --duration 0.03 --expect-exponent 0.1,0.3
                   --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_compact --no-plot)
  set_tests_properties(example_shock_p10 example_shock_s10 example_sweep_compact
                       PROPERTIES FIXTURES_REQUIRED compact_bed LABELS "example;physics;slow")
  set_tests_properties(example_shock_checkpoint example_shock_dump example_sweep example_minimal PROPERTIES LABELS example)

  # The paper's packing presets in a short channel: interior phi within 1.5
  # points of the paper's (the same runs with 0.5 s / 0.25 s of settling took
  # 17 and 10 minutes on 2 cores).
  add_test(NAME example_prepare_loose
           COMMAND prepare --out ${CMAKE_CURRENT_BINARY_DIR}/prepare_loose --length 0.2 --height 0.05 --preset loose
                   --settle-limit 0.1 --expect-phi 54.72 --tolerance 1.5 --no-plot)
  add_test(NAME example_prepare_medium
           COMMAND prepare --out ${CMAKE_CURRENT_BINARY_DIR}/prepare_medium --length 0.1 --height 0.05 --preset medium
                   --settle-limit 0.1 --expect-phi 58.65 --tolerance 1.5 --no-plot)
  # compact: 83 batches of 94 particles over 8.3 s of pouring (about 1.5 h on 2 cores)
  add_test(NAME example_prepare_compact
           COMMAND prepare --out ${CMAKE_CURRENT_BINARY_DIR}/prepare_compact --length 0.1 --height 0.05 --preset compact
                   --settle-limit 0.1 --expect-phi 61.96 --tolerance 1.5 --no-plot)
  set_tests_properties(example_prepare_loose example_prepare_medium example_prepare_compact
                       PROPERTIES LABELS "example;slow" TIMEOUT 14400)

  # The paper's full sweep at its own time steps (steel 1e-10 s): a few minutes.
  add_test(NAME example_chain1d_full_sweep COMMAND chain1d --out ${CMAKE_CURRENT_BINARY_DIR}/chain1d_full_sweep --no-plot)
  set_tests_properties(example_chain1d_full_sweep PROPERTIES LABELS "example;slow")
endif()
