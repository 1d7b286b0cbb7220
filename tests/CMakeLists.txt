find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(granfv_unit unit/test_chute.cpp unit/test_mesh.cpp unit/test_model.cpp unit/test_scene.cpp)
target_link_libraries(granfv_unit PRIVATE granfv_core GTest::gtest_main)
target_compile_definitions(granfv_unit PRIVATE GRANFV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(granfv_unit PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(granfv_verification verification/test_dry_cases.cpp verification/test_chute_runs.cpp)
target_link_libraries(granfv_verification PRIVATE granfv_core GTest::gtest_main)
target_compile_definitions(granfv_verification PRIVATE GRANFV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(granfv_verification PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:granfv> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS unit)
