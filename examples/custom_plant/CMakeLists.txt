# A compiled plant of one's own, registered with the installed nmpc-sim
# library and run from a scenario: examples/custom_plant/README.md.
cmake_minimum_required(VERSION 3.20)
project(nmpc_sim_example_custom_plant LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(nmpc_sim 0.1 REQUIRED)
add_executable(custom_plant main.cc)
target_link_libraries(custom_plant PRIVATE nmpc_sim::nmpc_sim)
