cmake_minimum_required(VERSION 3.16)
project(freeboard VERSION 0.1.0 LANGUAGES C)

# Options, all prefixed FB_.
option(FB_BUILD_TESTS "Build the cmocka test suite" ON)
option(FB_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(FB_BUILD_APPS "Build the freeboard command-line program" ON)
option(FB_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(FB_WERROR "Treat warnings as errors" OFF)
option(FB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(FB_CORE_ONLY "Build only the modules that need neither libyaml nor FFTW (deck, harmonic, readers; no case files, waves or simulation): the Windows DLL" OFF)
set(FB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING "Where the Python package is installed, relative to the prefix")
if(FB_CORE_ONLY)
  set(FB_BUILD_TESTS OFF)
  set(FB_BUILD_BENCH OFF)
  set(FB_BUILD_APPS OFF)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(FB_DEPS "")
if(NOT FB_CORE_ONLY)
  find_package(PkgConfig REQUIRED)
  # The FB_ prefixes keep the imported targets' names (exported with freeboard_static) and the
  # variables pkg-config sets apart from a consumer's own.
  pkg_check_modules(FB_YAML REQUIRED IMPORTED_TARGET yaml-0.1)
  pkg_check_modules(FB_FFTW REQUIRED IMPORTED_TARGET fftw3)
  # NetCDF-4 for the time series (src/series.c) and the sweep's results.nc.
  pkg_check_modules(FB_NETCDF REQUIRED IMPORTED_TARGET netcdf)
  # LAPACK for the beam model's band factorisation and eigen-solve (src/beam.c).
  find_package(LAPACK REQUIRED)
  # Threads: the series writer's background thread (src/series.c).
  find_package(Threads REQUIRED)
  # LAPACK::LAPACK, not ${LAPACK_LIBRARIES}: the exported static target then names the
  # dependency, which freeboardConfig.cmake finds again, instead of this machine's library path.
  set(FB_DEPS PkgConfig::FB_YAML PkgConfig::FB_FFTW PkgConfig::FB_NETCDF Threads::Threads LAPACK::LAPACK)
endif()

# Warnings and floating-point determinism for every target of ours.
set(FB_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wmissing-prototypes)
if(FB_WERROR)
  list(APPEND FB_WARNINGS -Werror)
endif()
add_compile_options(${FB_WARNINGS} -ffp-contract=off)
if(FB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

configure_file(include/freeboard/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/freeboard/version.h @ONLY)

set(FB_SOURCES
  src/status.c
  src/water.c
  src/frame.c
  src/geometry.c
  src/deck.c
  src/swe.c
  src/stats.c
  src/extremes.c
  src/sweep.c
  src/sim.c
  src/run.c
  src/runstats.c
  src/summary_json.c
  src/forcing.c
  src/numeric.c
  src/case.c
  src/datadir.c
  src/bridge_mass.c
  src/case_write.c
  src/yamltree.c
  src/textfile.c
  src/motions.c
  src/atomic.c
  src/hydro.c
  src/radiation_ss.c
  src/wamit.c
  src/rng.c
  src/waves.c
  src/vmath.c
  src/waves_io.c
  src/harmonic.c
  src/forces.c
  src/coefficients.c
  src/drag_table.c
  src/api_flat.c
  src/beam.c
  src/bridge_sim.c
  src/bridge_modes.c
  src/bridge_run.c
  src/bridge_balance.c
  src/runner.c
  src/timeloop.c
  src/numtext.c
  src/series.c
  src/series_read.c
  src/spectral.c
  src/spectral_run.c
  src/spectral_band.c
)
if(FB_CORE_ONLY)
  set(FB_SOURCES src/status.c src/water.c src/frame.c src/geometry.c src/deck.c src/swe.c src/stats.c src/extremes.c
    src/numeric.c src/textfile.c src/motions.c src/harmonic.c src/forces.c src/hydro.c src/wamit.c src/api_flat.c)
endif()

# The vector cosines and sines (src/vmath.c) through glibc's libmvec: only that file, only with
# GCC on Linux (the declarations need __FAST_MATH__; elsewhere it is plain scalar code).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set_source_files_properties(src/vmath.c PROPERTIES COMPILE_OPTIONS
    "-O3;-ffast-math;-fopenmp-simd;-DFB_VMATH_SIMD")
endif()

# The shallow-water deck (src/swe.c): -O3's vectoriser and sqrt without errno (neither changes
# a result); its face fluxes are in four-lane vectors, built for AVX2 too and chosen at load time,
# whose inline helpers pass 32-byte vectors (-Wno-psabi: no function of another file takes one).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/swe.c PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-Wno-psabi")
endif()

# Where the library finds its data (src/datadir.c): beside itself as installed, else the source
# tree's data/ (an uninstalled build), else the install prefix's.
file(RELATIVE_PATH FB_LIB_TO_DATA "/prefix/${CMAKE_INSTALL_LIBDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/freeboard")
set_source_files_properties(src/datadir.c PROPERTIES COMPILE_DEFINITIONS
  "FB_SOURCE_DATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/data\";FB_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/freeboard\";FB_LIB_TO_DATA=\"${FB_LIB_TO_DATA}\"")

list(TRANSFORM FB_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE FB_SOURCES_ABS)

# One set of objects, two libraries: shared (freeboard) and static (freeboard_static).
add_library(freeboard_objects OBJECT ${FB_SOURCES})
target_include_directories(freeboard_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_compile_definitions(freeboard_objects PRIVATE FB_BUILDING $<$<BOOL:${FB_CORE_ONLY}>:FB_CORE_ONLY>)
target_link_libraries(freeboard_objects PRIVATE ${FB_DEPS})

add_library(freeboard SHARED $<TARGET_OBJECTS:freeboard_objects>)
add_library(freeboard_static STATIC $<TARGET_OBJECTS:freeboard_objects>)
set_target_properties(freeboard PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
set_target_properties(freeboard_static PROPERTIES OUTPUT_NAME freeboard)
foreach(lib freeboard freeboard_static)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${lib} PRIVATE ${FB_DEPS})
  target_link_libraries(${lib} PUBLIC m)
endforeach()
target_compile_definitions(freeboard_static PUBLIC FB_STATIC)
add_library(freeboard::freeboard ALIAS freeboard)
add_library(freeboard::freeboard_static ALIAS freeboard_static)

if(FB_BUILD_APPS)
  add_subdirectory(apps/freeboard)
endif()

if(FB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FB_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(FB_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installation: headers, both libraries, CMake package files and freeboard.pc.
install(DIRECTORY include/freeboard DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/freeboard/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/freeboard)
install(TARGETS freeboard freeboard_static EXPORT freeboardTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT freeboardTargets NAMESPACE freeboard:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/freeboard)
include(CMakePackageConfigHelpers)
# What freeboardConfig.cmake must find again for freeboard_static's link interface.
if(FB_CORE_ONLY)
  set(FB_CONFIG_FIND_DEPS OFF)
else()
  set(FB_CONFIG_FIND_DEPS ON)
endif()
configure_package_config_file(cmake/freeboardConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/freeboardConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/freeboard)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/freeboardConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/freeboardConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/freeboardConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/freeboard)
# Relocatable: the prefix is found from the .pc file's own place (cmake --install --prefix ...).
file(RELATIVE_PATH FB_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(cmake/freeboard.pc.in ${CMAKE_CURRENT_BINARY_DIR}/freeboard.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/freeboard.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# Frequency-domain data shipped with the library (data/hydro: pontoon53 with its source and licence).
install(DIRECTORY data/hydro DESTINATION ${CMAKE_INSTALL_DATADIR}/freeboard)
install(DIRECTORY python/freeboard DESTINATION ${FB_PYTHON_INSTALL_DIR} PATTERN "__pycache__" EXCLUDE)
