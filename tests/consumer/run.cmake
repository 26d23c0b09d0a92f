# Installs the build tree into a scratch prefix, then configures, builds and runs a
# separate project against it with find_package(addedmass).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "install failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build
                        -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                        -DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON
                        -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer computed a wrong C_AM")
endif()
# The install holds the shared data (scenes, notebooks, docs) and the man page.
foreach(f share/addedmass/scenes/paper-steady.toml share/addedmass/examples/01_theory.ipynb
          share/addedmass/docs/engine.md share/addedmass/README.md share/man/man1/addedmass.1)
  if(NOT EXISTS ${WORK_DIR}/prefix/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
# The man page documents every subcommand, not the top level only.
file(READ ${WORK_DIR}/prefix/share/man/man1/addedmass.1 man_page)
foreach(command "addedmass dem run" "addedmass compare sweep" "addedmass theory cam" "addedmass figure")
  string(FIND "${man_page}" ".SS \"${command}\"" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the man page has no section for ${command}")
  endif()
endforeach()
