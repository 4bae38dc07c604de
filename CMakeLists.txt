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
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(PNG REQUIRED)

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

# One library per layer, each linked only to the layers below it, so a source that reaches up a
# layer fails to link; includes are written from sc_models/ ("datapath/cr_core.h"). The
# kernel-free layers (util to architecture) may use SystemC's fixed-point datatypes but not its
# simulation kernel: util/kernel_free.h is forced into each of their sources and poisons the
# kernel's names, so including <systemc> there fails to compile (tb/layers checks both rules).
function(raycross_layer name)
  cmake_parse_arguments(L "KERNEL_FREE" "" "SOURCES;LINK" ${ARGN})
  add_library(raycross_${name} STATIC ${L_SOURCES})
  add_library(raycross::${name} ALIAS raycross_${name})
  target_include_directories(raycross_${name} PUBLIC ${PROJECT_SOURCE_DIR}/sc_models)
  target_link_libraries(raycross_${name} PUBLIC raycross_options ${L_LINK})
  if(L_KERNEL_FREE)
    target_compile_options(raycross_${name} PRIVATE
                           -include ${PROJECT_SOURCE_DIR}/sc_models/util/kernel_free.h)
  endif()
endfunction()

# Atomic files, input errors, strict YAML reading, key overrides.
raycross_layer(util KERNEL_FREE
  SOURCES sc_models/util/yaml_input.cpp sc_models/util/line_reader.cpp
  LINK yaml-cpp nlohmann_json::nlohmann_json glm::glm)
# Number formats, dividers, the ROM's tables and the MTR2/TO/CR/comparator arithmetic.
raycross_layer(datapath KERNEL_FREE
  SOURCES sc_models/datapath/number_format.cpp sc_models/datapath/divider_core.cpp
          sc_models/datapath/rom_core.cpp
  LINK raycross::util PkgConfig::SystemC)
# The configuration, the scene, built-in prototypes, object tables and the generator.
raycross_layer(input KERNEL_FREE
  SOURCES sc_models/input/config.cpp sc_models/input/config_schema.cpp
          sc_models/input/config_schema_system.cpp sc_models/input/scene.cpp
          sc_models/input/scene_prototypes.cpp sc_models/input/object_table.cpp
          sc_models/input/scene_generator.cpp sc_models/input/scene_writer.cpp
          sc_models/input/builtin_prototypes.cpp
  LINK raycross::datapath)
# Mesh models as scenes: Assimp's reading, Qhull's hulls, poses from node transforms.
raycross_layer(import KERNEL_FREE
  SOURCES sc_models/import/pose.cpp sc_models/import/convex_hull.cpp
          sc_models/import/decomposition.cpp sc_models/import/model_import.cpp
  LINK raycross::input assimp::assimp Qhull::qhull_r)
# The golden model, the exact reference and the error metrics.
raycross_layer(reference KERNEL_FREE
  SOURCES sc_models/reference/reference.cpp sc_models/reference/exact_reference.cpp
          sc_models/reference/dyadic.cpp sc_models/reference/exact_pair.cpp
          sc_models/reference/exact_filter.cpp sc_models/reference/bounding_faces.cpp
          sc_models/reference/filter_faces.cpp
          sc_models/reference/error_metrics.cpp
  LINK raycross::input Boost::headers)
# A camera run's pictures (PNG): shading, depth, objects, and the error against the exact one.
raycross_layer(picture KERNEL_FREE
  SOURCES sc_models/picture/png_image.cpp sc_models/picture/pictures.cpp
  LINK raycross::reference PNG::PNG)
# Timing, elaboration, resources and costs, bottleneck bounds.
raycross_layer(architecture KERNEL_FREE
  SOURCES sc_models/architecture/timing.cpp sc_models/architecture/elaboration.cpp
          sc_models/architecture/resources.cpp sc_models/architecture/bottleneck.cpp
          sc_models/architecture/stats_catalogue.cpp
  LINK raycross::reference)
# The memory system without the kernel: records, the built-in memory's timing, the fetch rules.
raycross_layer(memory KERNEL_FREE
  SOURCES sc_models/memory/record_layout.cpp sc_models/memory/dram_timing.cpp
          sc_models/memory/memory_trace.cpp sc_models/memory/memory_report.cpp
  LINK raycross::architecture)
# The SystemC model: the top, CROSS, the lanes, tracing, and model/blocks (the paper's blocks).
raycross_layer(model
  SOURCES sc_models/model/tracing.cpp sc_models/model/lane.cpp sc_models/model/cross.cpp
          sc_models/model/top.cpp sc_models/model/blocks/rom.cpp sc_models/model/blocks/mtr2.cpp
          sc_models/model/blocks/cr.cpp sc_models/model/blocks/distributor.cpp
          sc_models/model/blocks/comparator.cpp sc_models/model/memory/fetch_unit.cpp
          sc_models/model/memory/memory_target.cpp sc_models/model/rom_words_ahead.cpp
  LINK raycross::memory PkgConfig::SystemC)
# The fast engine: the same model as exact recurrences, without threads.
raycross_layer(engine
  SOURCES sc_models/engine/fast_engine.cpp
  LINK raycross::model)
# The commands: run, sweep, scene, import, stability, diff, explore.
raycross_layer(cli
  SOURCES sc_models/cli/run.cpp sc_models/cli/reference_cache.cpp sc_models/cli/run_stats.cpp sc_models/cli/run_summary.cpp
          sc_models/cli/sweep.cpp sc_models/cli/sweep_definition.cpp
          sc_models/cli/sweep_table.cpp sc_models/cli/sweep_runner.cpp sc_models/cli/sweep_launch.cpp
          sc_models/cli/scene_command.cpp sc_models/cli/import_command.cpp
          sc_models/cli/stability.cpp sc_models/cli/diff_command.cpp
          sc_models/cli/explore_space.cpp sc_models/cli/explore_command.cpp
  LINK raycross::engine raycross::import raycross::picture)

add_executable(raycross sc_models/cli/main.cpp)
target_link_libraries(raycross PRIVATE raycross::cli CLI11::CLI11)
# The shipped data's last fallback when the executable has left its build tree (cli/main.cpp).
target_compile_definitions(raycross PRIVATE RAYCROSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The plain C++ program tools/bench.py measures raycross against: the same job, none of raycross.
add_executable(raycross_plain tools/bench/plain_nearest_hit.cpp)
target_link_libraries(raycross_plain PRIVATE yaml-cpp)

if(RAYCROSS_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  # One executable per block (SystemC elaborates once per process); ctest runs each TEST in a
  # fresh process through gtest_discover_tests.
  # The shared sc_main of every test executable, compiled once.
  add_library(raycross_test_main OBJECT tb/common/test_main.cpp)
  target_link_libraries(raycross_test_main PRIVATE raycross_options GTest::gtest PkgConfig::SystemC)
  # raycross_test(FOLDER NAME unit|system LAYER): tb/FOLDER/NAME.cpp against its layer's library.
  # A unit test runs in-process only; a system test also runs the raycross executable, which it
  # then depends on (ctest -L unit runs without it).
  function(raycross_test folder name label layer)
    add_executable(${name} tb/${folder}/${name}.cpp)
    target_link_libraries(${name} PRIVATE raycross_test_main raycross::${layer} GTest::gtest)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tb)
    target_compile_definitions(${name} PRIVATE RAYCROSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(label STREQUAL "system")
      target_compile_definitions(${name} PRIVATE RAYCROSS_BINARY="$<TARGET_FILE:raycross>")
      add_dependencies(${name} raycross)
    elseif(NOT label STREQUAL "unit")
      message(FATAL_ERROR "raycross_test ${name}: label must be unit or system, not ${label}")
    endif()
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 120 LABELS ${label})
  endfunction()

  raycross_test(util test_line_reader unit util)
  raycross_test(datapath test_number_format unit datapath)
  raycross_test(datapath test_rom_lookups unit datapath)
  raycross_test(datapath test_divider unit input)
  raycross_test(datapath test_datapath system cli)
  raycross_test(datapath test_stages system cli)
  raycross_test(input test_scene unit input)
  raycross_test(input test_scene_reject unit input)
  raycross_test(input test_object_table unit input)
  raycross_test(input test_scene_generate system cli)
  raycross_test(input test_config unit input)
  raycross_test(input test_config_reject unit input)
  raycross_test(input test_config_overrides unit input)
  raycross_test(input test_config_schema unit input)
  raycross_test(input test_input_limits unit cli)
  raycross_test(import test_pose unit import)
  raycross_test(import test_convex_hull unit import)
  raycross_test(import test_import system cli)
  raycross_test(import test_real_models system cli)
  # Embree is the tests' oracle only: the product does not link it.
  find_package(embree 3 REQUIRED)
  raycross_test(import test_embree_oracle system cli)
  target_link_libraries(test_embree_oracle PRIVATE embree)
  raycross_test(reference test_dyadic unit reference)
  raycross_test(reference test_exact_reference unit reference)
  raycross_test(reference test_exact_filter unit cli)
  raycross_test(picture test_pictures system cli)
  target_link_libraries(test_pictures PRIVATE PNG::PNG)
  raycross_test(reference test_error_metrics unit cli)
  raycross_test(architecture test_elaboration system cli)
  raycross_test(architecture test_elaboration_cycles system cli)
  raycross_test(architecture test_resource_cost system cli)
  raycross_test(architecture test_bottleneck unit architecture)
  raycross_test(architecture test_rom_calendar unit architecture)
  raycross_test(model test_cross unit engine)
  raycross_test(memory test_memory_timing unit memory)
  raycross_test(memory test_memory_system system cli)
  raycross_test(model test_tracing system cli)
  raycross_test(model test_block_names unit model)
  raycross_test(model test_fifo unit engine)
  raycross_test(model test_rom_words_ahead unit model)
  raycross_test(model/blocks test_rom unit model)
  raycross_test(model/blocks test_mtr2 unit engine)
  raycross_test(model/blocks test_to unit engine)
  raycross_test(model/blocks test_cr unit engine)
  raycross_test(model/blocks test_distributor unit model)
  raycross_test(model/blocks test_comparator unit model)
  raycross_test(engine test_fast_engine unit engine)
  raycross_test(engine test_engine_choice system engine)
  raycross_test(cli test_cli system cli)
  raycross_test(cli test_cli_errors system cli)
  raycross_test(cli test_sweep system cli)
  raycross_test(cli test_sweep_resume system cli)
  raycross_test(cli test_sweep_shards system cli)
  raycross_test(cli test_sweep_errors system cli)
  raycross_test(cli test_stability system cli)
  raycross_test(cli test_system system cli)
  raycross_test(cli test_paper_reproduction system cli)
  raycross_test(cli test_reference_docs system cli)
  raycross_test(cli test_stats_catalogue system cli)
  raycross_test(cli test_derived_figures system cli)
  raycross_test(cli test_diff system cli)
  raycross_test(cli test_explore_space system cli)

  # The Python tools' tests (plot_sweep, the explore search), with pytest in .venv, which
  # tools/python-test.sh sets up from tools/requirements.txt when it is missing.
  foreach(pytest test_plot_sweep test_plot_numerics test_explore)
    add_test(NAME Python.${pytest}
             COMMAND ${PROJECT_SOURCE_DIR}/tools/python-test.sh tb/cli/${pytest}.py
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.${pytest} PROPERTIES TIMEOUT 900 LABELS system
                         ENVIRONMENT "RAYCROSS_BINARY=$<TARGET_FILE:raycross>")
  endforeach()

  # The layering itself: includes only point down (tb/layers/check_includes.cmake), and a
  # kernel-free source that includes <systemc> does not compile while the fixed-point types do.
  add_test(NAME Layers.IncludesPointDown
           COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                   -P ${PROJECT_SOURCE_DIR}/tb/layers/check_includes.cmake)
  get_target_property(systemc_includes PkgConfig::SystemC INTERFACE_INCLUDE_DIRECTORIES)
  set(kernel_free_compile ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only -DSC_INCLUDE_FX
      -include ${PROJECT_SOURCE_DIR}/sc_models/util/kernel_free.h -I${PROJECT_SOURCE_DIR}/sc_models)
  foreach(dir ${systemc_includes})
    list(APPEND kernel_free_compile -I${dir})
  endforeach()
  add_test(NAME Layers.KernelFreeCodeMayUseFixedPoint
           COMMAND ${kernel_free_compile} ${PROJECT_SOURCE_DIR}/tb/layers/uses_fixed_point.cpp)
  add_test(NAME Layers.KernelFreeCodeCannotIncludeTheKernel
           COMMAND ${kernel_free_compile} ${PROJECT_SOURCE_DIR}/tb/layers/includes_kernel.cpp)
  set_tests_properties(Layers.KernelFreeCodeCannotIncludeTheKernel PROPERTIES WILL_FAIL TRUE)
  set_tests_properties(Layers.IncludesPointDown Layers.KernelFreeCodeMayUseFixedPoint
                       Layers.KernelFreeCodeCannotIncludeTheKernel PROPERTIES LABELS unit)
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
  # The sweep sources alone rather than raycross::cli: the SystemC model would double the build
  # time.
  add_executable(raycross_fuzz tb/fuzz/fuzz_inputs.cpp sc_models/cli/sweep.cpp
                 sc_models/cli/sweep_definition.cpp sc_models/cli/sweep_table.cpp
                 sc_models/cli/sweep_runner.cpp sc_models/cli/sweep_launch.cpp)
  target_link_libraries(raycross_fuzz PRIVATE raycross::architecture)
  target_link_options(raycross_fuzz PRIVATE -fsanitize=fuzzer)
endif()
