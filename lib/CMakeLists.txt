# The nmpc-sim library: one concept per file, one folder per part.
include(GNUInstallDirs)
file(GLOB_RECURSE NMPC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nmpc_sim/*.cc)
add_library(nmpc_sim ${NMPC_SIM_SOURCES})
target_include_directories(nmpc_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include>)
target_compile_options(nmpc_sim PRIVATE -Wall -Wextra -Wno-deprecated-copy -Wno-class-memaccess)
target_link_libraries(nmpc_sim
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json Boost::boost ${CMAKE_DL_LIBS})
target_compile_definitions(nmpc_sim PUBLIC NMPC_SIM_VERSION="${PROJECT_VERSION}")

# The Ipopt module (nmpc_sim/solvers/ipopt_module.h): everything that calls
# Ipopt, in a shared module the library dlopen's on first use, so that a
# program that does not use Ipopt never loads Ipopt, MUMPS, BLAS, LAPACK and
# the Fortran runtime. It links Ipopt and nothing of nmpc-sim (checked by
# --no-undefined where no sanitizer runtime is left to the executable) and
# exports one symbol.
add_library(nmpc_sim_ipopt MODULE ipopt_module/ipopt_module.cc ipopt_module/linear_solver_probe.cc)
target_include_directories(nmpc_sim_ipopt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(nmpc_sim_ipopt PRIVATE -Wall -Wextra -Wno-deprecated-copy -Wno-class-memaccess)
target_compile_definitions(nmpc_sim_ipopt PRIVATE NMPC_SIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(nmpc_sim_ipopt PRIVATE Eigen3::Eigen fmt::fmt PkgConfig::IPOPT)
set_target_properties(nmpc_sim_ipopt PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(NOT NMPC_SIM_SANITIZE AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  target_link_options(nmpc_sim_ipopt PRIVATE "LINKER:--no-undefined")
else()
  # UBSan's vptr check would make the module refer to the typeinfo of the
  # library's classes (nmpc::Transcription), which the executable does not
  # export: the module would not load. The library's side keeps the check.
  target_compile_options(nmpc_sim_ipopt PRIVATE -fno-sanitize=vptr)
endif()
add_dependencies(nmpc_sim nmpc_sim_ipopt)
# Where the loader looks (ipopt_module.h); on its own source only, so that
# the other sources' compile commands (and ccache entries) stay as they are.
set_property(SOURCE nmpc_sim/solvers/ipopt_module.cc APPEND PROPERTY COMPILE_DEFINITIONS
  NMPC_SIM_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
  NMPC_SIM_IPOPT_MODULE_BUILD_PATH="$<TARGET_FILE:nmpc_sim_ipopt>"
  NMPC_SIM_IPOPT_MODULE_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/nmpc_sim/$<TARGET_FILE_NAME:nmpc_sim_ipopt>")

# Installation: the library, its headers, the Ipopt module, and a CMake
# package so that another project can find_package(nmpc_sim) and link
# nmpc_sim::nmpc_sim.
include(CMakePackageConfigHelpers)
install(TARGETS nmpc_sim EXPORT nmpc_simTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS nmpc_sim_ipopt LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/nmpc_sim)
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
