cmake_minimum_required(VERSION 3.25)
project(jettison VERSION 0.1.0 LANGUAGES C)

# C17 without extensions: _Static_assert and compound literals are all we need;
# POSIX is asked for explicitly where fsync/rename/mkstemp are used.
set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(JT_WERROR "Treat warnings as errors (on in CI)" OFF)
option(JT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(JT_BUILD_TESTS "Build the tests" ON)
option(JT_BUILD_BENCH "Build the benchmarks" ON)
option(JT_FCL "Cross-check the clearance engine against FCL (test_fcl_cross, bench_clear) when found" ON)
option(JT_VALGRIND "Run every test under valgrind memcheck (reads of uninitialised memory)" OFF)
option(JT_VALGRIND_ORIGINS "Under JT_VALGRIND, also track where an uninitialised value came from (--track-origins=yes: about twice the time; to diagnose a failure)" OFF)
option(JT_MPI "Distribute envelope runs over MPI ranks (Open MPI) when found" ON)
option(JT_FUZZ "Build the libFuzzer targets of fuzz/ (clang; ASan + UBSan; tools/fuzz.sh)" OFF)
# The static library is always built: the tests, benchmarks and fuzz targets reach private
# functions. JT_SHARED (default: BUILD_SHARED_LIBS) adds libjettison.so, exporting only what the
# public headers mark JT_API, and links the jettison program against it (tools/shared.sh).
option(JT_SHARED "Also build libjettison as a shared library (public API only) for the program"
       ${BUILD_SHARED_LIBS})

# Bit-identical results across builds and machines: no contraction into FMA, no fast-math.
add_compile_options(-Wall -Wextra -Wpedantic -Wvla -Wshadow $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes>
                    -ffp-contract=off)
if(JT_WERROR)
  add_compile_options(-Werror)
endif()
if(JT_SANITIZE)
  # -O1, which the sanitizers' manuals advise (a Debug build's -O0 is twice as slow for the
  # same findings): after the build type's flags, so it wins
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(JT_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "JT_FUZZ needs clang (CC=clang): libFuzzer is part of clang")
  endif()
  # the library and everything else instrumented for coverage; fuzz/ links libFuzzer itself
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(QHULL REQUIRED IMPORTED_TARGET qhull_r)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo) # output stage: PNG and SVG plots
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp) # clearance: mesh import (C API only)
find_path(UDUNITS2_INCLUDE_DIR udunits2.h REQUIRED)
find_library(UDUNITS2_LIBRARY udunits2 REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3) # envelope: the run database
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)       # envelope: compressed trajectories
find_package(OpenMP REQUIRED COMPONENTS C)                  # envelope: states on all cores
if(JT_MPI)
  find_package(MPI COMPONENTS C)
endif()

# FCL (C++, with Eigen) is the clearance engine's reference in one test and one benchmark only;
# libjettison never links it. Absent FCL or C++ compiler (or JT_FCL=OFF): the test skips (exit
# 77; fails when JT_REQUIRE_FCL=1 at run time) and the benchmark times Jettison alone.
if(JT_FCL AND (JT_BUILD_TESTS OR JT_BUILD_BENCH))
  include(CheckLanguage)
  check_language(CXX)
  if(CMAKE_CXX_COMPILER)
    enable_language(CXX)
    pkg_check_modules(FCL IMPORTED_TARGET fcl)
  endif()
  if(FCL_FOUND)
    add_library(jt_fcl_ref STATIC ${CMAKE_SOURCE_DIR}/tests/clearance/fcl_ref.cpp)
    set_target_properties(jt_fcl_ref PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                          CXX_EXTENSIONS OFF)
    target_include_directories(jt_fcl_ref PUBLIC ${CMAKE_SOURCE_DIR}/tests/clearance)
    # an imported target: FCL's and Eigen's headers come in as SYSTEM (their warnings are not ours)
    target_link_libraries(jt_fcl_ref PRIVATE PkgConfig::FCL)
    target_compile_definitions(jt_fcl_ref INTERFACE JT_HAVE_FCL=1)
  else()
    message(STATUS "FCL not found: clearance.test_fcl_cross will skip, bench_clear times Jettison alone")
  endif()
endif()

include(GNUInstallDirs)
# three.js for the report's 3D view: Debian's libjs-three, read from here when a report is made.
set(JT_THREE_DIR /usr/share/javascript/three CACHE PATH "three.js (libjs-three) for jettison report")
if(NOT EXISTS ${JT_THREE_DIR}/build/three.min.js)
  message(STATUS "three.js not found in ${JT_THREE_DIR} (libjs-three): reports have no 3D view")
endif()
configure_file(src/core/version.h.in ${CMAKE_BINARY_DIR}/generated/jt_version.h @ONLY)

# One folder per pipeline stage; every .c below src/ belongs to libjettison.
file(GLOB_RECURSE JT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
# The Puma data set, embedded for `jettison example` (the installed program has no source tree);
# reconfigures when the YAML changes.
set(JT_PUMA_YAML ${CMAKE_SOURCE_DIR}/data/helicopters/puma.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${JT_PUMA_YAML})
file(READ ${JT_PUMA_YAML} JT_PUMA_HEX HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," JT_PUMA_HEX "${JT_PUMA_HEX}")
file(WRITE ${CMAKE_BINARY_DIR}/generated/jt_puma_yaml.c
  "/* generated by CMakeLists.txt from data/helicopters/puma.yaml */\n#include <stddef.h>\n"
  "const unsigned char jt_puma_yaml[] = {${JT_PUMA_HEX}};\n"
  "const size_t jt_puma_yaml_size = sizeof jt_puma_yaml;\n")
# The report's own style sheet and scripts (src/output/report/), embedded for `jettison report`
# like the Puma data: an installed program has no source tree.
file(GLOB JT_REPORT_ASSETS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/output/report/*)
list(SORT JT_REPORT_ASSETS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${JT_REPORT_ASSETS})
set(JT_ASSET_C "/* generated by CMakeLists.txt from src/output/report/ */\n#include <stddef.h>\n")
set(JT_ASSET_TABLE "")
set(JT_ASSET_N 0)
foreach(asset ${JT_REPORT_ASSETS})
  get_filename_component(name ${asset} NAME)
  file(READ ${asset} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," hex "${hex}")
  string(APPEND JT_ASSET_C "static const unsigned char asset${JT_ASSET_N}[] = {${hex}};\n")
  string(APPEND JT_ASSET_TABLE "  {\"${name}\", asset${JT_ASSET_N}, sizeof asset${JT_ASSET_N}},\n")
  math(EXPR JT_ASSET_N "${JT_ASSET_N} + 1")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/generated/jt_report_assets.c
  "${JT_ASSET_C}#include \"output/report_assets.h\"\n"
  "const jt_report_asset jt_report_assets[] = {\n${JT_ASSET_TABLE}};\n"
  "const int jt_report_asset_count = ${JT_ASSET_N};\n")
# The commit the library is built from (jt_version_commit), checked at every build.
add_custom_target(jt_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/jt_commit.c
          -P ${CMAKE_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/jt_commit.c)
# Both kinds of the library are made alike; symbols not marked JT_API are hidden in both.
function(jt_library target kind)
  add_library(${target} ${kind} ${JT_SOURCES} ${CMAKE_BINARY_DIR}/generated/jt_puma_yaml.c
              ${CMAKE_BINARY_DIR}/generated/jt_report_assets.c
              ${CMAKE_BINARY_DIR}/generated/jt_commit.c)
  add_dependencies(${target} jt_commit)
  set_target_properties(${target} PROPERTIES C_VISIBILITY_PRESET hidden OUTPUT_NAME jettison)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated ${UDUNITS2_INCLUDE_DIR})
  target_link_libraries(${target}
    PUBLIC m Threads::Threads
    PRIVATE PkgConfig::YAML PkgConfig::HDF5 PkgConfig::NLOPT PkgConfig::QHULL
            PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::CAIRO PkgConfig::ASSIMP
            PkgConfig::SQLITE3 PkgConfig::ZLIB OpenMP::OpenMP_C
            ${UDUNITS2_LIBRARY})
  if(MPI_C_FOUND)
    target_link_libraries(${target} PRIVATE MPI::MPI_C)
    target_compile_definitions(${target} PRIVATE JT_HAVE_MPI=1)
  endif()
endfunction()
jt_library(jettison STATIC)
if(NOT MPI_C_FOUND)
  message(STATUS "MPI not found (or JT_MPI=OFF): jettison run uses threads only")
endif()
if(JT_SHARED)
  jt_library(jettison_shared SHARED)
  set_target_properties(jettison_shared PROPERTIES VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}
                        LINK_DEPENDS ${CMAKE_SOURCE_DIR}/src/libjettison.map)
  target_link_options(jettison_shared PRIVATE
                      -Wl,--version-script=${CMAKE_SOURCE_DIR}/src/libjettison.map)
  set(JT_CLI_LIBRARY jettison_shared) # a symbol the library does not export fails the link
else()
  set(JT_CLI_LIBRARY jettison)
endif()

file(GLOB JT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.c)
add_executable(jettison_cli ${JT_CLI_SOURCES})
set_target_properties(jettison_cli PROPERTIES OUTPUT_NAME jettison)
# The program runs OpenBLAS on one thread (cli/main.c), so it links it directly too.
target_link_libraries(jettison_cli PRIVATE ${JT_CLI_LIBRARY} PkgConfig::OPENBLAS)
if(JT_SHARED)
  # installed, the program finds the library beside it whatever the prefix
  file(RELATIVE_PATH JT_BIN_TO_LIB "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(jettison_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${JT_BIN_TO_LIB}")
endif()

# cmake --install: the program, the library and its headers, every doc, and the two ways a
# user's build finds the library, a pkg-config file (jettison.pc) and a CMake package
# (find_package(jettison), target jettison::jettison). Both are relocatable (--prefix at install
# time); tests/install/test_install.sh builds a program against each.
install(TARGETS jettison EXPORT jettisonTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS jettison_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(JT_SHARED)
  # beside the static library, which the CMake package exports; the program needs it
  install(TARGETS jettison_shared LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(DIRECTORY include/jettison DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# jettison.pc: the prefix relative to the file itself; the private dependencies are what a
# static libjettison (the default) needs at link time (pkg-config --static).
file(RELATIVE_PATH JT_PC_UP "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" JT_PC_UP "${JT_PC_UP}")
set(JT_PC_PREFIX "\${pcfiledir}/${JT_PC_UP}")
set(JT_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
set(JT_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
set(JT_PC_REQUIRES "yaml-0.1 hdf5 nlopt qhull_r lapacke openblas cairo assimp sqlite3 zlib")
set(JT_PC_LIBS_PRIVATE "${UDUNITS2_LIBRARY} ${OpenMP_C_FLAGS} -lm -pthread")
if(MPI_C_FOUND)
  string(JOIN " " JT_PC_LIBS_PRIVATE ${JT_PC_LIBS_PRIVATE} ${MPI_C_LIBRARIES})
endif()
configure_file(cmake/jettison.pc.in ${CMAKE_BINARY_DIR}/generated/jettison.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/generated/jettison.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# jettisonConfig.cmake recreates the PkgConfig:: targets the exported library names (name=module)
set(JT_CONFIG_PKG_DEPS YAML=yaml-0.1 HDF5=hdf5 NLOPT=nlopt QHULL=qhull_r LAPACKE=lapacke
    OPENBLAS=openblas CAIRO=cairo ASSIMP=assimp SQLITE3=sqlite3 ZLIB=zlib)
string(JOIN " " JT_CONFIG_PKG_DEPS ${JT_CONFIG_PKG_DEPS})
set(JT_CONFIG_MPI FALSE)
if(MPI_C_FOUND)
  set(JT_CONFIG_MPI TRUE)
endif()
include(CMakePackageConfigHelpers)
set(JT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/jettison)
configure_package_config_file(cmake/jettisonConfig.cmake.in
  ${CMAKE_BINARY_DIR}/generated/jettisonConfig.cmake INSTALL_DESTINATION ${JT_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/jettisonConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/jettisonConfig.cmake
              ${CMAKE_BINARY_DIR}/generated/jettisonConfigVersion.cmake
        DESTINATION ${JT_CMAKE_DIR})
install(EXPORT jettisonTargets NAMESPACE jettison:: DESTINATION ${JT_CMAKE_DIR})

if(JT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(JT_SHARED)
    # the shared library exports the public API and nothing else, and the program runs on it
    add_test(NAME shared.test_shared
             COMMAND bash ${CMAKE_SOURCE_DIR}/tools/shared-check.sh $<TARGET_FILE:jettison_shared>
                     $<TARGET_FILE:jettison_cli> ${CMAKE_SOURCE_DIR}/include/jettison)
    set_tests_properties(shared.test_shared PROPERTIES LABELS "shared" TIMEOUT 300)
  endif()
  # the plot tests read their PNGs back, or draw a map, with cairo, which the library links
  # privately
  foreach(t test_polar_plot test_env_plot test_uq_run)
    if(TARGET ${t})
      target_link_libraries(${t} PRIVATE PkgConfig::CAIRO)
    endif()
  endforeach()
endif()
if(JT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# fuzz targets: libFuzzer programs with JT_FUZZ, else regression replays registered as tests
if(JT_FUZZ OR JT_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
