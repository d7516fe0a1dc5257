# libFuzzer target for scenario parsing (equations plants included), validation and the --set / --grid
# overrides (clang only; configure
# with -DNMPC_SIM_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14). Builds the
# library's sources instrumented for coverage, with
# AddressSanitizer and UndefinedBehaviorSanitizer; scripts/fuzz.sh runs it.
set(NMPC_SIM_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
# Every library source, as lib/CMakeLists.txt globs them: the scenario reader
# reaches the registries, whose builders reach most of the library, and a
# hand-kept list drifts (it broke the fuzz link twice).
file(GLOB_RECURSE NMPC_SIM_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lib/nmpc_sim/*.cc)
add_executable(fuzz_scenario fuzz_scenario.cc ${NMPC_SIM_FUZZ_LIB_SOURCES})
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(fuzz_scenario PRIVATE ${NMPC_SIM_FUZZ_FLAGS})
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_scenario PRIVATE Eigen3::Eigen fmt::fmt yaml-cpp Boost::boost Threads::Threads
                      nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(fuzz_scenario PRIVATE NMPC_SIM_VERSION="${PROJECT_VERSION}")
# The Ipopt module the fuzzed validation loads (lib/nmpc_sim/solvers/ipopt_module.h),
# instrumented like the rest: Eigen allocates differently under AddressSanitizer.
add_library(fuzz_ipopt_module MODULE ${PROJECT_SOURCE_DIR}/lib/ipopt_module/ipopt_module.cc
            ${PROJECT_SOURCE_DIR}/lib/ipopt_module/linear_solver_probe.cc)
target_include_directories(fuzz_ipopt_module PRIVATE ${PROJECT_SOURCE_DIR}/lib)
# Without UBSan's vptr check, which would refer to the typeinfo of the
# library's classes that the fuzzer executable does not export.
target_compile_options(fuzz_ipopt_module PRIVATE ${NMPC_SIM_FUZZ_FLAGS} -fno-sanitize=vptr)
target_compile_definitions(fuzz_ipopt_module PRIVATE NMPC_SIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(fuzz_ipopt_module PRIVATE Eigen3::Eigen fmt::fmt PkgConfig::IPOPT)
set_target_properties(fuzz_ipopt_module PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(fuzz_scenario fuzz_ipopt_module)
set_property(SOURCE ${PROJECT_SOURCE_DIR}/lib/nmpc_sim/solvers/ipopt_module.cc TARGET_DIRECTORY fuzz_scenario
             APPEND PROPERTY COMPILE_DEFINITIONS NMPC_SIM_IPOPT_MODULE_BUILD_PATH="$<TARGET_FILE:fuzz_ipopt_module>")
