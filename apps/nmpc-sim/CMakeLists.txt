add_executable(nmpc-sim main.cc)
# ipopt_clock.cc replaces Ipopt's clock in this executable only (see there);
# NMPC_SIM_APP_IPOPT_CLOCK=OFF keeps libipopt's own (for the A/B benchmark
# bench/ipopt_clock_ab.py).
if(NMPC_SIM_APP_IPOPT_CLOCK)
  target_sources(nmpc-sim PRIVATE ipopt_clock.cc)
  # Ipopt's headers only: the executable does not link Ipopt, which the
  # library loads on first use (lib/nmpc_sim/solvers/ipopt_module.h). For
  # the loaded libipopt to bind these two to the executable's definitions,
  # the executable exports them (nothing else) to the dynamic symbol table.
  set_property(SOURCE ipopt_clock.cc APPEND PROPERTY INCLUDE_DIRECTORIES ${IPOPT_INCLUDE_DIRS})
  set_property(SOURCE ipopt_clock.cc APPEND PROPERTY COMPILE_OPTIONS ${IPOPT_CFLAGS_OTHER})
  target_link_options(nmpc-sim PRIVATE "LINKER:--export-dynamic-symbol=_ZN5Ipopt7CpuTimeEv"
                      "LINKER:--export-dynamic-symbol=_ZN5Ipopt7SysTimeEv")
endif()
target_link_libraries(nmpc-sim PRIVATE nmpc_sim CLI11::CLI11 fmt::fmt)
include(GNUInstallDirs)
install(TARGETS nmpc-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
