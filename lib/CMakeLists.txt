# The nmpc-sim library: one concept per file, one folder per part.
file(GLOB_RECURSE NMPC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_sim/*.cc)
add_library(nmpc_sim ${NMPC_SIM_SOURCES})
target_include_directories(nmpc_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_options(nmpc_sim PRIVATE -Wall -Wextra -Wno-deprecated-copy -Wno-class-memaccess)
target_link_libraries(nmpc_sim
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Boost::boost PkgConfig::IPOPT)
target_compile_definitions(nmpc_sim PUBLIC NMPC_SIM_VERSION="${PROJECT_VERSION}")

# Installation: the library, its headers, and a CMake package so that another
# project can find_package(nmpc_sim) and link nmpc_sim::nmpc_sim.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS nmpc_sim EXPORT nmpc_simTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_sim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(EXPORT nmpc_simTargets NAMESPACE nmpc_sim::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nmpc_sim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/nmpc_simConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/nmpc_simConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nmpc_sim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/nmpc_simConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nmpc_simConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/nmpc_simConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/nmpc_sim)
