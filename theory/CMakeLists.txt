# addedmass::theory: C_AM in closed form and by quadrature, its inverse, the drag laws.
# Depends on core only.
add_library(addedmass_theory
  src/closed_form.cpp
  src/inverse.cpp
  src/drag.cpp
  src/velocity_field.cpp
  src/quadrature.cpp
  src/work_precision.cpp
  src/response.cpp)
add_library(addedmass::theory ALIAS addedmass_theory)
set_target_properties(addedmass_theory PROPERTIES EXPORT_NAME theory OUTPUT_NAME addedmass_theory)
target_include_directories(addedmass_theory PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(addedmass_theory PUBLIC cxx_std_20)
target_link_libraries(addedmass_theory
  PUBLIC addedmass::core Boost::headers
  PRIVATE GSL::gsl tomlplusplus::tomlplusplus $<BUILD_INTERFACE:addedmass_warnings>)

install(TARGETS addedmass_theory EXPORT addedmassTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
