# Fuzz targets, one per input parser (fuzz/README.md). With JT_FUZZ (clang): libFuzzer programs
# with ASan + UBSan, run by tools/fuzz.sh. Without it (normal builds, when tests are on): the
# same targets linked with replay_main.c, one CTest test each (label "fuzz") that runs the
# target once on every file of fuzz/corpus/<target>/ and fuzz/regressions/<target>/, in every
# CI pass (Release, ASan + UBSan, valgrind memcheck).
set(JT_FUZZ_TARGETS
    cfg units envelope drop_case fly_case heli polar_job cfd_job clear_case camera
    mesh_stl mesh_obj foam_com foam_org foam_coeffs su2 probes samples_csv angle_table
    trim_table pose foam_source)

foreach(t ${JT_FUZZ_TARGETS})
  set(name fuzz_${t})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_util.c)
  target_link_libraries(${name} PRIVATE jettison)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src)
  # fz_case_files copies data sets, a mesh and the CFD template from the source tree
  target_compile_definitions(${name} PRIVATE JT_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(JT_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    target_sources(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.c)
    add_test(NAME fuzz.${name}
             COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" TIMEOUT 300)
    if(JT_VALGRIND)
      # as tests/CMakeLists.txt: reads of uninitialised memory, which the sanitizers miss
      set_property(TARGET ${name} PROPERTY CROSSCOMPILING_EMULATOR
                   valgrind --error-exitcode=99 --track-origins=yes --leak-check=no -q)
    endif()
  endif()
endforeach()

