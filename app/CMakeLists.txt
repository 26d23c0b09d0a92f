# The `addedmass` command line: a thin layer over the libraries.
add_executable(addedmass main.cpp theory_cli.cpp dem_cli.cpp compare_cli.cpp)
target_compile_definitions(addedmass PRIVATE ADDEDMASS_VERSION="${PROJECT_VERSION}")
target_link_libraries(addedmass PRIVATE addedmass::theory addedmass::dem addedmass::compare addedmass::lammps addedmass::common CLI11::CLI11
                      nlohmann_json::nlohmann_json addedmass_warnings)
install(TARGETS addedmass EXPORT addedmassTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The man page, from the program's own --help (Debian's help2man), where help2man is found.
find_program(ADDEDMASS_HELP2MAN help2man)
if(ADDEDMASS_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1
    COMMAND ${ADDEDMASS_HELP2MAN} --no-info --no-discard-stderr
            --name "the added-mass force in dry granular matter: theory, DEM and comparison"
            --output ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1 $<TARGET_FILE:addedmass>
    DEPENDS addedmass VERBATIM)
  add_custom_target(addedmass_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
