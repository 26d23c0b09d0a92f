# addedmass::model: what a run is, apart from the engine that runs it: the scene and its
# derived quantities (the contact law's parameters, lambda's calibration), the motion
# program, the settled bed's data and file, the run summary and the record formats with
# their readers. dem and lammps both build on it. Compiled with the project's portable
# flags: a scene reads, and its lambda calibrates, to the same bits in every program.
add_library(addedmass_model
  src/contact_law.cpp
  src/friction.cpp
  src/calibration.cpp
  src/scene.cpp
  src/scene_keys.cpp
  src/program.cpp
  src/grains.cpp
  src/summary.cpp
  src/records.cpp)
add_library(addedmass::model ALIAS addedmass_model)
set_target_properties(addedmass_model PROPERTIES EXPORT_NAME model OUTPUT_NAME addedmass_model)
target_include_directories(addedmass_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(addedmass_model PUBLIC cxx_std_20)
target_link_libraries(addedmass_model
  PUBLIC addedmass::core addedmass::theory nlohmann_json::nlohmann_json
  PRIVATE GSL::gsl Boost::boost tomlplusplus::tomlplusplus $<BUILD_INTERFACE:addedmass_warnings>)
install(TARGETS addedmass_model EXPORT addedmassTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
