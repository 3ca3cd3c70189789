# SPDX-License-Identifier: GPL-3.0-or-later
# gouge: a 2D combined finite-discrete element (FDEM) engine.
cmake_minimum_required(VERSION 3.25)
project(gouge VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GOUGE_NATIVE "Optimise for the building machine (-march=native)" ON)
option(GOUGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(GOUGE_MPI AUTO CACHE STRING "The distributed engine over MPI (docs/mpi.md): AUTO (where Open MPI is found), ON or OFF")
set_property(CACHE GOUGE_MPI PROPERTY STRINGS AUTO ON OFF)

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(spdlog REQUIRED)
find_package(doctest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
# Gmsh ships no CMake config on Debian: find its header and library directly.
# MPI (Debian's libopenmpi-dev and openmpi-bin, which tools/setup installs): optional; the
# serial build needs none of it.
set(GOUGE_HAVE_MPI OFF)
if(NOT GOUGE_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(GOUGE_HAVE_MPI ON)
    message(STATUS "gouge: MPI found (MPI ${MPI_C_VERSION}, ${MPIEXEC_EXECUTABLE}): the distributed engine and its tests (label mpi) are built")
  elseif(GOUGE_MPI STREQUAL "ON")
    message(FATAL_ERROR "gouge: GOUGE_MPI=ON but no MPI was found: install libopenmpi-dev openmpi-bin (tools/setup does) or configure with -DGOUGE_MPI=OFF")
  else()
    message(STATUS "gouge: MPI not found: serial build only; the tests of label mpi are skipped (tools/setup installs Open MPI)")
  endif()
else()
  message(STATUS "gouge: GOUGE_MPI=OFF: serial build only; the tests of label mpi are skipped")
endif()
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(gouge_gmsh INTERFACE)
target_include_directories(gouge_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(gouge_gmsh INTERFACE ${GMSH_LIBRARY})

add_library(gouge_options INTERFACE)
target_compile_options(gouge_options INTERFACE -Wall -Wextra -Wpedantic)
if(GOUGE_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(gouge_options INTERFACE -march=native)
endif()
if(GOUGE_SANITIZE)
  # vptr is off: UBSan's vptr check flags oneTBB's flow-graph task downcast (a false positive in
  # oneTBB 2021.8 headers, _flow_graph_impl.h).
  target_compile_options(gouge_options INTERFACE -fsanitize=address,undefined -fno-sanitize=vptr
                         -fno-omit-frame-pointer)
  target_link_options(gouge_options INTERFACE -fsanitize=address,undefined)
endif()

# components: plain data, no physics.
file(GLOB_RECURSE GOUGE_COMPONENT_SOURCES CONFIGURE_DEPENDS components/*.cpp)
add_library(gouge_components STATIC ${GOUGE_COMPONENT_SOURCES})
target_include_directories(gouge_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gouge_components PUBLIC gouge_options)

# physics: the kernels and world-level rules below the systems (CST, contact potential and
# friction, stable-step rules, grid search, rigid motion); systems and the engine use it.
file(GLOB_RECURSE GOUGE_PHYSICS_SOURCES CONFIGURE_DEPENDS physics/*.cpp)
add_library(gouge_physics STATIC ${GOUGE_PHYSICS_SOURCES})
target_link_libraries(gouge_physics PUBLIC gouge_components TBB::tbb)

# systems: one folder per system, each declaring its reads and writes.
file(GLOB_RECURSE GOUGE_SYSTEM_SOURCES CONFIGURE_DEPENDS systems/*.cpp)
add_library(gouge_systems STATIC ${GOUGE_SYSTEM_SOURCES})
target_link_libraries(gouge_systems PUBLIC gouge_physics TBB::tbb)

# engine: world building, step graph, scenes, meshing, output, CLI.
file(GLOB_RECURSE GOUGE_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
list(FILTER GOUGE_ENGINE_SOURCES EXCLUDE REGEX "engine/main\\.cpp$")
# one implementation of engine/parallel/comm.hpp: over MPI, or over one process
if(GOUGE_HAVE_MPI)
  list(FILTER GOUGE_ENGINE_SOURCES EXCLUDE REGEX "engine/parallel/comm_serial\\.cpp$")
else()
  list(FILTER GOUGE_ENGINE_SOURCES EXCLUDE REGEX "engine/parallel/comm_mpi\\.cpp$")
endif()
add_library(gouge_engine STATIC ${GOUGE_ENGINE_SOURCES})
target_compile_definitions(gouge_engine PUBLIC GOUGE_VERSION="${PROJECT_VERSION}")
target_include_directories(gouge_engine SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(gouge_engine PUBLIC gouge_systems TBB::tbb Eigen3::Eigen spdlog::spdlog
  tomlplusplus::tomlplusplus CLI11::CLI11 gouge_gmsh ${HDF5_C_LIBRARIES})
if(GOUGE_HAVE_MPI)
  target_link_libraries(gouge_engine PUBLIC MPI::MPI_C)
  target_compile_definitions(gouge_engine PUBLIC GOUGE_HAVE_MPI=1)
endif()

add_executable(gouge engine/main.cpp)
target_link_libraries(gouge PRIVATE gouge_engine)

enable_testing()
file(GLOB_RECURSE GOUGE_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
list(FILTER GOUGE_TEST_SOURCES EXCLUDE REGEX "/tests/mpi/")  # programs of their own, run by mpirun
add_executable(gouge_tests ${GOUGE_TEST_SOURCES})
target_link_libraries(gouge_tests PRIVATE gouge_engine doctest::doctest)
target_compile_definitions(gouge_tests PRIVATE
  GOUGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" GOUGE_BINARY="$<TARGET_FILE:gouge>"
  GOUGE_BENCH_BINARY="$<TARGET_FILE:gouge_bench>")
add_dependencies(gouge_tests gouge)
include(${doctest_DIR}/doctest.cmake)
doctest_discover_tests(gouge_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} ADD_LABELS 1)
# doctest's CTest discovery splits a test name at ';' (the pieces match no test, run nothing and
# pass) and drops the labels of a name with ','; this test fails on any such name.
add_test(NAME test_names_are_ctest_safe
         COMMAND sh -c "! '$<TARGET_FILE:gouge_tests>' --list-test-cases | grep -v '^\\[doctest\\]' | grep '[;,]'")
set_tests_properties(test_names_are_ctest_safe PROPERTIES LABELS engine)

add_executable(gouge_bench tools/bench/bench_main.cpp)
target_link_libraries(gouge_bench PRIVATE gouge_engine)
target_compile_definitions(gouge_bench PRIVATE GOUGE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(gouge_tests gouge_bench)

# The distributed engine's tests (label mpi): programs run by mpirun on 1-4 ranks, oversubscribed
# on a small machine (root may run them: CI runs as root). Without MPI they are reported as
# skipped, with the reason.
if(GOUGE_HAVE_MPI)
  add_executable(gouge_mpi_exact_sum tests/mpi/exact_sum_ranks.cpp)
  target_link_libraries(gouge_mpi_exact_sum PRIVATE gouge_engine)
  add_dependencies(gouge_tests gouge_mpi_exact_sum)
  foreach(np 1 2 3 4)
    add_test(NAME "mpi: exact sums on ${np} ranks are bitwise the one-process sum"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                     ${MPIEXEC_PREFLAGS} $<TARGET_FILE:gouge_mpi_exact_sum> ${MPIEXEC_POSTFLAGS})
    set_tests_properties("mpi: exact sums on ${np} ranks are bitwise the one-process sum" PROPERTIES
      LABELS mpi TIMEOUT 120 ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
  foreach(np 2 3)
    add_test(NAME "mpi: gouge run on ${np} processes is refused once with exit 2 until the distributed engine exists"
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/refuse_launch.sh ${MPIEXEC_EXECUTABLE}
                     $<TARGET_FILE:gouge> ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/demo.toml ${np})
    set_tests_properties("mpi: gouge run on ${np} processes is refused once with exit 2 until the distributed engine exists" PROPERTIES
      LABELS mpi TIMEOUT 120 ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
else()
  add_test(NAME mpi_tests_skipped
           COMMAND sh -c "echo 'MPI tests skipped: gouge was configured without MPI (GOUGE_MPI=${GOUGE_MPI}; tools/setup installs Open MPI)'; exit 77")
  set_tests_properties(mpi_tests_skipped PROPERTIES LABELS mpi SKIP_RETURN_CODE 77)
endif()

# Cluster sweeps (label slurm): a local single-node Slurm started by the test runs a two-run
# sweep written by tools/sweep --slurm as a job array (skipped, with the reason, without slurm-wlm).
add_test(NAME "slurm: a two-run sweep runs to completion as a job array on a local Slurm"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm/sweep_job_array.sh ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:gouge>)
set_tests_properties("slurm: a two-run sweep runs to completion as a job array on a local Slurm" PROPERTIES
  LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

add_test(NAME "a process of a Slurm step of two tasks is refused with exit 2 and said once"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm/refuse_step.sh $<TARGET_FILE:gouge> ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/demo.toml)
set_tests_properties("a process of a Slurm step of two tasks is refused with exit 2 and said once" PROPERTIES LABELS bad_input TIMEOUT 120)

# The Python analysis tools' tests, with Debian's system python3 (it has numpy, h5py, matplotlib).
set(GOUGE_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy, scipy, h5py and matplotlib")
add_test(NAME python_tools COMMAND ${GOUGE_PYTHON} -m unittest discover -s tools/tests -t .
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_tools PROPERTIES LABELS python)
# The accuracy-cost study's small variant (tools/accuracy_cost --smoke, docs/accuracy-cost.md):
# the analytic cases' errors must fall as the knobs tighten. One thread, a minute or two.
add_test(NAME accuracy_cost_smoke
         COMMAND ${GOUGE_PYTHON} -m tools.analysis.accuracy_cost --smoke --gouge $<TARGET_FILE:gouge>
                 --out ${CMAKE_CURRENT_BINARY_DIR}/accuracy_cost_smoke
                 --lock ${CMAKE_CURRENT_BINARY_DIR}/accuracy_cost_smoke.lock
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(accuracy_cost_smoke PROPERTIES LABELS "verification;python" TIMEOUT 600)

# libFuzzer targets for the scene, mesh and checkpoint readers (clang only; tools/fuzz/README.md),
# each built from its reader's own sources, so the fuzz build does not need the rest of the engine.
option(GOUGE_FUZZ "Build the libFuzzer targets gouge_fuzz_scene, gouge_fuzz_mesh and gouge_fuzz_checkpoint (needs clang)" OFF)
if(GOUGE_FUZZ)
  add_executable(gouge_fuzz_scene tools/fuzz/fuzz_scene.cpp engine/scene/scene_parser.cpp
                 engine/scene/toml_entry.cpp engine/scene/overrides.cpp
                 engine/scene/read_settings.cpp engine/scene/read_bodies.cpp
                 engine/scene/read_fault.cpp engine/scene/units.cpp)
  target_include_directories(gouge_fuzz_scene PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(gouge_fuzz_scene PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
  target_link_options(gouge_fuzz_scene PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(gouge_fuzz_scene PRIVATE tomlplusplus::tomlplusplus)
  # libFuzzer writes new inputs into its first corpus directory and crash files into the working
  # directory: both go to a scratch folder of the build, the seed folders are only read.
  set(GOUGE_FUZZ_SCENE_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/fuzz_scene_corpus)
  add_test(NAME fuzz_scene
           COMMAND sh -c "mkdir -p '${GOUGE_FUZZ_SCENE_CORPUS}' && exec \"$0\" \"$@\""
                   $<TARGET_FILE:gouge_fuzz_scene>
                   -max_total_time=30 -rss_limit_mb=2048 -max_len=65536
                   -artifact_prefix=${GOUGE_FUZZ_SCENE_CORPUS}/
                   ${GOUGE_FUZZ_SCENE_CORPUS}
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/bad_scenes
                   ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/verification
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_scene PROPERTIES LABELS fuzz)
  # The checkpoint reader (seal, HDF5 from memory, validation) on a world of its own: see
  # tools/fuzz/fuzz_checkpoint.cpp. CTest runs it for 20 s on a scratch corpus in the build
  # directory, seeded with a synthetic checkpoint the target writes there.
  add_executable(gouge_fuzz_checkpoint tools/fuzz/fuzz_checkpoint.cpp
                 engine/checkpoint/checkpoint.cpp engine/checkpoint/seal.cpp
                 engine/checkpoint/validate.cpp engine/checkpoint/paths.cpp)
  target_include_directories(gouge_fuzz_checkpoint PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(gouge_fuzz_checkpoint SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_compile_options(gouge_fuzz_checkpoint PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
  target_link_options(gouge_fuzz_checkpoint PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(gouge_fuzz_checkpoint PRIVATE ${HDF5_C_LIBRARIES})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_checkpoint_corpus)
  add_test(NAME fuzz_checkpoint
           COMMAND gouge_fuzz_checkpoint -max_total_time=20 -rss_limit_mb=2048 -max_len=65536
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz_checkpoint_corpus)
  set_tests_properties(fuzz_checkpoint PROPERTIES LABELS fuzz)
  # The .msh reader, Gmsh included (tools/fuzz/fuzz_mesh.cpp): the meshing sources, the grid
  # search of the overlap check and Gmsh. Its temporary copies go to a scratch TMPDIR; no leak
  # checks (Gmsh leaks on rejected files, and the checks make it 20x slower: tools/fuzz/README.md).
  file(GLOB GOUGE_FUZZ_MESH_SOURCES CONFIGURE_DEPENDS engine/mesh/msh_*.cpp
       engine/mesh/mesh_extract.cpp engine/mesh/mesh_check.cpp engine/mesh/gmsh_session.cpp)
  add_executable(gouge_fuzz_mesh tools/fuzz/fuzz_mesh.cpp ${GOUGE_FUZZ_MESH_SOURCES}
                 physics/grid_search.cpp)
  target_include_directories(gouge_fuzz_mesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(gouge_fuzz_mesh PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
  target_link_options(gouge_fuzz_mesh PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(gouge_fuzz_mesh PRIVATE gouge_gmsh spdlog::spdlog TBB::tbb)
  set(GOUGE_FUZZ_MESH_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/fuzz_mesh_corpus)
  add_test(NAME fuzz_mesh
           COMMAND sh -c "mkdir -p '${GOUGE_FUZZ_MESH_CORPUS}' '${GOUGE_FUZZ_MESH_CORPUS}_tmp' && TMPDIR='${GOUGE_FUZZ_MESH_CORPUS}_tmp' exec \"$0\" \"$@\""
                   $<TARGET_FILE:gouge_fuzz_mesh>
                   -max_total_time=30 -detect_leaks=0 -rss_limit_mb=2048 -max_len=65536
                   -artifact_prefix=${GOUGE_FUZZ_MESH_CORPUS}/
                   ${GOUGE_FUZZ_MESH_CORPUS}
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/meshes
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/bad_meshes
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz_mesh PROPERTIES LABELS fuzz)
endif()
