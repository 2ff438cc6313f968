# One test per kind of bad input (issue: bad input is refused, clearly and
# early). Each names the file and line, or the entry, and what is allowed.
cello_bad_input(misspelled_entry
  "misspelled_entry.prm:5: unknown entry 'End tme' in section 'Scene' (did you mean 'End time'?)"
  ${BAD}/misspelled_entry.prm)
cello_bad_input(unknown_section
  "unknown_section.prm:4: unknown section 'Gravty' (did you mean 'Gravity'?)"
  ${BAD}/unknown_section.prm)
cello_bad_input(value_outside_pattern
  "pattern_mismatch.prm:2: entry 'Scene/Time step' = '-1e-3' is not allowed: expected a real number in [0, inf)"
  ${BAD}/pattern_mismatch.prm)
cello_bad_input(value_out_of_range
  "zero_time_step.prm:2: entry 'Scene/Time step' = '0': must be positive"
  ${BAD}/zero_time_step.prm)
cello_bad_input(unknown_effect
  "unknown effect 'gravit' (did you mean 'gravity'?)"
  ${BAD}/unknown_effect.prm)
# The full list is checked against the registry in unit/scene_test.cc.
cello_bad_input(unknown_effect_lists_known
  "; known effects: '"
  ${BAD}/unknown_effect.prm)
cello_bad_input(unknown_selection_value
  "unknown integrator 'semi-implicit Eular' (did you mean 'semi-implicit Euler'?)"
  ${BAD}/not_a_selection.prm)
cello_bad_input(missing_mesh_file
  "missing_mesh.prm:2: entry 'Cells/Mesh' = 'no_such_mesh.off': cannot open mesh file"
  ${BAD}/missing_mesh.prm)
cello_bad_input(broken_mesh_file
  "open_tetrahedron.off: open surface"
  ${BAD}/open_mesh.prm)
cello_bad_input(missing_prm_file
  "cannot open parameter file '${BAD}/no_such_scene.prm'"
  ${BAD}/no_such_scene.prm)
cello_bad_input(unclosed_subsection
  "unclosed_subsection.prm:1: 'subsection Scene' is never closed with 'end'"
  ${BAD}/unclosed_subsection.prm)
cello_bad_input(binary_file
  "binary.prm:2: not a text file"
  ${BAD}/binary.prm)
cello_bad_input(malformed_set
  "--set 'Scene/End time': expected \"Section/Subsection/Entry=value\""
  ${CMAKE_SOURCE_DIR}/prms/demo.prm --set "Scene/End time")
cello_bad_input(set_unknown_entry
  "--set Scene/Ende time=1: unknown entry 'Ende time' in section 'Scene' (did you mean 'End time'?)"
  ${CMAKE_SOURCE_DIR}/prms/demo.prm --set "Scene/Ende time=1")
cello_bad_input(set_value_outside_pattern
  "--set Output/VTK=maybe: entry 'Output/VTK' = 'maybe' is not allowed: expected true or false"
  ${CMAKE_SOURCE_DIR}/prms/demo.prm --set "Output/VTK=maybe")
cello_bad_input(unknown_option
  "unknown option '--quite' (did you mean '--quiet'?)"
  ${CMAKE_SOURCE_DIR}/prms/demo.prm --quite)
cello_bad_input(print_parameters_format
  "--print-parameters 'yaml': expected 'prm', 'json' or 'md'"
  --print-parameters yaml)
cello_bad_input(bad_node_set
  "bad_node_set.prm:5: entry 'Fixed nodes/Node set' = 'lowest 500 along z': node set 'lowest 500 along z': K must be from 1 to the number of nodes (12)"
  ${BAD}/bad_node_set.prm)
cello_bad_input(time_step_above_stability_limit
  "unstable_time_step.prm:3: entry 'Scene/Time step' = '1e-2': is above the explicit stability limit"
  ${BAD}/unstable_time_step.prm)
cello_bad_input(broken_substrate_mesh
  "broken_substrate_mesh.prm:12: entry 'Field/Diffusion/Mesh file' = 'broken_substrate.msh': is not a readable 2D gmsh mesh of quadrilaterals"
  ${BAD}/broken_substrate_mesh.prm)
cello_bad_input(threads_out_of_range
  "--threads 0: expected a whole number from 1 to 1024"
  --threads 0 ${CMAKE_SOURCE_DIR}/prms/demo.prm)
# Files that are no files, and files too large: refused before reading,
# never read without end (/dev/zero has no end of line).
cello_bad_input(device_as_scene
  "cannot open parameter file '/dev/zero': not a regular file"
  /dev/zero)
cello_bad_input(directory_as_scene
  "cannot open parameter file '${BAD}': it is a directory"
  ${BAD})
execute_process(COMMAND truncate -s 17M ${CMAKE_CURRENT_BINARY_DIR}/huge.prm)
cello_bad_input(huge_scene
  "huge.prm': too large for a parameter file"
  ${CMAKE_CURRENT_BINARY_DIR}/huge.prm)
cello_bad_input(empty_scene
  "empty.prm: no entries (an empty or truncated scene file)"
  ${BAD}/empty.prm)

# Values the patterns allow that would do harm, each refused at its cause
# (issue: every value cello accepts runs safely). doc/stability.md lists
# them ("Values that are refused, and why"; tests/cli/refused_values.py
# checks that the list is this file's: the cases from here to the end,
# each with the '# why:' comment above it).
set(DEMO ${CMAKE_SOURCE_DIR}/prms/demo.prm)
set(FIXED ${CMAKE_SOURCE_DIR}/prms/aggregation-fixed.prm)
set(FIELD ${CMAKE_SOURCE_DIR}/prms/field-point-source.prm)
set(SCALE ${CMAKE_SOURCE_DIR}/prms/population-100k.prm)
string(REPEAT "1" 100000 CELLO_LONG_NUMBER)
string(REPEAT "n" 300 CELLO_LONG_NAME)
# why: outputs come at the end of steps; an interval below one step used to
#   loop for ever (the next output time no longer moved)
cello_bad_input(output_interval_below_time_step
  "entry 'Scene/Output interval' = '1e-30': is shorter than Scene/Time step"
  ${DEMO} --set "Scene/Output interval=1e-30")
# why: outputs are counted in steps; the two nearest multiples are named (a
#   default interval is rounded to the grid, with a note)
cello_bad_input(output_interval_off_the_step_grid
  "is not a whole multiple of Scene/Time step = 1e-06 s (outputs come at the end of steps)"
  ${DEMO} --set "Scene/Output interval=1.5e-6")
# why: the step counter is an integer computed once; beyond 2^53 steps End
#   time / Time step is no longer exact (it used to wrap to 0 steps and say
#   'completed')
cello_bad_input(more_steps_than_the_counter_holds
  "at most 9.0072e+15 (2^53, the exact range of the step counter) are allowed: with this Time step, End time <= 9.0072e+09 s"
  ${DEMO} --set "Scene/End time=1e30")
# why: the same limit met from the other side: the message names the number of
#   steps
cello_bad_input(time_step_too_small_for_the_end_time
  "entry 'Scene/End time' = '1': needs 2e+19 steps of Scene/Time step = 5e-20 s"
  ${DEMO} --set "Scene/End time=1" --set "Scene/Time step=5e-20")
# why: the memory estimate (before anything is allocated) exceeds the memory
#   available; the entry that drives it is named
cello_bad_input(field_too_large_for_the_memory
  "entry 'Field/Diffusion/Refinement' = '14': the scene would need about"
  ${FIELD} --set "Field/Diffusion/Refinement=14")
# why: as above, driven by the number of nodes
cello_bad_input(population_too_large_for_the_memory
  "entry 'Cells/Number of cells' = '10000000': the scene would need about"
  ${FIXED} --set "Cells/Number of cells=10000000")
# why: as above, driven by the cell pairs within the interaction range:
#   every pair of 100,000 cells and their contact pushes (found by the
#   schema fuzzer: Contact/Distance = 4e299 took 3 GB and more)
cello_bad_input(cell_pairs_too_many_for_the_memory
  "entry 'Contact/Distance' = '1e300': the scene would need about"
  ${SCALE} --set "Contact/Distance=1e300" --set "Scene/Memory limit=2")
# why: the field samples are written at the end whatever the field (found
#   by the schema fuzzer: 17 million samples of Field/Type = none took 3 GB)
cello_bad_input(field_samples_too_many_for_the_memory
  "entry 'Output/Field samples' = '2069': the scene would need about"
  ${DEMO} --set "Output/Field samples=2069" --set "Scene/Memory limit=2")
# why: Scene/Memory limit caps the estimate below the memory available
cello_bad_input(memory_limit
  "entry 'Scene/Memory limit' = '0.001': the scene would need about"
  ${DEMO} --set "Scene/Memory limit=0.001")
# why: cells that start inside each other cannot be separated by a contact
#   force that acts only within Contact/Distance
cello_bad_input(cells_overlapping_at_the_start
  "entry 'Cells/Spacing' = '6': cells 0 and 7 overlap at t = 0"
  ${FIXED} --set "Cells/Placement=lattice" --set "Cells/Spacing=6"
  --set "Cells/Clump cells=0")
# why: a response to the gradient of no field pulls nothing: the scene would
#   silently lack its chemotaxis
cello_bad_input(chemotaxis_without_a_field
  "entry 'Chemotaxis/Response' = 'saturating': follows the field's gradient, but Field/Type = none has none"
  ${FIXED} --set "Field/Type=none")
# why: the last value would win silently; an include and a --set may still
#   override
cello_bad_input(entry_set_twice
  "duplicate_entry.prm:4: entry 'Scene/End time' is set again (first at line 3)"
  ${BAD}/duplicate_entry.prm)
# why: the header counts what is read; extra lines mean a truncated count or a
#   corrupt file
cello_bad_input(mesh_with_more_lines_than_its_header
  "extra_facet_lines.off:11: more lines than the header's 4 vertices and 4 facets"
  ${BAD}/extra_facet_lines.prm)
# why: the chain of includes is named, from the including line
cello_bad_input(include_loop
  "loop_b.prm:4: 'include loop_a.prm' makes a loop: ${BAD}/loop_a.prm → ${BAD}/loop_b.prm → ${BAD}/loop_a.prm"
  ${BAD}/loop_a.prm)
# why: the including line is named
cello_bad_input(missing_include
  "missing_include.prm:4: 'include no_such_base.prm': cannot open parameter file"
  ${BAD}/missing_include.prm)
# why: a UTF-8 byte order mark is skipped, not shown as an invisible character
cello_bad_input(byte_order_mark
  "bom.prm:1: unknown section 'Scne' (did you mean 'Scene'?)"
  ${BAD}/bom.prm)
# why: a value over 80 characters is echoed as its first 60 and its length,
#   not whole
cello_bad_input(huge_number_abbreviated
  "… (100000 characters)' is not allowed: expected a real number"
  ${DEMO} --set "Scene/End time=${CELLO_LONG_NUMBER}")
# why: the name becomes a folder and file names: refused at --check, not at
#   run time
cello_bad_input(name_too_long
  "entry 'Scene/Name' = 'nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn… (300 characters)': is 300 characters long"
  ${DEMO} --set "Scene/Name=${CELLO_LONG_NAME}")
# why: a NaN or inf row is named, not counted away
cello_bad_input(fit_data_not_finite
  "nan_fit.csv:1: 'nan' is not a finite number"
  fit ${CMAKE_SOURCE_DIR}/prms/optical-tweezers.prm ${BAD}/nan_fit.csv)
# why: an empty --output would write into the working directory
cello_bad_output(empty_output_directory
  "--output needs a directory (it was given an empty one)"
  ${DEMO} --output=)
# why: caught at --check, before the run
cello_bad_output(output_directory_is_a_file
  "--output: '${BAD}/empty.prm' is a file, not a directory"
  ${DEMO} --output ${BAD}/empty.prm)
# why: probed at --check, before the run
cello_bad_output(output_directory_not_writable
  "--output: cannot write '/proc/cello-output'"
  --check ${DEMO} --output /proc/cello-output)
# why: a cell larger than a km overflows its own areas and volumes (found
#   by the schema fuzzer under UBSan: 1.7e308 µm reached the pair grid as
#   an integer overflow)
cello_bad_input(cell_radius_beyond_a_km
  "entry 'Cells/Radius' = '1.7e308': is larger than 1e9 µm (a km)"
  ${FIXED} --set "Cells/Radius=1.7e308")
# why: the same for where the cells are put
cello_bad_input(cells_placed_beyond_a_km
  "entry 'Cells/Placement' = 'lattice': places a node at (-2.5e+300, -2.5e+300, 5) µm, farther than 1e9 µm from the origin"
  ${FIXED} --set "Cells/Spacing=1e300" --set "Cells/Placement=lattice"
  --set "Cells/Clump cells=0")
