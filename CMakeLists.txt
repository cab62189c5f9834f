cmake_minimum_required(VERSION 3.16)
project(freeboard VERSION 0.2.0 LANGUAGES C)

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
  # NetCDF-4 for the time series (src/io/series.c) and the sweep's results.nc.
  pkg_check_modules(FB_NETCDF REQUIRED IMPORTED_TARGET netcdf)
  # LAPACK for the beam model's band factorisation and eigen-solve (src/structure/beam.c).
  find_package(LAPACK REQUIRED)
  # Threads: the series writer's background thread (src/io/series.c).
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

# The library in layers (docs/architecture.md, "Layers"): the sources of each in src/<layer>/,
# one object library each, which sees the private headers of its own layer and of the layers
# below it only (FB_LAYER_BELOW_<layer>); tests/tools/check_layers.py checks every include,
# public headers too (test `layers`).
set(FB_LAYERS core stats structure physics solve io run api)
set(FB_LAYER_BELOW_core )
set(FB_LAYER_BELOW_stats core)
set(FB_LAYER_BELOW_structure core)
set(FB_LAYER_BELOW_physics core stats)
set(FB_LAYER_BELOW_solve core stats structure physics)
set(FB_LAYER_BELOW_io core stats structure physics solve)
set(FB_LAYER_BELOW_run core stats structure physics solve io)
set(FB_LAYER_BELOW_api core stats structure physics solve io run)
set(FB_SOURCES_core
  src/core/status.c
  src/core/frame.c
  src/core/water.c
  src/core/numeric.c
  src/core/rng.c
  src/core/vmath.c
  src/core/range.c
)
set(FB_SOURCES_stats
  src/stats/stats.c
  src/stats/extremes.c
  src/stats/harmonic.c
  src/stats/welch.c
)
set(FB_SOURCES_structure
  src/structure/beam.c
  src/structure/beam_section.c
  src/structure/beam_element.c
  src/structure/beam_band.c
  src/structure/beam_modes.c
  src/structure/bridge.c
)
set(FB_SOURCES_physics
  src/physics/geometry.c
  src/physics/deck.c
  src/physics/swe.c
  src/physics/waves.c
  src/physics/waves_spectrum.c
  src/physics/wave_field.c
  src/physics/hydro.c
  src/physics/radiation_ss.c
  src/physics/coefficient_table.c
)
set(FB_SOURCES_solve
  src/solve/sim.c
  src/solve/sim_memory.c
  src/solve/sim_step.c
  src/solve/sim_deck.c
  src/solve/forcing.c
  src/solve/bridge_sim.c
  src/solve/bridge_step.c
  src/solve/bridge_station.c
  src/solve/bridge_mass.c
  src/solve/bridge_modes.c
)
set(FB_SOURCES_io
  src/io/textfile.c
  src/io/numtext.c
  src/io/yamltree.c
  src/io/case.c
  src/io/case_bridge.c
  src/io/case_check.c
  src/io/case_read.c
  src/io/case_schema.c
  src/io/case_set.c
  src/io/case_special.c
  src/io/case_words.c
  src/io/case_write.c
  src/io/datadir.c
  src/io/wamit.c
  src/io/forces.c
  src/io/motions.c
  src/io/coefficients.c
  src/io/drag_table.c
  src/io/series.c
  src/io/series_read.c
  src/io/atomic.c
  src/io/waves_io.c
)
set(FB_SOURCES_run
  src/run/run.c
  src/run/runstats.c
  src/run/summary_json.c
  src/run/bridge_run.c
  src/run/bridge_balance.c
  src/run/runner.c
  src/run/timeloop.c
  src/run/sweep.c
  src/run/spectral.c
  src/run/spectral_band.c
  src/run/spectral_run.c
)
set(FB_SOURCES_api
  src/api/api_flat.c
)
# What a core-only build (no YAML, NetCDF, LAPACK, FFTW: the Windows cross-build) compiles.
set(FB_CORE_ONLY_SOURCES status water frame geometry deck swe stats extremes numeric textfile
  motions harmonic forces hydro wamit coefficient_table range api_flat)
set(FB_SOURCES "")
set(FB_PRIVATE_INCLUDE_DIRS "")
foreach(layer ${FB_LAYERS})
  if(FB_CORE_ONLY)
    set(kept "")
    foreach(file ${FB_SOURCES_${layer}})
      get_filename_component(stem ${file} NAME_WE)
      if(stem IN_LIST FB_CORE_ONLY_SOURCES)
        list(APPEND kept ${file})
      endif()
    endforeach()
    set(FB_SOURCES_${layer} ${kept})
  endif()
  list(APPEND FB_SOURCES ${FB_SOURCES_${layer}})
  list(APPEND FB_PRIVATE_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer})
endforeach()

# The vector cosines and sines (src/core/vmath.c) through glibc's libmvec: only that file, only with
# GCC on Linux (the declarations need __FAST_MATH__; elsewhere it is plain scalar code).
if(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  set_source_files_properties(src/core/vmath.c PROPERTIES COMPILE_OPTIONS
    "-O3;-ffast-math;-fopenmp-simd;-DFB_VMATH_SIMD")
endif()

# The shallow-water deck (src/physics/swe.c): -O3's vectoriser and sqrt without errno (neither changes
# a result); its face fluxes are in four-lane vectors, built for AVX2 too and chosen at load time,
# whose inline helpers pass 32-byte vectors (-Wno-psabi: no function of another file takes one).
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/physics/swe.c PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-Wno-psabi")
endif()

# Where the library finds its data (src/io/datadir.c): beside itself as installed, else the source
# tree's data/ (an uninstalled build), else the install prefix's.
file(RELATIVE_PATH FB_LIB_TO_DATA "/prefix/${CMAKE_INSTALL_LIBDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/freeboard")
set_source_files_properties(src/io/datadir.c PROPERTIES COMPILE_DEFINITIONS
  "FB_SOURCE_DATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/data\";FB_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/freeboard\";FB_LIB_TO_DATA=\"${FB_LIB_TO_DATA}\"")

list(TRANSFORM FB_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE FB_SOURCES_ABS)

# One object library per layer, one set of objects for two libraries: shared (freeboard) and
# static (freeboard_static).
set(FB_OBJECTS "")
foreach(layer ${FB_LAYERS})
  if(NOT FB_SOURCES_${layer})
    continue()
  endif()
  add_library(freeboard_${layer} OBJECT ${FB_SOURCES_${layer}})
  target_include_directories(freeboard_${layer} PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
    ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer})
  foreach(below ${FB_LAYER_BELOW_${layer}})
    target_include_directories(freeboard_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/${below})
  endforeach()
  target_compile_definitions(freeboard_${layer} PRIVATE FB_BUILDING $<$<BOOL:${FB_CORE_ONLY}>:FB_CORE_ONLY>)
  target_link_libraries(freeboard_${layer} PRIVATE ${FB_DEPS})
  list(APPEND FB_OBJECTS $<TARGET_OBJECTS:freeboard_${layer}>)
endforeach()

add_library(freeboard SHARED ${FB_OBJECTS})
add_library(freeboard_static STATIC ${FB_OBJECTS})
# The soname: the major version, and while it is 0 the minor one too (an 0.x release may change
# the ABI: 0.2 renamed and moved public functions, docs/architecture.md "Public headers").
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(FB_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(FB_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(freeboard PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${FB_SOVERSION})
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
