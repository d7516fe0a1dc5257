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
target_link_libraries(fuzz_scenario PRIVATE Eigen3::Eigen fmt::fmt yaml-cpp PkgConfig::IPOPT Boost::boost Threads::Threads
                      nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_scenario PRIVATE NMPC_SIM_VERSION="${PROJECT_VERSION}")
