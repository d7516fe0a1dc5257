# ipopt_clock.cc replaces Ipopt's clock in this executable only (see there).
add_executable(nmpc-sim main.cc ipopt_clock.cc)
target_link_libraries(nmpc-sim PRIVATE nmpc_sim CLI11::CLI11 fmt::fmt PkgConfig::IPOPT)
include(GNUInstallDirs)
install(TARGETS nmpc-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
