find_package(GTest REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(GoogleTest)
add_executable(granfv_unit unit/test_stability.cpp unit/test_chute.cpp unit/test_mesh.cpp unit/test_model.cpp unit/test_model_properties.cpp unit/test_scene.cpp unit/test_mixture.cpp unit/test_obstacles.cpp unit/test_exact.cpp unit/test_loads.cpp unit/test_basal_laws.cpp unit/test_partition.cpp unit/test_decomposition.cpp unit/test_terrain.cpp unit/test_terrain_flow.cpp unit/test_boundaries.cpp)
target_link_libraries(granfv_unit PRIVATE granfv_core GTest::gtest_main Eigen3::Eigen)
target_compile_definitions(granfv_unit PRIVATE GRANFV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(granfv_unit PROPERTIES LABELS unit ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)

add_executable(granfv_verification verification/test_consistency.cpp verification/test_gate.cpp verification/test_dry_cases.cpp verification/test_chute_runs.cpp verification/test_restart.cpp verification/test_mixture_cases.cpp verification/test_wet_scenes.cpp verification/test_determinism.cpp verification/test_exact_cases.cpp verification/test_local_steps.cpp)
target_link_libraries(granfv_verification PRIVATE granfv_core GTest::gtest_main)
target_compile_definitions(granfv_verification PRIVATE GRANFV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(granfv_verification PROPERTIES LABELS verification ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)

add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS unit)
add_test(NAME cli_interrupt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_interrupt.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_interrupt PROPERTIES LABELS unit)
add_test(NAME active_set_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_active_set_demo.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(active_set_demo PROPERTIES LABELS verification)
add_test(NAME hazard_maps COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hazard_maps.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(hazard_maps PROPERTIES LABELS unit)
add_test(NAME terrain_run COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_terrain.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(terrain_run PROPERTIES LABELS unit)
add_test(NAME sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(sweep PROPERTIES LABELS unit)
# Distributed runs: the serial bits on 1-4 ranks, restart across rank counts, failure, SIGTERM
if(GRANFV_MPI)
  add_test(NAME mpi_identity COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_mpi.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
  set_tests_properties(mpi_identity PROPERTIES LABELS unit)
endif()
add_test(NAME bad_inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run_corpus.sh $<TARGET_FILE:granfv>)
set_tests_properties(bad_inputs PROPERTIES LABELS unit)

# The hostile corpus (docs/robustness.md) and a disk that fills mid-run (skipped without mount rights)
add_test(NAME hostile COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile.py $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(hostile PROPERTIES LABELS unit)
add_test(NAME full_disk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile/full_disk.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR}
         ${GRANFV_MPI})
set_tests_properties(full_disk PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# docs/extending.md's table of the [model] keys against the declarations (granfv keys)
add_test(NAME keys_table COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/keys_table.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(keys_table PROPERTIES LABELS unit)

# The code's shape: file, function and class sizes, model names, layers, citations against
# docs/extending.md's table of exceptions (tools/structure)
add_test(NAME structure COMMAND ${CMAKE_SOURCE_DIR}/tools/structure)
set_tests_properties(structure PROPERTIES LABELS unit)

# The Darmstadt chute written as a DEM and run as a terrain scene gives the chute scene's fronts,
# rears and widths within one cell (docs/terrain.md, "The chute as a DEM"; coarse meshes)
add_test(NAME chute_as_terrain COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/chute_as_terrain.py
         --granfv $<TARGET_FILE:granfv> --work ${CMAKE_CURRENT_BINARY_DIR}/chute_as_terrain --size 0.012
         --chute-sizes 0.024,0.008 --threads 1 --tolerance 0.024)
set_tests_properties(chute_as_terrain PROPERTIES LABELS verification)
# and with the dam as DEM relief: within one coarse chute cell too (the pressure turned with the
# cells' mean c² sent the front 534 mm ahead)
add_test(NAME chute_as_terrain_dam COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/chute_as_terrain.py --dam
         --granfv $<TARGET_FILE:granfv> --work ${CMAKE_CURRENT_BINARY_DIR}/chute_as_terrain_dam --size 0.012
         --chute-sizes 0.024,0.008 --threads 1 --tolerance 0.024)
set_tests_properties(chute_as_terrain_dam PROPERTIES LABELS verification)

# Every shipped scene, shortened, against stored norms (tests/regression/regression.py states the policy)
add_test(NAME regression COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/regression.py $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(regression PROPERTIES LABELS regression)
# The x86-64-v2 build (no FMA, no AVX) against this one (native): every shipped scene's
# checkpoint byte for byte
add_test(NAME same_bits_across_isas COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/isa/same_bits_across_isas.sh ${CMAKE_SOURCE_DIR}
         ${CMAKE_BINARY_DIR} $<TARGET_FILE:granfv>)
set_tests_properties(same_bits_across_isas PROPERTIES LABELS regression TIMEOUT 1500)

# Fuzz targets (clang's libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++ -DGRANFV_FUZZ=ON; run by tools/fuzz
if(GRANFV_FUZZ)
  # only the readers under test (a short sanitizer build): scene, mesh validation, checkpoint
  add_library(granfv_readers STATIC
    ${CMAKE_SOURCE_DIR}/src/io/scene.cpp ${CMAKE_SOURCE_DIR}/src/io/scene_overrides.cpp ${CMAKE_SOURCE_DIR}/src/io/scene_terrain.cpp
    ${CMAKE_SOURCE_DIR}/src/io/checkpoint.cpp
    ${CMAKE_SOURCE_DIR}/src/scheme/options.cpp ${CMAKE_SOURCE_DIR}/src/common/files.cpp
    ${CMAKE_SOURCE_DIR}/src/common/interrupt.cpp ${CMAKE_SOURCE_DIR}/src/mesh/mesh.cpp
    ${CMAKE_SOURCE_DIR}/src/mesh/mesh_process.cpp ${CMAKE_SOURCE_DIR}/src/mesh/geo_guard.cpp
    ${CMAKE_SOURCE_DIR}/src/scheme/boundaries.cpp)
  target_include_directories(granfv_readers PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(granfv_readers PUBLIC tomlplusplus::tomlplusplus)
  foreach(target fuzz_scene fuzz_mesh fuzz_checkpoint)
    add_executable(${target} fuzz/${target}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${target} PRIVATE granfv_readers)
    target_compile_definitions(${target} PRIVATE GRANFV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
endif()

# The stress suite (docs/stability.md): reduced sizes in CI; GRANFV_STRESS_FULL=1 (tools/stress) runs the scenes as shipped
add_executable(granfv_stress stress/test_stress.cpp)
target_link_libraries(granfv_stress PRIVATE granfv_core GTest::gtest_main)
target_compile_definitions(granfv_stress PRIVATE GRANFV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(granfv_stress PROPERTIES LABELS stress ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
