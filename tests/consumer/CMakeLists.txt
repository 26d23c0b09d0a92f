cmake_minimum_required(VERSION 3.25)
project(addedmass_consumer LANGUAGES CXX)
# Only the theory component: found without the packages the engine and the comparison need
# (run.cmake configures this project with OpenMP, Eigen and nlohmann_json hidden).
find_package(addedmass REQUIRED COMPONENTS theory)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE addedmass::theory)
