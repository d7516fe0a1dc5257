find_package(Catch2 2 REQUIRED)
include(Catch)
file(GLOB NMPC_SIM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
add_executable(nmpc_sim_tests test_main.cc ${NMPC_SIM_UNIT_TESTS})
# libipopt itself too (the library loads it only on first use): the test of
# Ipopt's own clock (test_ipopt_solver.cc) calls it directly.
target_link_libraries(nmpc_sim_tests PRIVATE nmpc_sim Catch2::Catch2 yaml-cpp nlohmann_json::nlohmann_json
                      ${IPOPT_LINK_LIBRARIES})
target_compile_definitions(nmpc_sim_tests PRIVATE
  NMPC_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NMPC_SIM_BINARY="$<TARGET_FILE:nmpc-sim>")
add_dependencies(nmpc_sim_tests nmpc-sim)
catch_discover_tests(nmpc_sim_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The registries' acceptance test (registry_dummies/test_registry_dummies.cc):
# a dummy plant and a dummy transcription, registered by this program only,
# run through the generic tests that enumerate the registries.
add_executable(nmpc_sim_registry_dummies test_main.cc registry_dummies/test_registry_dummies.cc
  unit/test_models.cc unit/test_lqr.cc unit/test_transcriptions.cc)
target_link_libraries(nmpc_sim_registry_dummies PRIVATE nmpc_sim Catch2::Catch2 yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(nmpc_sim_registry_dummies PRIVATE
  NMPC_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NMPC_SIM_BINARY="$<TARGET_FILE:nmpc-sim>")
add_test(NAME registry.dummies COMMAND nmpc_sim_registry_dummies "[dummies],[models],[lqr],[ocp]"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(registry.dummies PROPERTIES TIMEOUT 900)

# Plots and animations of every shipped scenario (scripts/plot_all.sh,
# scripts/plot.py): the files exist and are valid PNG / self-contained HTML.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME plots.all_scenarios
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plots/test_plots.sh $<TARGET_FILE:nmpc-sim>)
  set_tests_properties(plots.all_scenarios PROPERTIES
    TIMEOUT 1200
    ENVIRONMENT "PYTHON=${Python3_EXECUTABLE}")
endif()

# The CI horizon sweep: N = 5, 10, 20, 40 of the Hermite-Simpson quadcopter, -j 2.
add_test(NAME sweep.horizons
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/sweep_horizons.sh ${CMAKE_CURRENT_BINARY_DIR}/sweep_horizons)
set_tests_properties(sweep.horizons PROPERTIES ENVIRONMENT "NMPC_SIM=$<TARGET_FILE:nmpc-sim>" TIMEOUT 900)

# cmake --install, then an outside project (examples/closed_loop) built with find_package(nmpc_sim).
add_test(NAME install.find_package_example
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/test_install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.find_package_example PROPERTIES TIMEOUT 900)

# Hostile inputs from the outside (scripts/check_hostile_inputs.sh): the bad
# and fuzz corpora and command-line cases under a 2 GiB address-space limit and
# a 20 s timeout each; one line per case with its exit code. Not in the
# sanitizer build: AddressSanitizer reserves terabytes of shadow address space
# (it aborts under `ulimit -v`) and runs several times slower, so both limits
# would measure the sanitizer, not nmpc-sim; the corpus itself still runs
# there through the unit tests.
if(NOT NMPC_SIM_SANITIZE)
  add_test(NAME cli.hostile_inputs
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_hostile_inputs.sh $<TARGET_FILE:nmpc-sim>
                   ${CMAKE_CURRENT_BINARY_DIR}/hostile_inputs)
  set_tests_properties(cli.hostile_inputs PROPERTIES TIMEOUT 300)
endif()
