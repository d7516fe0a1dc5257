add_executable(nmpc-sim main.cc)
# ipopt_clock.cc replaces Ipopt's clock in this executable only (see there);
# NMPC_SIM_APP_IPOPT_CLOCK=OFF keeps libipopt's own (for the A/B benchmark
# bench/ipopt_clock_ab.py).
if(NMPC_SIM_APP_IPOPT_CLOCK)
  target_sources(nmpc-sim PRIVATE ipopt_clock.cc)
endif()
target_link_libraries(nmpc-sim PRIVATE nmpc_sim CLI11::CLI11 fmt::fmt PkgConfig::IPOPT)
include(GNUInstallDirs)
install(TARGETS nmpc-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
