cmake_minimum_required(VERSION 3.22)
project(granfv LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# errno is never read: square roots compile to the instruction alone (no check and library call for
# a negative argument)
add_compile_options(-fno-math-errno)
# the vector types (common/batch.hpp) pass between functions built with the same flags: GCC's note
# that their calling convention depends on the instruction set (without -march=native) is moot
add_compile_options(-Wno-psabi)
# No multiply-add is fused unless the source says so: GCC's default for gnu++20
# (-ffp-contract=fast) fuses a * b + c where the instruction set has FMA and the surrounding code
# lets it, so a result's last bits would depend on the vector width (AVX-512 or AVX2 batches), on
# the instruction set (x86-64-v2 has no FMA) and on where a line sits in a function. Without it
# every build gives one set of bits, and a refactor that gives other bits changed the arithmetic
# (tools/same_bits; docs/performance.md, "The same bits on every CPU")
add_compile_options(-ffp-contract=off)

option(GRANFV_OPENMP "Build with OpenMP" ON)
option(GRANFV_MPI "Build with MPI: distributed runs under mpirun (docs/distributed.md)" ON)
option(GRANFV_TESTS "Build the GoogleTest suite" ON)
option(GRANFV_NATIVE "Tune for this machine's CPU (-march=native)" ON)
option(GRANFV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANFV_FUZZ "Build the libFuzzer targets (needs clang++)" OFF)
if(GRANFV_SANITIZE OR GRANFV_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
find_package(Gmsh REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc IOXML)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)  # the stop signals' thread (common/interrupt.cpp)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # the stability analysis (verification/stability.cpp)
find_package(GDAL CONFIG REQUIRED)  # real terrain: DEMs, GIS vector files, GeoTIFF maps (src/terrain/)
if(GRANFV_OPENMP)
  find_package(OpenMP REQUIRED)
endif()
if(GRANFV_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

add_library(granfv_core
  src/common/files.cpp
  src/common/interrupt.cpp
  src/chute/profile.cpp
  src/mesh/mesh.cpp
  src/mesh/gmsh_io.cpp
  src/mesh/geo_guard.cpp
  src/mesh/mesh_process.cpp
  src/mesh/partition.cpp
  src/scheme/options.cpp
  src/solver/active_set.cpp
  src/scheme/boundaries.cpp
  src/solver/solver.cpp
  src/solver/geometry.cpp
  src/solver/reconstruct.cpp
  src/solver/fluxes.cpp
  src/solver/update.cpp
  src/solver/budget.cpp
  src/solver/local_steps.cpp
  src/solver/decomposition.cpp
  src/solver/halo.cpp
  src/solver/terrain.cpp
  src/parallel/ranks.cpp
  src/io/scene.cpp
  src/io/scene_overrides.cpp
  src/io/scene_terrain.cpp
  src/io/vtu.cpp
  src/io/checkpoint.cpp
  src/app/simulation.cpp
  src/app/scene_setup.cpp
  src/app/initial_state.cpp
  src/app/sweep.cpp
  src/app/terrain_maps.cpp
  src/verification/exact.cpp
  src/verification/cases.cpp
  src/verification/consistency.cpp
  src/verification/stability.cpp
  src/terrain/gdal_session.cpp
  src/terrain/raster.cpp
  src/terrain/vector_file.cpp
  src/terrain/aimec.cpp
  src/terrain/site.cpp
  src/terrain/rasterize.cpp
  src/app/aimec_command.cpp
  src/app/commands.cpp
  src/app/terrain_command.cpp)
target_include_directories(granfv_core PUBLIC src)
# the sweep makes its chart with the source tree's tools/sweep_chart.py
set_source_files_properties(src/app/sweep.cpp PROPERTIES COMPILE_DEFINITIONS GRANFV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(granfv_core PRIVATE -Wall -Wextra)
if(GRANFV_NATIVE)
  target_compile_options(granfv_core PUBLIC -march=native)
endif()
# METIS (libmetis-dev ships no CMake package): the mesh's k-way partitions (mesh/partition.hpp)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
target_include_directories(granfv_core PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(granfv_core PUBLIC Gmsh::Gmsh ${VTK_LIBRARIES} tomlplusplus::tomlplusplus ${METIS_LIBRARY} Eigen3::Eigen Threads::Threads GDAL::GDAL)
if(GRANFV_OPENMP)
  target_link_libraries(granfv_core PUBLIC OpenMP::OpenMP_CXX)
endif()
if(GRANFV_MPI)
  target_link_libraries(granfv_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(granfv_core PUBLIC GRANFV_MPI)
endif()

add_executable(granfv src/app/main.cpp)
target_link_libraries(granfv PRIVATE granfv_core CLI11::CLI11)

if(GRANFV_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
