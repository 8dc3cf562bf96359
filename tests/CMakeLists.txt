# One executable per test file (tests/<stage>/test_<topic>.c), each a cmocka group, registered
# with CTest under the stage's label. Tests find their fixtures and the published reference data
# they check against (copied, with their sources, into tests/data/<topic>/) through
# JT_TEST_DATA_DIR: the checkout needs nothing beside it.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# memcheck runs a program 20-50 times slower: these numeric tests (brute force, random sweeps,
# trims, 6DoF flights, whole drops) would take most of the valgrind pass under it (the 6DoF
# flights and the drops alone took 11 of its 20 CPU-minutes); that pass leaves them out, as the
# Release and ASan + UBSan passes run them. Every other test runs under memcheck.
set(JT_MEMCHECK_NATIVE test_clear_query test_fcl_cross test_clear_case test_heli_flight
    test_polar_plot test_interp test_trim test_tri_dist test_vector_polar test_env_run
    test_env_cli test_example test_panel test_example_case test_render test_gltf test_env_plot
    test_env_kill test_env_faults test_rotor_sections test_panel_field test_drop_panel
    test_uq_run test_report test_example_side)

# The CLI smoke tests: in the valgrind pass each jettison they start runs under memcheck
# (jt_test_spawn), the test program itself natively.
set(JT_MEMCHECK_CLI test_cli_smoke test_bad_inputs)

# The longest tests, labelled slow: each took 19 s to 2 min in Release on the 2-core VM (ctest's
# timing), together three quarters of the suite's CPU time. `ctest -LE slow` is the quick loop
# without them (README); the full suite, as CI runs it, keeps them. The valgrind pass leaves them
# out (tools/test.sh): the Release and ASan + UBSan passes run them.
set(JT_SLOW_TESTS test_env_cli test_cfd_openfoam test_cfd_tutorial test_bad_inputs test_example_case test_env_kill
    test_example_side test_panel test_env_run test_env_faults test_env_plot test_panel_field)

# memcheck finds an uninitialised read without --track-origins; tracking where it came from
# doubles the pass (test_drop 29 -> 53 s), so it is JT_VALGRIND_ORIGINS, for diagnosing one
set(JT_MEMCHECK valgrind --error-exitcode=99 --leak-check=no -q)
set(JT_MEMCHECK_CLI_MODE 1)
if(JT_VALGRIND_ORIGINS)
  list(APPEND JT_MEMCHECK --track-origins=yes)
  set(JT_MEMCHECK_CLI_MODE origins)
endif()
file(GLOB JT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.c)
foreach(src ${JT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(stage ${dir} NAME)
  if(JT_VALGRIND AND name IN_LIST JT_MEMCHECK_NATIVE)
    continue() # not under memcheck: the Release and ASan passes run it already
  endif()
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/jt_test.c)
  target_link_libraries(${name} PRIVATE jettison PkgConfig::CMOCKA PkgConfig::HDF5)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/support
                             ${CMAKE_BINARY_DIR}/generated)
  target_compile_definitions(${name} PRIVATE
    JT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    JT_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples"
    JT_CLI_PATH="$<TARGET_FILE:jettison_cli>"
    JT_PYTHON="/usr/bin/python3"
    JT_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # test paths are built with snprintf into fixed buffers sized for the temp folders they use
  target_compile_options(${name} PRIVATE -Wno-format-truncation)
  if(JT_VALGRIND AND NOT name IN_LIST JT_MEMCHECK_NATIVE AND NOT name IN_LIST JT_MEMCHECK_CLI)
    # AddressSanitizer does not see reads of uninitialised memory; memcheck does
    set_property(TARGET ${name} PROPERTY CROSSCOMPILING_EMULATOR ${JT_MEMCHECK})
  endif()
  add_test(NAME ${stage}.${name} COMMAND ${name})
  # 77: a test whose external tool is absent says so and is reported as skipped, not passed
  set_tests_properties(${stage}.${name} PROPERTIES LABELS "unit;${stage}"
                       ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout" SKIP_RETURN_CODE 77)
  if(JT_VALGRIND AND name IN_LIST JT_MEMCHECK_CLI)
    set_property(TEST ${stage}.${name} APPEND PROPERTY ENVIRONMENT "JT_TEST_CLI_VALGRIND=${JT_MEMCHECK_CLI_MODE}")
  endif()
  if(name IN_LIST JT_SLOW_TESTS)
    set_property(TEST ${stage}.${name} APPEND PROPERTY LABELS slow)
  endif()
endforeach()
# One copy of the helpers several tests share (tests/common/jt_common.h), a static library linked
# by the tests that use them; and one of the LeakSanitizer suppressions, an object linked into
# the tests that load fontconfig (cairo's text) or assimp, since nothing calls the hook by name.
add_library(jt_test_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/jt_common.c)
target_link_libraries(jt_test_common PUBLIC jettison PkgConfig::CMOCKA)
target_include_directories(jt_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common
                           ${CMAKE_CURRENT_SOURCE_DIR}/support)
add_library(jt_test_lsan OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/common/lsan_suppressions.c)
foreach(t test_gltf test_env_cli test_config)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE jt_test_common)
  endif()
endforeach()
foreach(t test_polar_plot test_render test_env_plot test_mesh test_vector_polar test_uq_run test_report)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE jt_test_lsan)
  endif()
endforeach()
# The FCL cross-check links the C++ reference wrapper when FCL was found (top-level CMakeLists);
# without it the test is built alone and skips (77), or fails when JT_REQUIRE_FCL=1.
if(TARGET jt_fcl_ref AND TARGET test_fcl_cross)
  target_link_libraries(test_fcl_cross PRIVATE jt_fcl_ref)
endif()
# The export test writes its own run database with SQLite (libjettison links it privately).
if(TARGET test_env_export)
  target_link_libraries(test_env_export PRIVATE PkgConfig::SQLITE3)
endif()
# The kill test compares the rows of the run databases with SQLite.
if(TARGET test_env_kill)
  target_link_libraries(test_env_kill PRIVATE PkgConfig::SQLITE3)
endif()
# The envelope CLI test polls a running run's database read-only with SQLite and skips its MPI
# test when libjettison was built without MPI; its runs (threads, kills, MPI) take a while.
if(TARGET test_env_cli)
  target_link_libraries(test_env_cli PRIVATE PkgConfig::SQLITE3)
  target_compile_definitions(test_env_cli PRIVATE JT_TEST_HAVE_MPI=$<BOOL:${MPI_C_FOUND}>)
  set_tests_properties(envelope.test_env_cli PROPERTIES TIMEOUT 1500)
endif()
# The uncertainty's run test also runs its samples across MPI ranks when it can.
if(TARGET test_uq_run)
  target_compile_definitions(test_uq_run PRIVATE JT_TEST_HAVE_MPI=$<BOOL:${MPI_C_FOUND}>)
endif()
# cmake --install into a temporary prefix, then a user's program built against the installed
# library with pkg-config and with find_package(jettison), and run: 10-30 s, most of it CMake
# configuring the user's project, so labelled slow. Not in sanitizer builds: the user's program
# would need the sanitizer runtimes, which neither file carries.
if(NOT JT_SANITIZE AND NOT JT_FUZZ)
  add_test(NAME install.test_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer ${CMAKE_COMMAND}
                   ${CMAKE_C_COMPILER})
  set_tests_properties(install.test_install PROPERTIES LABELS "unit;install;slow" TIMEOUT 600)
endif()
# The layer rule (docs/architecture.md, tools/check_layers.py): this tree's includes, header
# lists and the calls between the library's objects hold it, and planted breaches are caught.
add_test(NAME core.test_layers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/core/test_layers.py
                 ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(core.test_layers PROPERTIES LABELS "unit;core")
# The report in a real browser (tests/report/test_report_browser.py): Debian's headless Chromium
# through python3-selenium opens a report of the built-in example from disk and checks its pages,
# its table's sorting, its reading without scripts and its 3D view's pose of the store against
# the stored trajectory. About 30 s (the example's run is a third of it), so labelled slow. It
# skips (77) without python3-selenium, chromium, chromium-driver or libjs-three, and fails
# instead when JT_REQUIRE_BROWSER=1. Not in sanitizer builds: what it checks is the browser's
# reading of the files, the same from any build; the run and the report under the sanitizers
# are test_example_case's and test_report's (under ASan this took 148 s of the CI pass).
if(NOT JT_SANITIZE)
  add_test(NAME report.test_report_browser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/test_report_browser.py
                   $<TARGET_FILE:jettison_cli> ${CMAKE_CURRENT_BINARY_DIR}/report-browser)
  set_tests_properties(report.test_report_browser PROPERTIES LABELS "unit;report;browser;slow"
                       SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
