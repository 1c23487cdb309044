find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per module; `ctest -L unit` or `ctest -L regression` picks a tier.
function(demix_test name)
  add_executable(${name} ${ARGN})
  set(label unit)
  if(ARGN MATCHES "^regression/")
    set(label regression)
  endif()
  target_link_libraries(${name} PRIVATE demix GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE DEMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            DEMIX_BINARY="$<TARGET_FILE:demix_cli>")
  # ctest runs two tests at once on two cores: OpenMP threads that spin
  # while they wait would then steal each other's cores.
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE"
                       DISCOVERY_TIMEOUT 60)
endfunction()

demix_test(test_geometry unit/test_geometry.cpp)
demix_test(test_mesh unit/test_mesh.cpp)
demix_test(test_packing unit/test_packing.cpp)
demix_test(test_metrics unit/test_metrics.cpp)
demix_test(test_dem unit/test_dem.cpp)
demix_test(test_loading unit/test_loading.cpp)
demix_test(test_fracture unit/test_fracture.cpp)
demix_test(test_fem unit/test_fem.cpp)
demix_test(test_coupling unit/test_coupling.cpp)
demix_test(test_elastic regression/test_elastic.cpp)
demix_test(test_strength regression/test_strength.cpp)
demix_test(test_io unit/test_io.cpp)
target_link_libraries(test_io PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML nlohmann_json::nlohmann_json)
demix_test(test_cli regression/test_cli.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_cli demix_cli)
demix_test(test_reliability regression/test_reliability.cpp)
target_link_libraries(test_reliability PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_reliability demix_cli)
