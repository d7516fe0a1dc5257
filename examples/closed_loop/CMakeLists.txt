# An outside project using the installed nmpc-sim library.
cmake_minimum_required(VERSION 3.20)
project(nmpc_sim_example_closed_loop LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(nmpc_sim 0.1 REQUIRED)
add_executable(closed_loop main.cc)
target_link_libraries(closed_loop PRIVATE nmpc_sim::nmpc_sim)
