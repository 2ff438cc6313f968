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
