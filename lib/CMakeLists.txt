# The nmpc-sim library: one concept per file, one folder per part.
file(GLOB_RECURSE NMPC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_sim/*.cc)
add_library(nmpc_sim ${NMPC_SIM_SOURCES})
target_include_directories(nmpc_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_options(nmpc_sim PRIVATE -Wall -Wextra -Wno-deprecated-copy -Wno-class-memaccess)
target_link_libraries(nmpc_sim
  PUBLIC Eigen3::Eigen fmt::fmt
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Boost::boost PkgConfig::IPOPT)
target_compile_definitions(nmpc_sim PUBLIC NMPC_SIM_VERSION="${PROJECT_VERSION}")
