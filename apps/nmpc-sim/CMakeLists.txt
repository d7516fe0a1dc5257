add_executable(nmpc-sim main.cc)
target_link_libraries(nmpc-sim PRIVATE nmpc_sim CLI11::CLI11 fmt::fmt)
include(GNUInstallDirs)
install(TARGETS nmpc-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
