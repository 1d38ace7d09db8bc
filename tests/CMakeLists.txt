find_package(Catch2 2 REQUIRED)
include(Catch)

# tests/<area>/<name>_test.cpp mirrors common/<area>/<name>.h; tests/stages/
# holds the command-line and pipeline tests, tests/support/ those of
# test_support.h (tests/fuzz/ is built by fuzz.sh).
file(GLOB PFC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*_test.cpp)
add_executable(pfc_tests ${PFC_TEST_SOURCES})
target_link_libraries(pfc_tests PRIVATE pfc_common Catch2::Catch2)
target_include_directories(pfc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Tests find the stage executables and the shared data through these.
target_compile_definitions(pfc_tests PRIVATE
  PFC_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  PFC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  PFC_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
if(PFC_STAGES)
  add_dependencies(pfc_tests ${PFC_STAGES})
endif()
catch_discover_tests(pfc_tests PROPERTIES TIMEOUT 900)

# The Snakemake/SLURM study test (tests/slurm/slurm_test.sh): ctest -L slurm.
add_test(NAME slurm_study COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh)
set_tests_properties(slurm_study PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77
  ENVIRONMENT "PFC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PFC_DATA_DIR=${CMAKE_SOURCE_DIR}/../shared/data")
