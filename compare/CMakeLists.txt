# addedmass::compare: force records to F_S, F_AM and C_AM with error bars, sweeps of runs
# cached by scene, and the paper's figures. Uses theory and dem.
add_library(addedmass_compare
  src/statistics.cpp
  src/analysis.cpp
  src/sweep.cpp
  src/plan.cpp
  src/launcher.cpp
  src/theory_figures.cpp
  src/figures.cpp
  src/presets.cpp
  src/figure_context.cpp
  src/fig2.cpp
  src/fig3.cpp
  src/fig4.cpp
  src/precision.cpp
  src/field.cpp
  src/report.cpp
  src/gnuplot.cpp)
add_library(addedmass::compare ALIAS addedmass_compare)
set_target_properties(addedmass_compare PROPERTIES EXPORT_NAME compare OUTPUT_NAME addedmass_compare)
target_include_directories(addedmass_compare PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(addedmass_compare PUBLIC cxx_std_20)
find_package(OpenMP REQUIRED)
target_link_libraries(addedmass_compare
  PUBLIC addedmass::core addedmass::theory addedmass::model addedmass::dem nlohmann_json::nlohmann_json
  PRIVATE addedmass::lammps GSL::gsl Eigen3::Eigen Boost::boost tomlplusplus::tomlplusplus
          OpenMP::OpenMP_CXX $<BUILD_INTERFACE:addedmass_warnings>)
install(TARGETS addedmass_compare EXPORT addedmassTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
