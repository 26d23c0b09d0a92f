# The `addedmass` command line: a thin layer over the libraries.
add_executable(addedmass main.cpp theory_cli.cpp dem_cli.cpp compare_cli.cpp)
target_link_libraries(addedmass PRIVATE addedmass::theory addedmass::dem addedmass::compare addedmass::lammps CLI11::CLI11
                      nlohmann_json::nlohmann_json addedmass_warnings)
install(TARGETS addedmass EXPORT addedmassTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The man page, from the program's own --help (Debian's help2man), where help2man is found:
# the top level's, then every subcommand's in a COMMANDS section (man_commands.sh).
find_program(ADDEDMASS_HELP2MAN help2man)
if(ADDEDMASS_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_commands.sh $<TARGET_FILE:addedmass> ${CMAKE_CURRENT_BINARY_DIR}/commands.h2m
    COMMAND ${ADDEDMASS_HELP2MAN} --no-info --no-discard-stderr
            --name "the added-mass force in dry granular matter: theory, DEM and comparison"
            --include ${CMAKE_CURRENT_BINARY_DIR}/commands.h2m
            --output ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1 $<TARGET_FILE:addedmass>
    DEPENDS addedmass man_commands.sh VERBATIM)
  add_custom_target(addedmass_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/addedmass.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
