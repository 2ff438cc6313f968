find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "cello's tests need GoogleTest: install the Debian "
                      "package 'libgtest-dev'")
endif()
include(GoogleTest)

# --- unit tests (label unit) ---------------------------------------------
file(GLOB CELLO_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
add_executable(cello_unit_tests ${CELLO_UNIT_SOURCES})
target_link_libraries(cello_unit_tests PRIVATE cello_lib CGAL::CGAL GTest::gtest_main)
target_compile_definitions(cello_unit_tests PRIVATE
  CELLO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(cello_unit_tests
  PROPERTIES LABELS unit
  DISCOVERY_TIMEOUT 60)

set(CELLO_EXE $<TARGET_FILE:cello>)
set(PY ${CELLO_PYTHON})

# --- scene tests (label scene): a prm and the summary values it must give -
file(GLOB CELLO_SCENE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.prm)
foreach(prm ${CELLO_SCENE_TESTS})
  get_filename_component(name ${prm} NAME_WE)
  add_test(NAME scene.${name}
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/check_scene.py
            --cello ${CELLO_EXE} --prm ${prm}
            --expected ${CMAKE_CURRENT_SOURCE_DIR}/scenes/${name}.expected.json
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/${name})
  set_tests_properties(scene.${name} PROPERTIES LABELS scene)
endforeach()

# --- the compression scenes keep the properties the model implies -------
add_test(NAME scene.compression_properties
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/compression_properties.py
          --cello ${CELLO_EXE} --prms ${CMAKE_SOURCE_DIR}/prms
          --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/compression)
set_tests_properties(scene.compression_properties PROPERTIES LABELS scene)

# cello_scene_property_test(NAME SCRIPT PRM [ARGS...]): scenes/SCRIPT runs
# cello on prms/PRM (with ARGS) and checks what the physics implies.
function(cello_scene_property_test name script prm)
  add_test(NAME scene.${name}
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/${script}
            --cello ${CELLO_EXE} --prm ${CMAKE_SOURCE_DIR}/prms/${prm}
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/${name} ${ARGN})
  set_tests_properties(scene.${name} PROPERTIES LABELS scene)
endfunction()
cello_scene_property_test(tweezers_properties_and_fit tweezers_properties.py
  optical-tweezers.prm)
cello_scene_property_test(field_convergence field_convergence.py
  field-point-source.prm)
cello_scene_property_test(field_convergence_disc field_convergence.py
  field-point-source.prm --domain disc)
cello_scene_property_test(field_domains field_domains.py field-point-source.prm
  --mesh ${CMAKE_SOURCE_DIR}/meshes/substrate-square.msh)
cello_scene_property_test(field_time_order field_time_order.py
  field-point-source.prm)
cello_scene_property_test(field_samples field_samples.py field-point-source.prm)
cello_scene_property_test(field_positivity_and_balance
  field_positivity_and_balance.py field-point-source.prm)
# The shipped aggregation scenes sort (seeds 1-3 of the fixed field, 1-2 of
# the diffusion field; doc/validation.md has seeds 1-10 of both).
cello_scene_property_test(aggregation_properties aggregation_properties.py
  aggregation-fixed.prm --seeds 1 2 3 --weak --repeat)
cello_scene_property_test(aggregation_diffusion_properties
  aggregation_properties.py aggregation-diffusion.prm --seeds 1 2)
# A relative path in a --set is taken from the scene file's folder, as in
# the file itself, whatever the working directory.
add_test(NAME check.relative_mesh_path_in_a_set
  COMMAND ${CELLO_EXE} --check ${CMAKE_SOURCE_DIR}/prms/demo.prm
          --set "Cells/Mesh=../meshes/cell66.off"
  WORKING_DIRECTORY /)
set_tests_properties(check.relative_mesh_path_in_a_set PROPERTIES LABELS unit)
# The time grid in integers: a short last step lands on End time, outputs
# every Output interval / Time step steps and at the end; one step of 1e12 s
# (implicit Euler) is one step, with no loop over the outputs it spans.
add_test(NAME run.short_last_step_and_output_grid
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_steps.py
          --steps 11 --outputs 7
          --output ${CMAKE_CURRENT_BINARY_DIR}/run-output/short-last-step
          -- ${CELLO_EXE} ${CMAKE_SOURCE_DIR}/prms/demo.prm
          --set "Scene/End time=1.05e-5" --set "Scene/Output interval=2e-6")
add_test(NAME run.one_step_of_1e12_s
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_steps.py
          --steps 1 --field-steps 1 --outputs 2
          --output ${CMAKE_CURRENT_BINARY_DIR}/run-output/one-huge-step
          -- ${CELLO_EXE} ${CMAKE_SOURCE_DIR}/prms/field-point-source.prm
          --set "Scene/End time=1e12" --set "Scene/Time step=1e12"
          --set "Scene/Output interval=1e12"
          --set "Field/Diffusion/Time scheme=implicit Euler")
set_tests_properties(run.short_last_step_and_output_grid run.one_step_of_1e12_s
  PROPERTIES LABELS unit)
# The quasi-static solver against the overdamped relaxation of the red
# cell, and cheaper than it (deterministic node-step counts).
add_test(NAME scene.static_solver
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/static_solver.py
          --cello ${CELLO_EXE} --prms ${CMAKE_SOURCE_DIR}/prms
          --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/static-solver)
set_tests_properties(scene.static_solver PROPERTIES LABELS scene)
# The memory estimate against the measured peak RSS (doc/stability.md).
add_test(NAME scene.memory_estimate
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/memory_estimate.py
          --cello ${CELLO_EXE} --prms ${CMAKE_SOURCE_DIR}/prms
          --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/memory-estimate)
set_tests_properties(scene.memory_estimate PROPERTIES LABELS scene)
# Sorting needs differential adhesion (the quick phase diagram).
add_test(NAME study.sorting-phase
  COMMAND ${PY} ${CMAKE_SOURCE_DIR}/postprocess/sorting_phase_diagram.py
          --quick --check --cello ${CELLO_EXE}
          --output ${CMAKE_CURRENT_BINARY_DIR}/study-output/sorting-phase)
set_tests_properties(study.sorting-phase PROPERTIES LABELS study)
cello_scene_property_test(two_way_coupling two_way_coupling.py
  field-point-source.prm)
cello_scene_property_test(threads_bit_identical threads_bit_identical.py
  aggregation-fixed.prm)
# Every cell in contact with its neighbours (tests/data/packed_lattice.prm).
cello_scene_property_test(threads_bit_identical_packed threads_bit_identical.py
  ../tests/data/packed_lattice.prm --end-time 20)
# 4,000 packed cells: enough contacts (about 19,000 pushes a step) for
# contact's pushes to be added in parallel, by node shares.
cello_scene_property_test(threads_bit_identical_packed_4000
  threads_bit_identical.py ../tests/data/packed_lattice.prm --end-time 2
  --set "Cells/Number of cells=4000" --set "Cells/Scatter radii=20, 700"
  --set "Scene/Output interval=1")

# --- quick work-precision studies (prms/studies/, postprocess/study.py):
# the error falls as the cost rises, the observed orders are the expected
foreach(study integrators-free-cell compression-cell1-integrators field-time
        coupling-splitting tweezers-resolution rbc-static-overdamped)
  add_test(NAME study.${study}
    COMMAND ${PY} ${CMAKE_SOURCE_DIR}/postprocess/study.py --quick --check
            --cello ${CELLO_EXE}
            --output ${CMAKE_CURRENT_BINARY_DIR}/study-output
            ${CMAKE_SOURCE_DIR}/prms/studies/${study}.prm)
  set_tests_properties(study.${study} PROPERTIES LABELS study)
endforeach()
# --- the stability suite: hard cases, each with a broken variant that the
# same check must reject (tests/stability/stability_cases.py)
foreach(case time_step_limit stiff volume energy contact field nan_injection
        long_aggregation)
  add_test(NAME stability.${case}
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/stability/stability_cases.py
            --cello ${CELLO_EXE} --prms ${CMAKE_SOURCE_DIR}/prms
            --output ${CMAKE_CURRENT_BINARY_DIR}/stability-output ${case})
  set_tests_properties(stability.${case} PROPERTIES LABELS stability)
endforeach()

# --- fuzzed readers: libFuzzer harnesses built with clang, ASan and UBSan
# (tests/fuzz, an external project), each run for 20,000 inputs
find_program(CELLO_CLANGXX NAMES clang++ clang++-14)
if(CELLO_CLANGXX)
  include(ExternalProject)
  find_program(CELLO_CCACHE ccache)
  ExternalProject_Add(cello_fuzzers
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CELLO_CLANGXX}
               -DCMAKE_BUILD_TYPE=Release -DDEAL_II_DIR=${DEAL_II_DIR}
               -DCMAKE_CXX_COMPILER_LAUNCHER=${CELLO_CCACHE}
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  foreach(target prm mesh node_sets)
    add_test(NAME fuzz.${target}
      COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzer.py
              ${CMAKE_BINARY_DIR}/fuzz/fuzz_${target}
              ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target}
              ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${target}
              ${CMAKE_CURRENT_BINARY_DIR}/fuzz-work/${target} 20000)
    set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz)
  endforeach()
else()
  message(STATUS "clang++ not found: no fuzz tests (scripts/install-dependencies installs it)")
endif()

# The schema's property test: scenes drawn from the parameter declarations
# and mutations of the shipped scenes, each checked and run for 20 steps
# under a wall-time and an RSS limit (doc/stability.md; the long mode is
# the same script with --scenes 5000).
add_test(NAME fuzz.scenes
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/scene_fuzzer.py
          --cello ${CELLO_EXE} --prms ${CMAKE_SOURCE_DIR}/prms
          --output ${CMAKE_CURRENT_BINARY_DIR}/fuzz-work/scenes
          --scenes 200 --seed 1)
set_tests_properties(fuzz.scenes PROPERTIES LABELS fuzz RUN_SERIAL ON)

# The table "Values that are refused, and why" of doc/stability.md is the
# one tests/cli/bad_input_cases.cmake gives.
add_test(NAME doc.refused_values
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/refused_values.py
          --cases ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_cases.cmake
          --check ${CMAKE_SOURCE_DIR}/doc/stability.md)
set_tests_properties(doc.refused_values PROPERTIES LABELS unit)

# A study file with a misspelled entry is refused with its file and line.
add_test(NAME bad_input.study_misspelled_entry
  COMMAND ${PY} ${CMAKE_SOURCE_DIR}/postprocess/study.py --cello ${CELLO_EXE}
          --output ${CMAKE_CURRENT_BINARY_DIR}/study-output
          ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad/misspelled_study.prm)
set_tests_properties(bad_input.study_misspelled_entry PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "misspelled_study.prm:4: unknown entry 'Knob value'")

find_program(CELLO_MPIRUN NAMES mpirun mpiexec)
if(CELLO_MPIRUN)
  add_test(NAME mpi.same_field_on_two_ranks
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_same_field.py
            --cello ${CELLO_EXE} --mpirun ${CELLO_MPIRUN}
            --prm ${CMAKE_SOURCE_DIR}/prms/field-point-source.prm
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/mpi)
  set_tests_properties(mpi.same_field_on_two_ranks PROPERTIES LABELS mpi
    PROCESSORS 2)
  add_test(NAME mpi.same_coupled_run_on_two_ranks
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_same_coupled_run.py
            --cello ${CELLO_EXE} --mpirun ${CELLO_MPIRUN}
            --prm ${CMAKE_SOURCE_DIR}/prms/aggregation-diffusion.prm
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/mpi-coupled)
  # Point evaluation on two ranks, every domain type.
  add_test(NAME mpi.same_samples_on_two_ranks
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_same_samples.py
            --cello ${CELLO_EXE} --mpirun ${CELLO_MPIRUN}
            --prm ${CMAKE_SOURCE_DIR}/prms/field-point-source.prm
            --mesh ${CMAKE_SOURCE_DIR}/meshes/substrate-square.msh
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/mpi-samples)
  set_tests_properties(mpi.same_samples_on_two_ranks PROPERTIES LABELS mpi)
  set_tests_properties(mpi.same_coupled_run_on_two_ranks PROPERTIES LABELS mpi
    PROCESSORS 2)
  # Cells distributed over 1, 2 and 4 ranks: the run one rank makes, byte
  # for byte (the aggregation scenes, 10,000 packed cells).
  add_test(NAME mpi.distributed_cells_as_one_rank
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_distributed_cells.py
            --cello ${CELLO_EXE} --mpirun ${CELLO_MPIRUN}
            --prms ${CMAKE_SOURCE_DIR}/prms
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/mpi-distributed)
  set_tests_properties(mpi.distributed_cells_as_one_rank PROPERTIES
    LABELS "mpi;scene" PROCESSORS 2 RUN_SERIAL TRUE)
  # A run with distributed cells that fails on one rank: every rank stops,
  # that rank dumps its cells and writes summary.json (status failed).
  add_test(NAME mpi.failure_dump_of_the_failing_rank
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/mpi_failure_dump.py
            --cello ${CELLO_EXE} --mpirun ${CELLO_MPIRUN}
            --prms ${CMAKE_SOURCE_DIR}/prms
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/mpi-failure)
  set_tests_properties(mpi.failure_dump_of_the_failing_rank PROPERTIES
    LABELS "mpi;stability" PROCESSORS 2)
  # Checkpoints and restart: byte-identical continuation (threads 1/2,
  # ranks 1/2), SIGKILL then restart, the refusals.
  add_test(NAME mpi.restart_bit_identical
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/restart_bit_identical.py
            --cello ${CELLO_EXE} --mpirun ${CELLO_MPIRUN}
            --prms ${CMAKE_SOURCE_DIR}/prms
            --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/restart)
  set_tests_properties(mpi.restart_bit_identical PROPERTIES LABELS "mpi;scene"
    PROCESSORS 2 RUN_SERIAL TRUE)
  # Bad input under mpirun: one rank prints the error, once.
  add_test(NAME mpi.one_error_line_on_two_ranks
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.py
            --status 1 --fragment "misspelled_entry.prm:5: unknown entry"
            --output ${CMAKE_CURRENT_BINARY_DIR}/bad-input-output/mpi
            -- ${CELLO_MPIRUN} -np 2 --oversubscribe ${CELLO_EXE}
            ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad/misspelled_entry.prm)
  set_tests_properties(mpi.one_error_line_on_two_ranks PROPERTIES LABELS mpi
    PROCESSORS 2 ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
else()
  message(FATAL_ERROR "cello's MPI test needs mpirun: install the Debian "
                      "package 'openmpi-bin'")
endif()

# --- every shipped scene passes --check ----------------------------------
file(GLOB_RECURSE CELLO_SHIPPED_PRMS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/prms/*.prm)
# Study files are not scenes: study.py --validate checks them and every
# scene they would run.
list(FILTER CELLO_SHIPPED_PRMS EXCLUDE REGEX "/prms/studies/")
file(GLOB CELLO_STUDIES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/prms/studies/*.prm)
foreach(study ${CELLO_STUDIES})
  get_filename_component(name ${study} NAME)
  add_test(NAME check.studies/${name}
    COMMAND ${PY} ${CMAKE_SOURCE_DIR}/postprocess/study.py --validate
            --cello ${CELLO_EXE} ${study})
  set_tests_properties(check.studies/${name} PROPERTIES LABELS scene)
endforeach()
foreach(prm ${CELLO_SHIPPED_PRMS})
  file(RELATIVE_PATH name ${CMAKE_SOURCE_DIR}/prms ${prm})
  add_test(NAME check.prms/${name} COMMAND ${CELLO_EXE} --check --quiet ${prm})
  set_tests_properties(check.prms/${name} PROPERTIES LABELS scene)
endforeach()

# --- the default run writes the whole output contract --------------------
# SIGINT/SIGTERM stop a run at a step boundary with status "interrupted";
# SIGKILL leaves whole frames; no .tmp or stale failure/ survives a new run.
add_test(NAME output_contract.interruptions
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/interruptions.py
          --cello ${CELLO_EXE} --prm ${CMAKE_SOURCE_DIR}/prms/demo.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/contract-output/interruptions)
set_tests_properties(output_contract.interruptions PROPERTIES LABELS scene)
# A full disk: the first file that could not be written is named, the
# frames before it are whole (a tmpfs mounted for the test; skipped, 77,
# where mounting is not allowed).
add_test(NAME output_contract.disk_full
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/disk_full.py
          --cello ${CELLO_EXE} --prm ${CMAKE_SOURCE_DIR}/prms/demo.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/contract-output/disk-full)
set_tests_properties(output_contract.disk_full PROPERTIES LABELS scene
  SKIP_RETURN_CODE 77)
# Output/Format = both: cells.h5 and cells.xdmf hold what the .vtp do.
add_test(NAME output_contract.hdf5_trajectory
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/hdf5_trajectory.py
          --cello ${CELLO_EXE} --prm ${CMAKE_SOURCE_DIR}/prms/demo.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/contract-output/hdf5-trajectory)
set_tests_properties(output_contract.hdf5_trajectory PROPERTIES LABELS scene)
# ParaView reads the .vtp (type names), the field's .pvtu and the HDF5
# trajectory (skipped, 77, without Debian's paraview and python3-paraview).
add_test(NAME output_contract.paraview_open
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/paraview_open.py
          --cello ${CELLO_EXE} --prm ${CMAKE_SOURCE_DIR}/prms/aggregation-diffusion.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/contract-output/paraview-open)
set_tests_properties(output_contract.paraview_open PROPERTIES LABELS scene
  SKIP_RETURN_CODE 77)
# The timings of summary.json add up to the loop's wall time (2 %).
add_test(NAME scene.timing_sum
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/timing_sum.py
          --cello ${CELLO_EXE} --prms ${CMAKE_SOURCE_DIR}/prms
          --output ${CMAKE_CURRENT_BINARY_DIR}/scene-output/timing-sum)
set_tests_properties(scene.timing_sum PROPERTIES LABELS scene)
add_test(NAME output_contract.demo
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_output_contract.py
          --cello ${CELLO_EXE} --prm ${CMAKE_SOURCE_DIR}/prms/demo.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/contract-output/demo)
set_tests_properties(output_contract.demo PROPERTIES LABELS scene
  FIXTURES_SETUP demo_output)
add_test(NAME output_contract.field-point-source
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_output_contract.py
          --cello ${CELLO_EXE} --prm ${CMAKE_SOURCE_DIR}/prms/field-point-source.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/contract-output/field-point-source)
set_tests_properties(output_contract.field-point-source PROPERTIES LABELS scene)
add_test(NAME postprocess.plot_statistics
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_png.py
          ${CMAKE_CURRENT_BINARY_DIR}/contract-output/demo/statistics.png --
          ${PY} ${CMAKE_SOURCE_DIR}/postprocess/plot_statistics.py
          ${CMAKE_CURRENT_BINARY_DIR}/contract-output/demo)
set_tests_properties(postprocess.plot_statistics PROPERTIES LABELS scene
  FIXTURES_REQUIRED demo_output)

# The default scene of scripts/run: its output contract, and the Fig. 5
# and time-series figures its postprocess script draws.
add_test(NAME output_contract.aggregation-diffusion
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_output_contract.py
          --cello ${CELLO_EXE}
          --prm ${CMAKE_SOURCE_DIR}/prms/aggregation-diffusion.prm
          --output ${CMAKE_CURRENT_BINARY_DIR}/contract-output/aggregation-diffusion)
set_tests_properties(output_contract.aggregation-diffusion PROPERTIES
  LABELS scene FIXTURES_SETUP aggregation_output)
foreach(png fig5_top_views aggregation_series)
  add_test(NAME postprocess.aggregation_figures.${png}
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_png.py
            ${CMAKE_CURRENT_BINARY_DIR}/contract-output/aggregation-diffusion/${png}.png --
            ${PY} ${CMAKE_SOURCE_DIR}/postprocess/aggregation_figures.py
            ${CMAKE_CURRENT_BINARY_DIR}/contract-output/aggregation-diffusion)
  # Both run the script that writes both figures into one directory.
  set_tests_properties(postprocess.aggregation_figures.${png} PROPERTIES
    LABELS scene FIXTURES_REQUIRED aggregation_output
    RESOURCE_LOCK aggregation_figures)
endforeach()

# --- doc/parameters.md is what the program prints ------------------------
add_test(NAME doc.parameters_md_is_current
  COMMAND ${CMAKE_COMMAND} -DCELLO=${CELLO_EXE}
          -DEXPECTED=${CMAKE_SOURCE_DIR}/doc/parameters.md
          -DACTUAL=${CMAKE_CURRENT_BINARY_DIR}/parameters.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_parameters_md.cmake)
set_tests_properties(doc.parameters_md_is_current PROPERTIES LABELS unit)

# --- bad input: exit status and message (label unit) ---------------------
# cello_bad_input(NAME FRAGMENT ARGS...): cello ARGS must exit with status 1,
# print FRAGMENT on stderr and create no output directory.
function(cello_bad_input name fragment)
  add_test(NAME bad_input.${name}
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.py
            --status 1 --fragment ${fragment}
            --output ${CMAKE_CURRENT_BINARY_DIR}/bad-input-output/${name}
            -- ${CELLO_EXE} ${ARGN})
  set_tests_properties(bad_input.${name} PROPERTIES LABELS unit)
endfunction()
# The same for a command that names its own --output (the case tested).
function(cello_bad_output name fragment)
  add_test(NAME bad_input.${name}
    COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.py
            --status 1 --fragment ${fragment} --no-output-option
            --output ${CMAKE_CURRENT_BINARY_DIR}/bad-input-output/${name}
            -- ${CELLO_EXE} ${ARGN})
  set_tests_properties(bad_input.${name} PROPERTIES LABELS unit)
endfunction()
# A run that must stop (exit status 2, summary.json "failed"): a node
# stepping farther than the contact distance in one step.
add_test(NAME run_stop.node_step_beyond_contact_distance
  COMMAND ${PY} ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_run_stop.py
          --fragment "more than Contact/Distance"
          --output ${CMAKE_CURRENT_BINARY_DIR}/run-stop-output/node-step
          -- ${CELLO_EXE} ${CMAKE_SOURCE_DIR}/prms/aggregation-fixed.prm
          --set "Random motility/Force=2000" --set "Scene/End time=1")
set_tests_properties(run_stop.node_step_beyond_contact_distance PROPERTIES
  LABELS unit)
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_cases.cmake)
