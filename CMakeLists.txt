cmake_minimum_required(VERSION 3.18)
project(pfc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PFC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PFC_BUILD_TESTS "Build the Catch2 test runner" ON)
# Code for the processor it is built on (-march=native): the vector units'
# full width in Eigen's products and the dense map's searches (pfc-dense on
# a 5k pair 1.20 s instead of 1.53 s, docs/BENCHMARK.md). Binaries then run
# only on processors with the same instruction set: OFF for binaries to copy
# to other machines (a cluster's older nodes, a package).
option(PFC_NATIVE "Compile for this machine's processor (-march=native)" ON)

find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG)
# The dense map (common/dense): sparse eigensolvers on Eigen, kd-trees.
find_package(Spectra REQUIRED)
find_package(nanoflann REQUIRED)

add_compile_options(-Wall -Wextra -Wshadow)
if(PFC_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native PFC_HAVE_MARCH_NATIVE)
  if(PFC_HAVE_MARCH_NATIVE)
    add_compile_options(-march=native)
    # GCC 12 reports Eigen's AVX-512 packing (gemm_pack_lhs through
    # _mm512_unpacklo_pd) as maybe uninitialized: a false positive of the
    # intrinsics header, not pfc's code (a -DPFC_NATIVE=OFF build still
    # reports the warning for pfc's own code).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      add_compile_options(-Wno-maybe-uninitialized)
    endif()
  else()
    message(STATUS "pfc: the compiler has no -march=native; building for the generic processor")
  endif()
endif()
if(PFC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Under the sanitizers GCC 12 also reports the intrinsics header's own
  # `__m512d __Y = __Y;` (its way of making an undefined vector, reached
  # through Eigen's ptranspose) as used uninitialized, 184 times in a full
  # build. The sanitizer build is for what runs; the Release build keeps the
  # warning.
  if(PFC_NATIVE AND PFC_HAVE_MARCH_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

# The library every stage is a thin program over: one algorithm per
# common/<area>/<name>.h/.cpp, included as "<area>/<name>.h" (ARCHITECTURE.md).
file(GLOB PFC_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*/*.cpp)
add_library(pfc_common STATIC ${PFC_COMMON_SOURCES})
target_include_directories(pfc_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(pfc_common PUBLIC PFC_VERSION="${PROJECT_VERSION}" _USE_MATH_DEFINES)
target_link_libraries(pfc_common PUBLIC OpenMeshCore OpenMeshTools Eigen3::Eigen
                      nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads
                      Spectra::Spectra nanoflann::nanoflann)
if(PNG_FOUND)
  target_link_libraries(pfc_common PUBLIC PNG::PNG)
  target_compile_definitions(pfc_common PUBLIC PFC_HAVE_PNG=1)
endif()

# Every stages/<name>/main.cpp becomes the executable pfc-<name>.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
file(GLOB PFC_STAGE_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stages/*)
set(PFC_STAGES "")
foreach(dir ${PFC_STAGE_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/main.cpp)
    get_filename_component(stage ${dir} NAME)
    add_executable(pfc-${stage} ${dir}/main.cpp)
    target_link_libraries(pfc-${stage} PRIVATE pfc_common)
    list(APPEND PFC_STAGES pfc-${stage})
  endif()
endforeach()
install(TARGETS ${PFC_STAGES} RUNTIME DESTINATION bin)

# Benchmarks: programs that print figures (never timed tests).
file(GLOB PFC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/bench_*.cpp)
foreach(src ${PFC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "_" "-" name ${name})
  add_executable(pfc-${name} ${src})
  target_link_libraries(pfc-${name} PRIVATE pfc_common)
  target_compile_definitions(pfc-${name} PRIVATE PFC_DATA_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/../shared/data/tosca")
endforeach()

# libFuzzer targets (tests/fuzz/*.cpp -> pfc-fuzz-<name>): clang only, in a
# build dir of their own (CXX=clang++-14 cmake -B build-fuzz -DPFC_FUZZ=ON);
# pipelines/fuzz.sh builds and runs them.
option(PFC_FUZZ "Build the libFuzzer targets (clang; adds -fsanitize=fuzzer-no-link,address,undefined)" OFF)
if(PFC_FUZZ)
  file(GLOB PFC_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/*.cpp)
  target_compile_options(pfc_common PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  foreach(src ${PFC_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    string(REPLACE "_" "-" name ${name})
    add_executable(pfc-${name} ${src})
    target_link_libraries(pfc-${name} PRIVATE pfc_common)
    target_compile_options(pfc-${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
    target_link_options(pfc-${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()

if(PFC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
