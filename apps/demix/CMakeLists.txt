add_executable(demix_cli main.cpp common.cpp cmd_pack.cpp cmd_run.cpp cmd_calibrate.cpp)
set_target_properties(demix_cli PROPERTIES OUTPUT_NAME demix RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(demix_cli PRIVATE DEMIX_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
                                             DEMIX_VERSION="${PROJECT_VERSION}")
target_link_libraries(demix_cli PRIVATE demix CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
