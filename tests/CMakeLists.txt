find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests, one executable per module; labels let `ctest -L unit` pick them.
function(demix_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE demix GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DEMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            DEMIX_BINARY="$<TARGET_FILE:demix_cli>")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

demix_test(test_geometry unit/test_geometry.cpp)
demix_test(test_mesh unit/test_mesh.cpp)
demix_test(test_packing unit/test_packing.cpp)
demix_test(test_metrics unit/test_metrics.cpp)
demix_test(test_dem unit/test_dem.cpp)
demix_test(test_loading unit/test_loading.cpp)
demix_test(test_elastic regression/test_elastic.cpp)
demix_test(test_io unit/test_io.cpp)
target_link_libraries(test_io PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML nlohmann_json::nlohmann_json)
demix_test(test_cli regression/test_cli.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_cli demix_cli)
