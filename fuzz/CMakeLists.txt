# libFuzzer target for scenario parsing (equations plants included), validation and the --set / --grid
# overrides (clang only; configure
# with -DNMPC_SIM_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14). Builds only the
# sources the scenario reader needs, instrumented for coverage, with
# AddressSanitizer and UndefinedBehaviorSanitizer; scripts/fuzz.sh runs it.
set(NMPC_SIM_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
set(NMPC_SIM_LIB_DIR ${PROJECT_SOURCE_DIR}/lib/nmpc_sim)
# The controller registry (scenario/controller_registry.cc) holds each
# controller's builder (runner/controllers/), which links the controllers and
# what they build on.
file(GLOB NMPC_SIM_FUZZ_CONTROLLER_SOURCES CONFIGURE_DEPENDS
  ${NMPC_SIM_LIB_DIR}/scenario/controller_registry.cc
  ${NMPC_SIM_LIB_DIR}/runner/controllers/*.cc
  ${NMPC_SIM_LIB_DIR}/runner/scenario_objects.cc
  ${NMPC_SIM_LIB_DIR}/runner/solver_options.cc
  ${NMPC_SIM_LIB_DIR}/controllers/*.cc
  ${NMPC_SIM_LIB_DIR}/lqr/*.cc
  ${NMPC_SIM_LIB_DIR}/ocp/*.cc
  ${NMPC_SIM_LIB_DIR}/solvers/*.cc
  ${NMPC_SIM_LIB_DIR}/references/*.cc
  ${NMPC_SIM_LIB_DIR}/models/*.cc)
add_executable(fuzz_scenario
  fuzz_scenario.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_reader.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_writer.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_documenter.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_overrides.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_issue.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_specs.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_text.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_validate.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_names.cc
  ${NMPC_SIM_LIB_DIR}/io/atomic_output.cc
  ${NMPC_SIM_LIB_DIR}/io/regular_file.cc
  ${NMPC_SIM_LIB_DIR}/io/result_writers.cc
  ${NMPC_SIM_LIB_DIR}/runner/sweep.cc
  ${NMPC_SIM_LIB_DIR}/runner/sweep_sampling.cc
  ${NMPC_SIM_LIB_DIR}/runner/sweep_statistics.cc
  ${NMPC_SIM_LIB_DIR}/simulation/random_stream.cc
  ${NMPC_SIM_LIB_DIR}/models/plant_factory.cc
  ${NMPC_SIM_LIB_DIR}/models/plant_registry.cc
  ${NMPC_SIM_LIB_DIR}/simulation/disturbance.cc
  ${NMPC_SIM_LIB_DIR}/scenario/loop_validate.cc
  ${NMPC_SIM_LIB_DIR}/models/equations_plant.cc
  ${NMPC_SIM_LIB_DIR}/scenario/scenario_plant.cc
  ${NMPC_SIM_LIB_DIR}/expr/parser.cc
  ${NMPC_SIM_LIB_DIR}/expr/compiled.cc
  ${NMPC_SIM_LIB_DIR}/references/table_reference.cc
  ${NMPC_SIM_LIB_DIR}/references/reference.cc
  ${NMPC_SIM_LIB_DIR}/ocp/path_constraints.cc
  ${NMPC_SIM_LIB_DIR}/ocp/transcription_registry.cc
  # the registry's factories: the transcriptions themselves
  ${NMPC_SIM_LIB_DIR}/ocp/direct_shooting.cc
  ${NMPC_SIM_LIB_DIR}/ocp/direct_transcription.cc
  ${NMPC_SIM_LIB_DIR}/ocp/hermite_simpson.cc
  ${NMPC_SIM_LIB_DIR}/ocp/optimal_control_problem.cc
  ${NMPC_SIM_LIB_DIR}/ocp/transcription.cc
  ${NMPC_SIM_LIB_DIR}/ocp/rk4_step.cc
  ${NMPC_SIM_LIB_DIR}/ocp/interval_workers.cc
  ${NMPC_SIM_LIB_DIR}/ocp/path_rows.cc
  ${NMPC_SIM_LIB_DIR}/ocp/sparsity_pattern.cc
  ${NMPC_SIM_LIB_DIR}/solvers/ipopt_options.cc
  ${NMPC_SIM_LIB_DIR}/solvers/linear_solver_probe.cc
  ${NMPC_SIM_FUZZ_CONTROLLER_SOURCES})
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(fuzz_scenario PRIVATE ${NMPC_SIM_FUZZ_FLAGS})
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_scenario PRIVATE Eigen3::Eigen fmt::fmt yaml-cpp PkgConfig::IPOPT
                      nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_scenario PRIVATE NMPC_SIM_VERSION="${PROJECT_VERSION}")
