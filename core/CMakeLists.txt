# addedmass::core: what every module shares and nothing physical: errors and the checks of
# input, checksums and seals, binary files, the seeded generator, numbers for people, the
# project's version.
# Depends on nothing else of this project.
add_library(addedmass_core
  src/error.cpp
  src/checksum.cpp
  src/binary.cpp
  src/format.cpp
  src/files.cpp
  src/version.cpp)
add_library(addedmass::core ALIAS addedmass_core)
set_target_properties(addedmass_core PROPERTIES EXPORT_NAME core OUTPUT_NAME addedmass_core)
target_include_directories(addedmass_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(addedmass_core PUBLIC cxx_std_20)
target_compile_definitions(addedmass_core PRIVATE ADDEDMASS_VERSION="${PROJECT_VERSION}")
target_link_libraries(addedmass_core PRIVATE $<BUILD_INTERFACE:addedmass_warnings>)
install(TARGETS addedmass_core EXPORT addedmassTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
