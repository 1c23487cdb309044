# The module `demix` in build/python: PYTHONPATH=build/python python3 -c "import demix".
pybind11_add_module(demix_python MODULE demix_module.cpp)
set_target_properties(demix_python PROPERTIES OUTPUT_NAME demix LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(demix_python PRIVATE demix nlohmann_json::nlohmann_json)
target_compile_definitions(demix_python PRIVATE DEMIX_VERSION="${PROJECT_VERSION}")

if(DEMIX_BUILD_TESTS)
  add_test(NAME python.pytest COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES LABELS "python" ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OMP_WAIT_POLICY=PASSIVE;DEMIX_BINARY=$<TARGET_FILE:demix_cli>")
endif()
