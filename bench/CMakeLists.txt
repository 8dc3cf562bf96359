# Benchmarks are programs that print their figures; they are never CTest tests.
file(GLOB JT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${JT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE jettison)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
  target_compile_definitions(${name} PRIVATE JT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
# bench_clear times FCL beside Jettison when FCL was found (top-level CMakeLists)
if(TARGET jt_fcl_ref AND TARGET bench_clear)
  target_link_libraries(bench_clear PRIVATE jt_fcl_ref)
endif()
# bench_envelope runs the jettison program (mesh info) and the mesh generator, and reads the run
# database read-only for its checks-per-state figures
if(TARGET bench_envelope)
  add_dependencies(bench_envelope jettison_cli)
  target_link_libraries(bench_envelope PRIVATE PkgConfig::SQLITE3 PkgConfig::OPENBLAS)
  target_compile_definitions(bench_envelope PRIVATE JT_CLI_PATH="$<TARGET_FILE:jettison_cli>"
                                                    JT_PYTHON="/usr/bin/python3")
endif()
# bench_views runs OpenBLAS on one thread, as the program does
if(TARGET bench_views)
  target_link_libraries(bench_views PRIVATE PkgConfig::OPENBLAS)
endif()
