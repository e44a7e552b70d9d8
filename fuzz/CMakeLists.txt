# libFuzzer targets (OMNIPITCH_FUZZ, with clang): the readers of every file the program
# takes (recorded: odometry, heading, estimates and poses CSVs, image files), and the
# localizer on fuzzed frames and calibrations. Each is a ctest test too, a smoke run: every
# seed of corpus/<target>/ once, then a fixed number of fresh inputs from a fixed seed
# (scripts/fuzz runs them long). New inputs go to the build tree, never to
# the checked-in corpus.
set(fuzz_targets specs gltf calib_sources sweep_folder localizer recorded)
set(fuzz_deps_specs omnipitch::sim omnipitch::calib)
set(fuzz_deps_gltf omnipitch::sim)
set(fuzz_deps_calib_sources omnipitch::calib)
set(fuzz_deps_sweep_folder omnipitch::harness)
set(fuzz_deps_localizer omnipitch::localizer)
set(fuzz_deps_recorded omnipitch::harness)
# Fresh inputs per smoke run: a few seconds each in the sanitizer build.
set(fuzz_smoke_runs_specs 20000)
set(fuzz_smoke_runs_gltf 20000)
set(fuzz_smoke_runs_calib_sources 20000)
set(fuzz_smoke_runs_sweep_folder 5000)
set(fuzz_smoke_runs_localizer 1000)
set(fuzz_smoke_runs_recorded 20000)
foreach(name ${fuzz_targets})
  set(target omnipitch_fuzz_${name})
  add_executable(${target} fuzz_${name}.cpp)
  target_link_libraries(${target} PRIVATE ${fuzz_deps_${name}})
  target_compile_definitions(${target} PRIVATE OMNIPITCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  omnipitch_configure_target(${target})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  add_test(NAME "fuzz/${name}: the seed corpus, then ${fuzz_smoke_runs_${name}} fresh inputs"
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
                   ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:${target}> ${corpus} ${found}
                   ${fuzz_smoke_runs_${name}})
endforeach()
