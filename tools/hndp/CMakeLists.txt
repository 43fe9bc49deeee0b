# One CLI, subcommands registered by the cmd_*.cpp files (one file per command group).
file(GLOB HNDP_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(hndp main.cpp cli.cpp ${HNDP_CLI_COMMANDS})
hndp_target_defaults(hndp)
target_include_directories(hndp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hndp PRIVATE hndp::trainer hndp::rl_driver hndp::deploy hndp::io CLI11::CLI11
                                   nlohmann_json::nlohmann_json)
install(TARGETS hndp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
