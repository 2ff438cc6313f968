# libFuzzer harnesses for cello's readers, built with clang and the address
# and undefined-behaviour sanitizers (Debian's clang and libclang-rt-dev).
# A separate project, configured by the main build as an external project,
# because the main build uses GCC. Only the sources the readers need are
# compiled here: parameters, prm files, surface meshes, node sets.
cmake_minimum_required(VERSION 3.20)
project(cello_fuzzers CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CELLO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
# The resolver validates through deal.II's ParameterHandler: its headers
# and its release library, without DEAL_II_SETUP_TARGET (whose flags are
# GCC's).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})

set(SANITIZE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_library(cello_readers STATIC
  ${CELLO_ROOT}/source/base/exceptions.cc
  ${CELLO_ROOT}/source/base/input_file.cc
  ${CELLO_ROOT}/source/base/spelling.cc
  ${CELLO_ROOT}/source/base/parameter_schema.cc
  ${CELLO_ROOT}/source/base/parameter_values.cc
  ${CELLO_ROOT}/source/base/prm_reader.cc
  ${CELLO_ROOT}/source/base/parameter_handler.cc
  ${CELLO_ROOT}/source/base/parameter_markdown.cc
  ${CELLO_ROOT}/source/geometry/surface_mesh.cc
  ${CELLO_ROOT}/source/geometry/mesh_io.cc
  ${CELLO_ROOT}/source/geometry/text_mesh_readers.cc
  ${CELLO_ROOT}/source/geometry/node_sets.cc)
target_include_directories(cello_readers PUBLIC ${CELLO_ROOT}/include)
target_include_directories(cello_readers SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(cello_readers PUBLIC Eigen3::Eigen CGAL::CGAL
                                           ${DEAL_II_LIBRARIES_RELEASE})
# The library is instrumented for coverage and the sanitizers, without
# libFuzzer's main.
target_compile_options(cello_readers PUBLIC -g -O1
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
target_link_options(cello_readers PUBLIC -fsanitize=address,undefined)

foreach(target fuzz_prm fuzz_mesh fuzz_node_sets)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE cello_readers)
  target_compile_options(${target} PRIVATE ${SANITIZE})
  target_link_options(${target} PRIVATE ${SANITIZE})
endforeach()
