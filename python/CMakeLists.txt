# The Python package `addedmass`: the compiled addedmass._core (pybind11) over the libraries,
# and the Python modules beside it. Built into BUILD/python/addedmass, so that
# PYTHONPATH=BUILD/python imports it from the build tree; installed where Debian's python3
# finds it.
# NO_EXTRAS: no link-time optimisation of the one binding file against libraries built
# without it (a serial LTO pass that only costs CI time).
pybind11_add_module(addedmass_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(addedmass_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/addedmass)
find_package(OpenMP REQUIRED)
target_link_libraries(addedmass_python PRIVATE addedmass::compare addedmass::dem addedmass::model addedmass::theory addedmass::core OpenMP::OpenMP_CXX)

# The modules, and the compiled module's type stub (_core.pyi).
file(GLOB ADDEDMASS_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/addedmass/*.py ${CMAKE_CURRENT_SOURCE_DIR}/addedmass/*.pyi)
set(copied)
foreach(source ${ADDEDMASS_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/addedmass/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${CMAKE_BINARY_DIR}/python/addedmass/${name}
                     DEPENDS ${source})
  list(APPEND copied ${CMAKE_BINARY_DIR}/python/addedmass/${name})
endforeach()
add_custom_target(addedmass_python_sources ALL DEPENDS ${copied})

# Debian's python3 looks in lib/python3/dist-packages under /usr and in
# lib/python3.X/dist-packages under /usr/local.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(default_dir lib/python3/dist-packages)
else()
  set(default_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(ADDEDMASS_PYTHON_INSTALL_DIR ${default_dir} CACHE STRING "where the Python package is installed, under the prefix")
install(TARGETS addedmass_python LIBRARY DESTINATION ${ADDEDMASS_PYTHON_INSTALL_DIR}/addedmass COMPONENT python)
install(FILES ${ADDEDMASS_PYTHON_SOURCES} DESTINATION ${ADDEDMASS_PYTHON_INSTALL_DIR}/addedmass COMPONENT python)

if(ADDEDMASS_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS unit
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ADDEDMASS_SOURCE_DIR=${CMAKE_SOURCE_DIR};ADDEDMASS_EXECUTABLE=$<TARGET_FILE:addedmass>")
endif()
