# addedmass::lammps: a scene as a LAMMPS input deck (the same physics, for clusters and
# as a second opinion on dem/), and LAMMPS's force records read back. Uses model, not
# the engine.
add_library(addedmass_lammps src/binning.cpp src/writer.cpp src/pour3d.cpp src/readers.cpp)
add_library(addedmass::lammps ALIAS addedmass_lammps)
set_target_properties(addedmass_lammps PROPERTIES EXPORT_NAME lammps OUTPUT_NAME addedmass_lammps)
target_include_directories(addedmass_lammps PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(addedmass_lammps PUBLIC cxx_std_20)
target_link_libraries(addedmass_lammps
  PUBLIC addedmass::core addedmass::model
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:addedmass_warnings>)
install(TARGETS addedmass_lammps EXPORT addedmassTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
