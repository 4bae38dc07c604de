cmake_minimum_required(VERSION 3.16)
project(raycross VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAYCROSS_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RAYCROSS_TESTS "Build the GoogleTest suite" ON)
option(RAYCROSS_FUZZ "Build the libFuzzer target of the input loaders (tb/fuzz, clang only)" OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc)
find_package(glm REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Boost REQUIRED)

# Warnings and sanitizers travel with the targets, not through global flags.
add_library(raycross_options INTERFACE)
target_compile_options(raycross_options INTERFACE -Wall -Wextra)
# The datapath must not fuse a*b+c: the modelled hardware rounds after every multiply and add.
target_compile_options(raycross_options INTERFACE -ffp-contract=off)
target_compile_definitions(raycross_options INTERFACE SC_INCLUDE_FX
                           RAYCROSS_VERSION="${PROJECT_VERSION}")
if(RAYCROSS_SANITIZE)
  target_compile_options(raycross_options INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(raycross_options INTERFACE -fsanitize=address,undefined)
endif()

# Kernel-free part: scene and config loading, the blocks' arithmetic, the reference model.
add_library(raycross_core STATIC
  sc_models/yaml_input.cpp
  sc_models/builtin_prototypes.cpp
  sc_models/scene.cpp
  sc_models/config.cpp
  sc_models/rom_core.cpp
  sc_models/reference.cpp
  sc_models/timing.cpp
  sc_models/bottleneck.cpp
  sc_models/number_format.cpp
  sc_models/divider_core.cpp
  sc_models/exact_reference.cpp
  sc_models/error_metrics.cpp
  sc_models/elaboration.cpp
  sc_models/resources.cpp
)
target_include_directories(raycross_core PUBLIC ${PROJECT_SOURCE_DIR}/sc_models)
target_link_libraries(raycross_core PUBLIC raycross_options glm::glm yaml-cpp
                      nlohmann_json::nlohmann_json PkgConfig::SystemC Boost::headers)

# SystemC modules and the run driver.
add_library(raycross_sc STATIC
  sc_models/tracing.cpp
  sc_models/rom.cpp
  sc_models/mtr2.cpp
  sc_models/cr.cpp
  sc_models/lane.cpp
  sc_models/distributor.cpp
  sc_models/comparator.cpp
  sc_models/cross.cpp
  sc_models/top.cpp
  sc_models/fast_engine.cpp
  sc_models/run.cpp
  sc_models/sweep.cpp
  sc_models/scene_command.cpp
  sc_models/stability.cpp
)
target_link_libraries(raycross_sc PUBLIC raycross_core)

add_executable(raycross sc_models/main.cpp)
target_link_libraries(raycross PRIVATE raycross_sc CLI11::CLI11)

if(RAYCROSS_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  # One executable per block (SystemC elaborates once per process); ctest runs each TEST in a
  # fresh process through gtest_discover_tests.
  # The shared sc_main of every test executable, compiled once.
  add_library(raycross_test_main OBJECT tb/test_main.cpp)
  target_link_libraries(raycross_test_main PRIVATE raycross_options GTest::gtest PkgConfig::SystemC)
  function(raycross_test name)
    add_executable(${name} tb/${name}.cpp ${ARGN})
    target_link_libraries(${name} PRIVATE raycross_test_main raycross_sc GTest::gtest)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tb)
    target_compile_definitions(${name} PRIVATE RAYCROSS_BINARY="$<TARGET_FILE:raycross>"
                               RAYCROSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${name} raycross)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES TIMEOUT 120 DISCOVERY_TIMEOUT 60)
  endfunction()

  raycross_test(test_scene)
  raycross_test(test_scene_generate)
  raycross_test(test_config)
  raycross_test(test_rom)
  raycross_test(test_mtr2)
  raycross_test(test_to)
  raycross_test(test_cr)
  raycross_test(test_comparator)
  raycross_test(test_cross)
  raycross_test(test_fast_engine)
  raycross_test(test_system)
  raycross_test(test_cli)
  raycross_test(test_sweep)
  raycross_test(test_number_format)
  raycross_test(test_divider)
  raycross_test(test_exact_reference)
  raycross_test(test_error_metrics)
  raycross_test(test_paper_reproduction)
  raycross_test(test_elaboration)
  raycross_test(test_datapath)
  raycross_test(test_stability)
  raycross_test(test_stages)
  raycross_test(test_bottleneck)
  raycross_test(test_tracing)
  raycross_test(test_input_limits)
endif()

# The loaders' fuzz target (docs/fuzzing.md). Everything is built with coverage, ASan and UBSan so
# that libFuzzer is guided by, and finds faults in, the loaders themselves.
if(RAYCROSS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAYCROSS_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  target_compile_options(raycross_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(raycross_options INTERFACE -fsanitize=address,undefined)
  # sweep.cpp alone rather than raycross_sc: the SystemC modules would double the build time.
  add_executable(raycross_fuzz tb/fuzz/fuzz_inputs.cpp sc_models/sweep.cpp)
  target_link_libraries(raycross_fuzz PRIVATE raycross_core)
  target_link_options(raycross_fuzz PRIVATE -fsanitize=fuzzer)
endif()
