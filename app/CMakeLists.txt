# The `addedmass` command line: a thin layer over the libraries.
add_executable(addedmass main.cpp theory_cli.cpp dem_cli.cpp compare_cli.cpp)
target_compile_definitions(addedmass PRIVATE ADDEDMASS_VERSION="${PROJECT_VERSION}")
target_link_libraries(addedmass PRIVATE addedmass::theory addedmass::dem addedmass::compare addedmass::lammps addedmass::common CLI11::CLI11
                      nlohmann_json::nlohmann_json addedmass_warnings)
install(TARGETS addedmass EXPORT addedmassTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
