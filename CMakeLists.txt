# Polylab: one C++17 core, built natively (library, CLI, tests, benchmarks) or with Emscripten
# (the WebAssembly module for the web app). See README.md and scripts/build.mjs.
cmake_minimum_required(VERSION 3.20)
project(polylab CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(POLYLAB_WERROR "Treat warnings in Polylab's own code as errors" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer over everything (clang); the same build gives the
# libFuzzer targets of tests/fuzz, with coverage instrumentation only in the code they fuzz.
option(POLYLAB_SANITIZE "Build with ASan + UBSan (clang) and build the libFuzzer targets" OFF)
if(POLYLAB_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "POLYLAB_SANITIZE needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  set(POLYLAB_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                              -fno-omit-frame-pointer)
  add_compile_options(${POLYLAB_SANITIZER_FLAGS} -gline-tables-only)
  add_link_options(${POLYLAB_SANITIZER_FLAGS})
endif()
find_program(NODE_EXECUTABLE NAMES node nodejs REQUIRED)

# --- generated sources: the Stanford bunny from the npm package `bunny`, embedded in the core so
# the CLI, the tests and the web app share the same sample.
set(BUNNY_JS ${CMAKE_SOURCE_DIR}/node_modules/bunny/index.js)
if(NOT EXISTS ${BUNNY_JS})
  message(FATAL_ERROR "node_modules/bunny is missing: run `npm install` (or `npm test`) first")
endif()
set(GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${GENERATED_DIR}/bunny_data.cpp
  COMMAND ${NODE_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/embed_bunny.mjs ${BUNNY_JS}
          ${GENERATED_DIR}/bunny_data.cpp
  DEPENDS ${BUNNY_JS} ${CMAKE_SOURCE_DIR}/scripts/embed_bunny.mjs
  COMMENT "Embedding the bunny sample")

file(GLOB_RECURSE POLYLAB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*.cpp)
add_library(polylab_core STATIC ${POLYLAB_CORE_SOURCES} ${GENERATED_DIR}/bunny_data.cpp)
target_include_directories(polylab_core PUBLIC ${CMAKE_SOURCE_DIR})
# EIGEN_DONT_VECTORIZE: Eigen 3.4 has no WebAssembly SIMD path, so its wasm build is scalar;
# its SSE2 path natively sums in another order (a Vector3d's norm differs in the last bit), and
# the same pipeline would give other counts natively and in the browser (issue 18). The compiler
# still vectorizes our own loops.
target_compile_definitions(polylab_core PUBLIC EIGEN_MPL2_ONLY EIGEN_DONT_VECTORIZE)

# The standard and third-party headers nearly every file parses (Eigen's above all), parsed once
# per build: a fresh `npm test` compiles the core four times. Files with their own options
# (fp-contract, tinygltf's implementation) parse their headers themselves.
target_precompile_headers(polylab_core PRIVATE <algorithm> <cmath> <functional> <memory> <string>
                          <unordered_map> <vector> <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp>)
set_source_files_properties(${CMAKE_SOURCE_DIR}/core/geometry/predicates.cpp
                            ${CMAKE_SOURCE_DIR}/core/io/gltf_impl.cpp
                            PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

set(POLYLAB_WARNINGS -Wall -Wextra -Wpedantic)
if(POLYLAB_WERROR)
  list(APPEND POLYLAB_WARNINGS -Werror)
endif()
target_compile_options(polylab_core PRIVATE ${POLYLAB_WARNINGS})
# tinygltf's implementation is third-party code compiled in one of our files: no -Werror there.
set_source_files_properties(${CMAKE_SOURCE_DIR}/core/io/gltf_impl.cpp PROPERTIES COMPILE_OPTIONS
                            "-Wno-error;-w")
# The exact predicates' error-free transformations need every operation rounded on its own.
set_source_files_properties(${CMAKE_SOURCE_DIR}/core/geometry/predicates.cpp PROPERTIES
                            COMPILE_OPTIONS "-ffp-contract=off")
if(POLYLAB_SANITIZE)
  # libFuzzer's coverage where the fuzz targets reach (readers, mesh building, parameters): the
  # rest of the core runs the native tests under the sanitizers without that cost.
  file(GLOB POLYLAB_FUZZED_SOURCES ${CMAKE_SOURCE_DIR}/core/io/*.cpp ${CMAKE_SOURCE_DIR}/core/mesh/*.cpp
       ${CMAKE_SOURCE_DIR}/core/ops/params.cpp ${CMAKE_SOURCE_DIR}/core/ops/registry.cpp
       ${CMAKE_SOURCE_DIR}/cli/run_args.cpp ${CMAKE_SOURCE_DIR}/tests/fuzz/*.cpp)
  set_property(SOURCE ${POLYLAB_FUZZED_SOURCES} APPEND PROPERTY COMPILE_OPTIONS
               -fsanitize=fuzzer-no-link)
  # A precompiled header is only read by files compiled with its options.
  set_property(SOURCE ${POLYLAB_FUZZED_SOURCES} PROPERTY SKIP_PRECOMPILE_HEADERS ON)
endif()

if(EMSCRIPTEN)
  # Emscripten's sysroot hides /usr/include and -I/usr/include breaks libc (TOOLCHAIN.md):
  # expose only the header-only libraries through a staging folder of symbolic links.
  set(STAGING ${CMAKE_BINARY_DIR}/staging)
  file(MAKE_DIRECTORY ${STAGING})
  foreach(item eigen3/Eigen nanoflann.hpp tiny_gltf.h nlohmann)
    get_filename_component(name ${item} NAME)
    if(NOT EXISTS ${STAGING}/${name})
      file(CREATE_LINK /usr/include/${item} ${STAGING}/${name} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(polylab_core SYSTEM PUBLIC ${STAGING})

  set(WASM_COMPILE_FLAGS -fwasm-exceptions -msimd128)
  # The second web build, for pages that are cross-origin isolated: the same core with pthreads
  # (core/parallel), every object compiled for shared memory. It has its own build folder.
  option(POLYLAB_WASM_THREADS "Build the wasm module with pthreads (polylab_threads.mjs)" OFF)
  set(WASM_MODULE_NAME polylab)
  set(WASM_THREAD_LINK_FLAGS)
  if(POLYLAB_WASM_THREADS)
    list(APPEND WASM_COMPILE_FLAGS -pthread)
    set(WASM_MODULE_NAME polylab_threads)
    # One worker per core, started with the module: parallel_for starts its helpers while a call
    # runs, when no new worker could load, so an empty pool must fail (EAGAIN), never wait.
    set(WASM_THREAD_LINK_FLAGS -pthread -sPTHREAD_POOL_SIZE=navigator.hardwareConcurrency
                               -sPTHREAD_POOL_SIZE_STRICT=2)
  endif()
  target_compile_options(polylab_core PUBLIC ${WASM_COMPILE_FLAGS})

  add_executable(polylab_wasm ${CMAKE_SOURCE_DIR}/wasm/bindings.cpp)
  if(POLYLAB_WASM_THREADS)
    # Emscripten 3.1.6's libunwind-mt and Debian's clang-14 disagree on where catch blocks meet
    # the personality function: without this file no typed catch catches (see its comment).
    target_sources(polylab_wasm PRIVATE ${CMAKE_SOURCE_DIR}/wasm/wasm_exceptions_threads.cpp)
  endif()
  target_compile_options(polylab_wasm PRIVATE ${POLYLAB_WARNINGS})
  target_link_libraries(polylab_wasm PRIVATE polylab_core)
  set_target_properties(polylab_wasm PROPERTIES OUTPUT_NAME ${WASM_MODULE_NAME} SUFFIX ".mjs")
  target_link_options(polylab_wasm PRIVATE
    --bind -fwasm-exceptions -msimd128 ${WASM_THREAD_LINK_FLAGS}
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createPolylabModule
    -sENVIRONMENT=web,worker -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB
    -sFILESYSTEM=0 -sINITIAL_MEMORY=64MB
    -sEXPORTED_FUNCTIONS=_malloc,_free)
  # The web app imports the module from web/src/engine/generated (not in git).
  set(WEB_GENERATED ${CMAKE_SOURCE_DIR}/web/src/engine/generated)
  set(WASM_MODULE_FILES $<TARGET_FILE_DIR:polylab_wasm>/${WASM_MODULE_NAME}.mjs
                        $<TARGET_FILE_DIR:polylab_wasm>/${WASM_MODULE_NAME}.wasm)
  if(POLYLAB_WASM_THREADS)
    list(APPEND WASM_MODULE_FILES $<TARGET_FILE_DIR:polylab_wasm>/${WASM_MODULE_NAME}.worker.js)
  endif()
  add_custom_command(TARGET polylab_wasm POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${WEB_GENERATED}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${WASM_MODULE_FILES} ${WEB_GENERATED}/
    COMMENT "Copying the wasm module to web/src/engine/generated")
  # The module's hand-written types go next to it, copied whenever they change.
  add_custom_command(OUTPUT ${WEB_GENERATED}/${WASM_MODULE_NAME}.d.mts
    COMMAND ${CMAKE_COMMAND} -E make_directory ${WEB_GENERATED}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_SOURCE_DIR}/wasm/polylab.d.mts
            ${WEB_GENERATED}/${WASM_MODULE_NAME}.d.mts
    DEPENDS ${CMAKE_SOURCE_DIR}/wasm/polylab.d.mts)
  add_custom_target(polylab_wasm_types ALL DEPENDS ${WEB_GENERATED}/${WASM_MODULE_NAME}.d.mts)
else()
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(nanoflann REQUIRED)
  find_package(nlohmann_json REQUIRED)
  find_package(Threads REQUIRED)  # core/parallel (the wasm build without pthreads runs inline)
  target_link_libraries(polylab_core PUBLIC Eigen3::Eigen nanoflann::nanoflann
                                            nlohmann_json::nlohmann_json Threads::Threads)

  # The CLI fetches http(s) models with libcurl (the wasm build fetches through the browser).
  find_package(CURL REQUIRED)
  add_executable(polylab ${CMAKE_SOURCE_DIR}/cli/main.cpp ${CMAKE_SOURCE_DIR}/cli/fetch_url.cpp
                         ${CMAKE_SOURCE_DIR}/cli/run_args.cpp)
  target_compile_options(polylab PRIVATE ${POLYLAB_WARNINGS})
  target_link_libraries(polylab PRIVATE polylab_core CURL::libcurl)

  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB POLYLAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/native/*.cpp)
  add_executable(polylab_tests ${POLYLAB_TEST_SOURCES})
  target_compile_options(polylab_tests PRIVATE ${POLYLAB_WARNINGS})
  target_link_libraries(polylab_tests PRIVATE polylab_core GTest::gtest GTest::gtest_main)
  target_precompile_headers(polylab_tests PRIVATE <gtest/gtest.h> <algorithm> <cmath> <functional>
                            <string> <vector> <Eigen/Core> <nlohmann/json.hpp>)
  target_compile_definitions(polylab_tests PRIVATE
    POLYLAB_CLI_PATH="$<TARGET_FILE:polylab>" POLYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    POLYLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # The CLI tests run the CLI: its binary is a dependency of the tests' link, not of their
  # compilation, which would otherwise wait for the whole core to be built first.
  set_property(TARGET polylab_tests APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:polylab>)
  include(GoogleTest)
  gtest_discover_tests(polylab_tests DISCOVERY_TIMEOUT 60)

  if(POLYLAB_SANITIZE)
    # One libFuzzer binary per reader (NAME:FORMAT), one for the CLI's arguments and one for
    # snapshots; their seed corpora and dictionaries are in tests/fuzz, and scripts/fuzz.mjs
    # runs them.
    set(POLYLAB_FUZZ_READERS obj:Obj off:Off ply_ascii:Ply ply_binary:Ply stl:Stl gltf:Gltf
                             glb:Glb xyz:Xyz)
    foreach(entry ${POLYLAB_FUZZ_READERS})
      string(REPLACE ":" ";" pair ${entry})
      list(GET pair 0 name)
      list(GET pair 1 format)
      add_executable(fuzz_${name} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_reader.cpp)
      target_compile_definitions(fuzz_${name} PRIVATE POLYLAB_FUZZ_FORMAT=${format})
      list(APPEND POLYLAB_FUZZ_TARGETS fuzz_${name})
    endforeach()
    add_executable(fuzz_run_args ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_run_args.cpp
                                 ${CMAKE_SOURCE_DIR}/cli/run_args.cpp)
    list(APPEND POLYLAB_FUZZ_TARGETS fuzz_run_args)
    # Snapshots: the model images inside workspace files, which users open like any file.
    add_executable(fuzz_snapshot ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_snapshot.cpp)
    list(APPEND POLYLAB_FUZZ_TARGETS fuzz_snapshot)
    foreach(target ${POLYLAB_FUZZ_TARGETS})
      target_compile_options(${target} PRIVATE ${POLYLAB_WARNINGS})
      target_link_libraries(${target} PRIVATE polylab_core)
      target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    endforeach()
  endif()

endif()

# Benchmarks: the same program natively and in wasm under Node (built only by `npm run bench`).
file(GLOB POLYLAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
add_executable(polylab_bench EXCLUDE_FROM_ALL ${POLYLAB_BENCH_SOURCES})
target_compile_options(polylab_bench PRIVATE ${POLYLAB_WARNINGS})
target_link_libraries(polylab_bench PRIVATE polylab_core)
# Each benchmark file keeps its own file-local inputs and result sinks under the same few names:
# compiled one by one even where the rest is a unity build (it is not part of `npm test`).
set_target_properties(polylab_bench PROPERTIES UNITY_BUILD OFF)
# The suite cases read bench/suite.json from the source tree (in wasm through Node's own files).
target_compile_definitions(polylab_bench PRIVATE POLYLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(EMSCRIPTEN)
  # .cjs: package.json declares ES modules, and this output is a CommonJS script.
  set_target_properties(polylab_bench PROPERTIES SUFFIX ".cjs")
  target_link_options(polylab_bench PRIVATE -fwasm-exceptions -msimd128 -sENVIRONMENT=node -sNODERAWFS=1
    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sINITIAL_MEMORY=64MB)
endif()
