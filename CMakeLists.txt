cmake_minimum_required(VERSION 3.20)
project(lever VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string operator+ at -O2
# (GCC bug 105329); nothing in lever's own code triggers it.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 QUIET)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

# The library: symbolic core, solvers and writers. Globbed so that adding a file is all it takes.
file(GLOB LEVER_SOURCES CONFIGURE_DEPENDS core/*.cpp solvers/*.cpp)
add_library(lever_core STATIC ${LEVER_SOURCES})
# The checkout's and the build's paths live in one generated header rather than in -D flags on every
# compile line, so that only the files that include it depend on where the tree is (ccache with
# base_dir then shares objects between checkouts).
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/lever_paths.hpp CONTENT
"#pragma once
#define LEVER_SOURCE_DIR \"${CMAKE_CURRENT_SOURCE_DIR}\"
#define LEVER_COMPONENTS_DIR \"${CMAKE_CURRENT_SOURCE_DIR}/components\"
#define LEVER_LIBRARIES_DIR \"${CMAKE_CURRENT_SOURCE_DIR}/libraries\"
#define LEVER_BINARY \"$<TARGET_FILE:lever>\"
")
# The version `lever --version` prints and every JSON output records (core/version.hpp).
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/lever_version.hpp CONTENT
"#pragma once
#define LEVER_VERSION \"${PROJECT_VERSION}\"
")
target_include_directories(lever_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(lever_core PUBLIC
  Eigen3::Eigen tomlplusplus::tomlplusplus
  SUNDIALS::ida SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunmatrixdense
  SUNDIALS::sunlinsolklu SUNDIALS::sunlinsoldense)

# lever diagnose (docs/diagnose.md): recordings and their comparison with a model.
file(GLOB LEVER_DIAGNOSE_SOURCES CONFIGURE_DEPENDS diagnose/*.cpp)
add_library(lever_diagnose STATIC ${LEVER_DIAGNOSE_SOURCES})
target_link_libraries(lever_diagnose PUBLIC lever_core)

include(cmake/plot_assets.cmake)
file(GLOB LEVER_APP_SOURCES CONFIGURE_DEPENDS apps/lever/*.cpp)
add_executable(lever ${LEVER_APP_SOURCES})
target_link_libraries(lever PRIVATE lever_core lever_diagnose lever_plot_assets)
# build/lever.1 (man page) and build/lever.bash (completion), generated from --help
add_custom_command(TARGET lever POST_BUILD
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/cli_docs.sh $<TARGET_FILE:lever> ${CMAKE_CURRENT_BINARY_DIR}
  VERBATIM)
if(TARGET CLI11::CLI11)
  target_link_libraries(lever PRIVATE CLI11::CLI11)
endif()

# Motor-generator loss maps (docs/motor-maps.md): the loss model as a library the tests link, and
# the generator that writes models/volt/*_loss.csv and *_torque_limit.csv.
file(GLOB LEVER_MOTOR_MAP_SOURCES CONFIGURE_DEPENDS tools/motor_map/*.cpp)
list(REMOVE_ITEM LEVER_MOTOR_MAP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tools/motor_map/main.cpp)
add_library(lever_motor_map_lib STATIC ${LEVER_MOTOR_MAP_SOURCES})
target_link_libraries(lever_motor_map_lib PUBLIC lever_core)
add_executable(lever_motor_map tools/motor_map/main.cpp)
target_link_libraries(lever_motor_map PRIVATE lever_motor_map_lib)
if(TARGET CLI11::CLI11)
  target_link_libraries(lever_motor_map PRIVATE CLI11::CLI11)
endif()

# Concealed-effect recordings and the proof harness of `lever diagnose` (bench/concealed/).
file(GLOB LEVER_CONCEALED_SOURCES CONFIGURE_DEPENDS bench/concealed/*.cpp)
list(REMOVE_ITEM LEVER_CONCEALED_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench/concealed/main.cpp)
add_library(lever_concealed_lib STATIC ${LEVER_CONCEALED_SOURCES})
set_target_properties(lever_concealed_lib PROPERTIES OUTPUT_NAME lever_concealed)
target_link_libraries(lever_concealed_lib PUBLIC lever_core lever_diagnose)
add_executable(lever_concealed bench/concealed/main.cpp)
target_link_libraries(lever_concealed PRIVATE lever_concealed_lib)
if(TARGET CLI11::CLI11)
  target_link_libraries(lever_concealed PRIVATE CLI11::CLI11)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  file(GLOB LEVER_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  add_executable(lever_tests ${LEVER_TEST_SOURCES})
  # tests/test_backward_volt.cpp checks the benchmark's backward-facing Volt against the forward model
  target_sources(lever_tests PRIVATE bench/backward_volt.cpp)
  # tests/test_diagnose_report.cpp renders a Diagnosis with the app's report and plot code
  set(LEVER_REPORT_SOURCES apps/lever/diagnose_report.cpp apps/lever/diagnose_figures.cpp
    apps/lever/plot_render.cpp apps/lever/plot_page.cpp apps/lever/plot_chart_json.cpp apps/lever/plot_map.cpp
    apps/lever/plot_bars.cpp apps/lever/plot_heat.cpp apps/lever/plot_chrome.cpp apps/lever/plot_axis.cpp
    apps/lever/plot_contours.cpp apps/lever/plot_downsample.cpp apps/lever/svg_writer.cpp)
  target_sources(lever_tests PRIVATE ${LEVER_REPORT_SOURCES})
  target_link_libraries(lever_tests PRIVATE lever_core lever_diagnose lever_plot_assets GTest::gtest_main PkgConfig::MATIO)
  # The charts in headless Chromium (tests/browser, docs/plotting.md): a report of hand-made
  # recordings to open, and the browser tests themselves (node + playwright-core, web/).
  add_executable(lever_sample_report tests/browser/sample_report.cpp ${LEVER_REPORT_SOURCES})
  target_link_libraries(lever_sample_report PRIVATE lever_core lever_diagnose lever_plot_assets)
  add_test(NAME browser_charts COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/charts.test.mjs
           $<TARGET_FILE:lever> $<TARGET_FILE:lever_sample_report> WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(lever_tests lever)
  include(GoogleTest)
  gtest_discover_tests(lever_tests WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  target_link_libraries(lever_tests PRIVATE lever_motor_map_lib lever_concealed_lib)
  # The generator command itself, from a clean output directory, checked against the shipped tables.
  set(LEVER_MOTOR_MAP_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/motor_map_test_output)
  add_test(NAME motor_map_cli_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${LEVER_MOTOR_MAP_TEST_DIR})
  set_tests_properties(motor_map_cli_clean PROPERTIES FIXTURES_SETUP motor_map_cli_output)
  add_test(NAME motor_map_cli_reproduces_shipped_tables
    COMMAND lever_motor_map models/volt/mga_machine.toml models/volt/mgb_machine.toml
            --out-dir ${LEVER_MOTOR_MAP_TEST_DIR} --check models/volt
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(motor_map_cli_reproduces_shipped_tables PROPERTIES FIXTURES_REQUIRED motor_map_cli_output)
  # The sanitizer build (ASan + UBSan, clang) of lever and its fast tests, and 30 s of each fuzz
  # target (scripts/sanitize.sh, in build-asan/). Alone, since it builds with every core.
  # Off by default until the clang build of the whole tree has been seen to pass here (issue 24);
  # scripts/sanitize.sh runs it by hand: -DLEVER_SANITIZER_TEST=ON puts it in ctest.
  option(LEVER_SANITIZER_TEST "ctest runs scripts/sanitize.sh (ASan+UBSan build, fast tests, short fuzz)" OFF)
  find_program(LEVER_CLANGXX clang++)
  if(LEVER_SANITIZER_TEST AND LEVER_CLANGXX AND NOT LEVER_FUZZ)
    add_test(NAME sanitizers_and_fuzz COMMAND bash scripts/sanitize.sh 30 WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(sanitizers_and_fuzz PROPERTIES TIMEOUT 3000 RUN_SERIAL TRUE)
  endif()
endif()

option(LEVER_BENCH "Build the benchmarks under bench/" ON)
find_package(benchmark QUIET)
if(LEVER_BENCH AND benchmark_FOUND)
  file(GLOB LEVER_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  if(LEVER_BENCH_SOURCES)
    add_executable(lever_bench ${LEVER_BENCH_SOURCES})
    target_link_libraries(lever_bench PRIVATE lever_core benchmark::benchmark)
  endif()
endif()


# libFuzzer targets (fuzz/): configure with clang++ and -DLEVER_FUZZ=ON; scripts/sanitize.sh does,
# with AddressSanitizer and UndefinedBehaviorSanitizer on the whole tree.
option(LEVER_FUZZ "Build the libFuzzer targets under fuzz/ (clang only)" OFF)
if(LEVER_FUZZ)
  foreach(target expression units netlist library recording map log)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE lever_core)
    if(target MATCHES "recording|map|log")
      target_link_libraries(fuzz_${target} PRIVATE lever_diagnose)
    endif()
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
