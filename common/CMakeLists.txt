# addedmass::common: atomic output files and figure drawing, shared by the command line
# and (later) the DEM and comparison modules.
add_library(addedmass_common src/files.cpp)
add_library(addedmass::common ALIAS addedmass_common)
set_target_properties(addedmass_common PROPERTIES EXPORT_NAME common OUTPUT_NAME addedmass_common)
target_include_directories(addedmass_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(addedmass_common PUBLIC cxx_std_20)
target_link_libraries(addedmass_common PUBLIC addedmass::core PRIVATE $<BUILD_INTERFACE:addedmass_warnings>)
install(TARGETS addedmass_common EXPORT addedmassTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
