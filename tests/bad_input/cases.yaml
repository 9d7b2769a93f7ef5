# The bad-input catalogue (docs/bad-input.md). One entry a case:
#   name     unique id (doctest subcase: test_bad_input -sc=NAME)
#   about    what is wrong with the input
#   run      sortcell's arguments; {dir} = tests/bad_input, {configs} = configs/,
#            {state} = the scratch state folder, {tmp} = scratch folder of generated inputs
#            @FILE (after expansion) stands for the words of FILE, as arguments of <= 64 KiB
#   stdin    file fed on standard input (default /dev/null)
#   generate {file, text, bytes[, newline]}: writes {tmp}/FILE, TEXT repeated up to BYTES
#   put      {STATE_FILE: CASE_FILE}: replaces a stored file of the scratch state first
#   exit     expected exit code (0 done, 1 user error, 2 internal)
#   stderr   regex the first line of stderr must match (absent: stderr must be empty)
#   stdout   regex stdout must match (JSON on stdout must also be valid UTF-8)
#   set_aside stored files the case may move to FILE.corrupt-1 (byte for byte)
# Every case also checks that no stored file (rule base, world, inputs) changed.

# --- cell configs: sortcell config check ---------------------------------------------
- name: config_syntax_unclosed_bracket
  about: a flow list that is never closed
  run: [config, check, '{dir}/config/syntax_unclosed_bracket.yaml']
  exit: 1
  stderr: 'syntax_unclosed_bracket\.yaml:6:1: error: YAML syntax: end of map flow not found'
- name: config_syntax_tab_indent
  about: a tab used for indentation
  run: [config, check, '{dir}/config/syntax_tab_indent.yaml']
  exit: 1
  stderr: 'syntax_tab_indent\.yaml:4:\d+: error: YAML syntax'
- name: config_syntax_bad_indent
  about: a key indented deeper than its sibling
  run: [config, check, '{dir}/config/syntax_bad_indent.yaml']
  exit: 1
  stderr: 'syntax_bad_indent\.yaml:5:5: error: YAML syntax'
- name: config_not_a_map
  about: a list where the config map belongs
  run: [config, check, '{dir}/config/not_a_map.yaml']
  exit: 1
  stderr: 'not_a_map\.yaml:2:1: error: a cell config is a map'
- name: config_empty
  about: an empty file
  run: [config, check, '{dir}/config/empty.yaml']
  exit: 1
  stderr: 'config/empty\.yaml: error: a cell config is a map'
- name: config_binary
  about: NUL and other bytes that are not text
  run: [config, check, '{dir}/config/binary.yaml']
  exit: 1
  stderr: 'config/binary\.yaml:4:1: error: the file holds binary data, not YAML text'
- name: config_missing_file
  about: a config path that does not exist
  run: [config, check, '{dir}/config/no_such_config.yaml']
  exit: 1
  stderr: 'no_such_config\.yaml'
- name: config_unknown_top_key
  about: a typo of 'plugins'
  run: [config, check, '{dir}/config/unknown_top_key.yaml']
  exit: 1
  stderr: "unknown_top_key\\.yaml:2:1: error: unknown key 'plugin' in the config \\(known: "
- name: config_unknown_cell_key
  about: a typo in the cell section
  run: [config, check, '{dir}/config/unknown_cell_key.yaml']
  exit: 1
  stderr: "unknown_cell_key\\.yaml:4:3: error: unknown key 'hieght' in cell"
- name: config_unknown_role
  about: a role the kernel does not have
  run: [config, check, '{dir}/config/unknown_role.yaml']
  exit: 1
  stderr: "unknown_role\\.yaml:4:3: error: unknown key 'gripper' in plugins"
- name: config_unknown_plugin
  about: a plugin name nobody ships
  run: [config, check, '{dir}/config/unknown_plugin.yaml']
  exit: 1
  stderr: "unknown_plugin\\.yaml:4:15: error: plugins\\.recogniser: plugin 'no_such_recogniser' not found; tried:"
- name: config_wrong_interface
  about: a SpeechIO plugin in the recogniser's role
  run: [config, check, '{dir}/config/wrong_interface.yaml']
  exit: 1
  stderr: "wrong_interface\\.yaml:3:15: error: plugins\\.recogniser: plugin 'text' implements sortcell\\.SpeechIO, but this role needs sortcell\\.Recogniser"
- name: config_plugin_missing_name
  about: a plugin entry without 'plugin'
  run: [config, check, '{dir}/config/plugin_missing_name.yaml']
  exit: 1
  stderr: "plugin_missing_name\\.yaml:3:11: error: plugins\\.speech: missing key 'plugin'"
- name: config_plugin_entry_list
  about: a list where a plugin name or map belongs
  run: [config, check, '{dir}/config/plugin_entry_list.yaml']
  exit: 1
  stderr: 'plugin_entry_list\.yaml:3:11: error: plugins\.speech: expected a plugin name or'
- name: config_param_wrong_type
  about: a word where a bool parameter belongs
  run: [config, check, '{dir}/config/param_wrong_type.yaml']
  exit: 1
  stderr: "param_wrong_type\\.yaml:3:41: error: plugin 'text': parameter 'echo': expected bool"
- name: config_param_unknown
  about: a parameter the plugin does not declare
  run: [config, check, '{dir}/config/param_unknown.yaml']
  exit: 1
  stderr: "param_unknown\\.yaml:3:35: error: plugin 'text': unknown parameter 'ecko' \\(known: "
- name: config_params_not_map
  about: params given as a list
  run: [config, check, '{dir}/config/params_not_map.yaml']
  exit: 1
  stderr: "params_not_map\\.yaml:3:\\d+: error: plugin 'topic-tree': parameters must be a map"
- name: config_param_bad_choice
  about: a value outside a parameter's choices
  run: [config, check, '{dir}/config/param_bad_choice.yaml']
  exit: 1
  stderr: "param_bad_choice\\.yaml:3:\\d+: error: plugin 'topic-tree': parameter 'on_corrupt': value 'delete' is not one of: set_aside, fail"
- name: config_version_future
  about: a config version this sortcell does not read
  run: [config, check, '{dir}/config/version_future.yaml']
  exit: 1
  stderr: 'version_future\.yaml:1:10: error: version: this sortcell reads config version 1'
- name: config_version_not_number
  about: a word as the version
  run: [config, check, '{dir}/config/version_not_number.yaml']
  exit: 1
  stderr: 'version_not_number\.yaml:1:10: error: version: expected a number'
- name: config_missing_plugins
  about: no plugins section at all
  run: [config, check, '{dir}/config/missing_plugins.yaml']
  exit: 1
  stderr: "missing_plugins\\.yaml:1:1: error: missing key 'plugins'"
- name: config_missing_arm_file
  about: an arm description that does not exist
  run: [config, check, '{dir}/config/missing_arm_file.yaml']
  exit: 1
  stderr: 'missing_arm_file\.yaml:3:8: error: cell\.arm: file .*no_such_arm\.urdf does not exist'
- name: config_missing_world_file
  about: a world spec that does not exist
  run: [config, check, '{dir}/config/missing_world_file.yaml']
  exit: 1
  stderr: 'missing_world_file\.yaml:3:10: error: cell\.world: file .*no_such_world\.yaml does not exist'
- name: config_missing_camera_file
  about: a camera.yaml that does not exist (named at the config's line)
  run: [config, check, '{dir}/config/missing_camera_file.yaml']
  exit: 1
  stderr: 'missing_camera_file\.yaml:3:11: error: cell\.camera: file .*no_such_camera\.yaml does not exist'
- name: config_missing_library
  about: an explicit plugin library path that does not exist
  run: [config, check, '{dir}/config/missing_library.yaml']
  exit: 1
  stderr: "missing_library\\.yaml:3:11: error: plugins\\.speech: .*libsortcell_text\\.so: plugin library 'text' does not exist"
- name: config_slot_unknown_location
  about: a slot word the cell does not know
  run: [config, check, '{dir}/config/slot_unknown_location.yaml']
  exit: 1
  stderr: "slot_unknown_location\\.yaml:5:5: error: cell\\.slots: unknown location 'up'"
- name: config_slot_two_numbers
  about: a slot position with two numbers
  run: [config, check, '{dir}/config/slot_two_numbers.yaml']
  exit: 1
  stderr: 'slot_two_numbers\.yaml:4:11: error: cell\.slots\.left: expected a list of 3 numbers'
- name: config_table_not_numbers
  about: words where the table corner's numbers belong
  run: [config, check, '{dir}/config/table_not_numbers.yaml']
  exit: 1
  stderr: 'table_not_numbers\.yaml:3:17: error: cell\.table\.min: expected a number'
- name: config_safe_height_string
  about: a word as the safe height
  run: [config, check, '{dir}/config/safe_height_string.yaml']
  exit: 1
  stderr: 'safe_height_string\.yaml:3:16: error: cell\.safe_height: expected a number'
- name: config_language_unknown
  about: a language the cell does not speak
  run: [config, check, '{dir}/config/language_unknown.yaml']
  exit: 1
  stderr: 'language_unknown\.yaml:3:13: error: cell\.language: expected en or zh'
- name: config_untrusted_not_bool
  about: allow_untrusted_plugins that is not a bool
  run: [config, check, '{dir}/config/untrusted_not_bool.yaml']
  exit: 1
  stderr: 'untrusted_not_bool\.yaml:2:26: error: allow_untrusted_plugins: expected true or false'
- name: config_several_problems
  about: three problems; all are reported, the first comes first
  run: [config, check, '{dir}/config/several_problems.yaml']
  exit: 1
  stderr: "several_problems\\.yaml:3:1: error: unknown key 'colour' in the config"

# --- camera.yaml: sortcell recognise --camera ----------------------------------------
- name: camera_missing_fx
  about: a required intrinsic is missing
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/missing_fx.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: "missing_fx\\.yaml:2:1: error: camera: missing key 'fx'"
- name: camera_transform_15_numbers
  about: T_robot_camera with 15 numbers
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/transform_15_numbers.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'transform_15_numbers\.yaml:8:17: error: T_robot_camera: expected 16 numbers \(row-major\), found 15'
- name: camera_transform_last_row
  about: a last row that is not 0 0 0 1
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/transform_last_row.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'transform_last_row\.yaml:8:17: error: T_robot_camera: the last row must be 0 0 0 1'
- name: camera_transform_not_rotation
  about: a scaled rotation part
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/transform_not_rotation.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'transform_not_rotation\.yaml:8:17: error: T_robot_camera: the rotation part is not a rotation'
- name: camera_transform_short_row
  about: a nested 4x4 list with a row of 3
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/transform_short_row.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'transform_short_row\.yaml:10:5: error: T_robot_camera row: expected 4 numbers, found 3'
- name: camera_transform_nan
  about: a NaN in the transform
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/transform_nan.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'transform_nan\.yaml:8:17: error: T_robot_camera: numbers must be finite'
- name: camera_focal_negative
  about: a negative focal length
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/focal_negative.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'focal_negative\.yaml:4:5: error: focal lengths must be positive'
- name: camera_width_fraction
  about: a fractional image width
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/width_fraction.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'width_fraction\.yaml:2:8: error: width: expected a positive integer'
- name: camera_cx_word
  about: a word where cx belongs
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/cx_word.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: "cx_word\\.yaml:6:5: error: cx: expected a number, found 'centre'"
- name: camera_unknown_key
  about: a key a camera.yaml does not have
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/unknown_key.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: "unknown_key\\.yaml:8:1: error: camera: unknown key 'fz'"
- name: camera_syntax
  about: a flow list that is never closed
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/syntax_unclosed_bracket.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'syntax_unclosed_bracket\.yaml:10:1: error: end of sequence flow not found'
- name: camera_not_a_map
  about: a bare list of numbers
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/not_a_map.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'camera/not_a_map\.yaml:2:1: error: camera: expected a map with width, height'
- name: camera_empty
  about: an empty camera.yaml
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/camera/empty.yaml', '{dir}/pcd/good_tiny.pcd']
  exit: 1
  stderr: 'camera/empty\.yaml: error: camera: expected a map'

# --- point clouds: sortcell recognise SCENE.pcd ----------------------------------------
- name: pcd_truncated_ascii
  about: the header declares 10 points, the body holds 3
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/truncated_ascii.pcd']
  exit: 1
  stderr: 'truncated_ascii\.pcd: error: (cannot read the PCD data|truncated PCD).*10 points'
- name: pcd_truncated_binary
  about: a binary body shorter than 100 points
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/truncated_binary.pcd']
  exit: 1
  stderr: 'truncated_binary\.pcd: error: truncated PCD: the header declares 100 points'
- name: pcd_huge_declared_ascii
  about: a header that declares 10^10 points (must not allocate them)
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/huge_declared_ascii.pcd']
  exit: 1
  stderr: 'huge_declared_ascii\.pcd: error: truncated PCD: the header declares 10000000000 points'
- name: pcd_huge_declared_binary
  about: a binary header that declares 10^10 points
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/huge_declared_binary.pcd']
  exit: 1
  stderr: 'huge_declared_binary\.pcd: error: truncated PCD: the header declares 10000000000 points'
- name: pcd_negative_width
  about: WIDTH -3
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/negative_width.pcd']
  exit: 1
  stderr: 'negative_width\.pcd: error: '
- name: pcd_header_no_data_line
  about: a header cut off before DATA
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/header_no_data_line.pcd']
  exit: 1
  stderr: 'header_no_data_line\.pcd: error: malformed PCD header'
- name: pcd_header_size_count_mismatch
  about: SIZE lists 2 values for 3 fields
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/header_size_count_mismatch.pcd']
  exit: 1
  stderr: 'header_size_count_mismatch\.pcd: error: malformed PCD header'
- name: pcd_points_mismatch
  about: WIDTH x HEIGHT disagrees with POINTS
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/points_mismatch.pcd']
  exit: 1
  stderr: 'points_mismatch\.pcd: error: malformed PCD header'
- name: pcd_zero_points
  about: POINTS 0
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/zero_points.pcd']
  exit: 1
  stderr: 'zero_points\.pcd: error: the cloud is empty \(no finite point\)'
- name: pcd_all_nan
  about: every point NaN
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/all_nan.pcd']
  exit: 1
  stderr: 'all_nan\.pcd: error: the cloud is empty \(no finite point\)'
- name: pcd_no_xyz_fields
  about: fields intensity and label only
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/no_xyz_fields.pcd']
  exit: 1
  stderr: 'no_xyz_fields\.pcd: error: the cloud has no usable x, y, z fields \(fields: intensity label\)'
- name: pcd_missing_z_field
  about: x and y but no z
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/missing_z_field.pcd']
  exit: 1
  stderr: 'missing_z_field\.pcd: error: the cloud has no usable x, y, z fields \(fields: x y\)'
- name: pcd_unknown_type
  about: TYPE Q for x
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/unknown_type.pcd']
  exit: 1
  stderr: 'unknown_type\.pcd: error: '
- name: pcd_ascii_words
  about: words where the numbers of an ASCII body belong
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/ascii_words.pcd']
  exit: 1
  stderr: "ascii_words\\.pcd:12:1: error: 'zero' is not a number"
- name: pcd_unknown_data_kind
  about: DATA zipped
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/unknown_data_kind.pcd']
  exit: 1
  stderr: 'unknown_data_kind\.pcd: error: '
- name: pcd_compressed_garbage
  about: a binary_compressed body that is not LZF
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/compressed_garbage.pcd']
  exit: 1
  stderr: 'compressed_garbage\.pcd: error: (cannot read the PCD data|truncated PCD)'
- name: pcd_not_a_pcd
  about: a text file named .pcd
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/not_a_pcd.pcd']
  exit: 1
  stderr: "not_a_pcd\\.pcd: error: not a PCD or PLY file"
- name: pcd_empty_file
  about: zero bytes
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/empty.pcd']
  exit: 1
  stderr: 'pcd/empty\.pcd: error: the file is empty'
- name: pcd_truncated_ply
  about: a PLY that declares 10 vertices and holds 1
  run: [recognise, --config, '{configs}/fruit_cell.yaml', --camera, '{dir}/pcd/camera.yaml', '{dir}/pcd/truncated.ply']
  exit: 1
  stderr: 'truncated\.ply: error: cannot read the PLY file'
- name: pcd_missing_file
  about: a scene path that does not exist
  run: [recognise, --config, '{configs}/fruit_cell.yaml', '{dir}/pcd/no_such_scene.pcd']
  exit: 1
  stderr: 'no_such_scene\.pcd'

# --- semantic maps: sortcell program emit --map ----------------------------------------
- name: map_not_xml
  about: plain text
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/not_xml.xml']
  exit: 1
  stderr: 'not_xml\.xml:\d+:\d+: error: malformed XML'
- name: map_empty
  about: zero bytes
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/empty.xml']
  exit: 1
  stderr: 'map/empty\.xml:1:1: error: malformed XML: No document element found'
- name: map_binary
  about: binary bytes before the root
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/binary.xml']
  exit: 1
  stderr: 'map/binary\.xml:\d+:\d+: error: malformed XML'
- name: map_unclosed_tag
  about: an element cut off at the end of the file
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/unclosed_tag.xml']
  exit: 1
  stderr: 'unclosed_tag\.xml:6:\d+: error: malformed XML'
- name: map_wrong_root
  about: <scene> instead of <semantic_map>
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/wrong_root.xml']
  exit: 1
  stderr: 'wrong_root\.xml:2:1: error: expected the root element <semantic_map>, found <scene>'
- name: map_coordinate_word
  about: x="zero"
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/coordinate_word.xml']
  exit: 1
  stderr: 'coordinate_word\.xml:3:3: error: attribute x="zero": expected a number'
- name: map_coordinate_nan
  about: x="nan"
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/coordinate_nan.xml']
  exit: 1
  stderr: 'coordinate_nan\.xml:3:3: error: attribute x="nan": expected a number'
- name: map_missing_x
  about: an object without x
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/missing_x.xml']
  exit: 1
  stderr: "missing_x\\.xml:3:3: error: <object> lacks the attribute 'x'"
- name: map_zero_quaternion
  about: qx qy qz qw all zero
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/zero_quaternion.xml']
  exit: 1
  stderr: 'zero_quaternion\.xml:3:3: error: the quaternion qx qy qz qw has zero length'
- name: map_negative_size
  about: a negative length
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/negative_size.xml']
  exit: 1
  stderr: 'negative_size\.xml:3:3: error: length, width, height must not be negative'
- name: map_duplicate_id
  about: two objects with id 1
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/duplicate_id.xml']
  exit: 1
  stderr: 'duplicate_id\.xml:6:3: error: object id 1 appears twice'
- name: map_camera_frame
  about: a map in the camera frame (its poses would be taken as robot coordinates)
  run: [program, emit, --config, '{configs}/program_cell.yaml', --map, '{dir}/map/camera_frame.xml']
  exit: 1
  stderr: 'camera_frame\.xml:2:1: error: frame="camera": the semantic map must be in the robot frame'

# --- rule bases: the stored rules.yaml, read by sortcell run ----------------------------
- name: rules_corrupt_yaml
  about: a rule base with a YAML syntax error (set aside, the session starts empty)
  put: {rules.yaml: rules/corrupt_yaml.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: 'rules\.yaml:\d+:\d+: error: .*; it was moved to .*rules\.yaml\.corrupt-1 and the rule base starts empty'
  set_aside: [rules.yaml]
- name: rules_binary
  about: a half-written sector of NUL bytes
  put: {rules.yaml: rules/binary.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: 'rules\.yaml:\d+:\d+: error: .*moved to .*rules\.yaml\.corrupt-1'
  set_aside: [rules.yaml]
- name: rules_empty
  about: a rule base of zero bytes
  put: {rules.yaml: rules/empty.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: "rules\\.yaml:1:1: error: expected a map with 'version' and 'rules'.*moved to"
  set_aside: [rules.yaml]
- name: rules_future_version
  about: a rule base written by a newer sortcell (refused, left where it is)
  put: {rules.yaml: rules/future_version.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 1
  stderr: "rules\\.yaml:2:10: error: unsupported rule base version '2' \\(this sortcell reads version 1\\)"
- name: rules_missing_version
  about: no version field
  put: {rules.yaml: rules/missing_version.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: "rules\\.yaml:1:1: error: missing 'version'"
  set_aside: [rules.yaml]
- name: rules_id_not_integer
  about: id first
  put: {rules.yaml: rules/id_not_integer.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: "rules\\.yaml:3:9: error: 'id' must be an integer"
  set_aside: [rules.yaml]
- name: rules_unknown_location
  about: destination upstairs
  put: {rules.yaml: rules/unknown_location.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: "rules\\.yaml:5:\\d+: error: 'location' must be one of back, front, left, right, not 'upstairs'"
  set_aside: [rules.yaml]
- name: rules_duplicate_id
  about: two rules with id 1
  put: {rules.yaml: rules/duplicate_id.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: 'rules\.yaml:6:9: error: rule id 1 appears twice'
  set_aside: [rules.yaml]
- name: rules_negative_quantity
  about: quantity -2
  put: {rules.yaml: rules/negative_quantity.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: "rules\\.yaml:4:\\d+: error: 'quantity' must be 1 or more"
  set_aside: [rules.yaml]
- name: rules_not_list
  about: rules given as a map
  put: {rules.yaml: rules/rules_not_list.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/list_rules.txt', --state, '{state}']
  exit: 0
  stderr: "rules\\.yaml:2:8: error: 'rules' must be a list"
  set_aside: [rules.yaml]

# --- the stored world and world specs: sortcell run ---------------------------------------
- name: world_state_corrupt
  about: the stored simulated world cut off mid-file (set aside, the world starts empty)
  put: {world.yaml: world/corrupt_state.yaml}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --state, '{state}']
  exit: 0
  stderr: 'world\.yaml:7:1: error: end of sequence flow not found; the file was kept as .*world\.yaml\.corrupt-1'
  set_aside: [world.yaml]
- name: world_spec_count_zero
  about: a world spec with count 0
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --world, '{dir}/world/count_zero.yaml', --state, '{state}']
  exit: 1
  stderr: 'count_zero\.yaml:3:39: error: count: expected an integer from 1 to 1000'
- name: world_spec_count_huge
  about: a million apples
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --world, '{dir}/world/count_huge.yaml', --state, '{state}']
  exit: 1
  stderr: 'count_huge\.yaml:3:26: error: count: expected an integer from 1 to 1000'
- name: world_spec_object_no_name
  about: an object without a name
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --world, '{dir}/world/object_no_name.yaml', --state, '{state}']
  exit: 1
  stderr: "object_no_name\\.yaml:3:5: error: object: missing key 'name'"
- name: world_spec_syntax
  about: a flow map that is never closed
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --world, '{dir}/world/syntax.yaml', --state, '{state}']
  exit: 1
  stderr: 'world/syntax\.yaml:4:13: error: end of map flow not found'
- name: world_spec_unknown_fruit
  about: a fruit the model library does not have
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --world, '{dir}/world/unknown_fruit.yaml', --state, '{state}']
  exit: 1
  stderr: "unknown_fruit\\.yaml:3: error: unknown object 'durian' \\(known: "
- name: world_spec_unknown_slot
  about: a basket in a slot the cell does not have
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --world, '{dir}/world/unknown_slot.yaml', --state, '{state}']
  exit: 1
  stderr: "unknown_slot\\.yaml: error: the cell has no 'upstairs' slot for the basket"

# --- robot programs: sortcell program check|compile ----------------------------------------
- name: program_unknown_word
  about: FLY is not a command
  run: [program, check, '{dir}/program/unknown_word.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: "unknown_word\\.rl:3:1: error: unknown command 'FLY'"
- name: program_missing_end
  about: BEGIN never closed
  run: [program, check, '{dir}/program/missing_end.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'missing_end\.rl:5:\d+: error: missing END: the BEGIN at line 4 is never closed'
- name: program_bad_number
  about: 0.3.5
  run: [program, check, '{dir}/program/bad_number.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: "bad_number\\.rl:2:10: error: bad number '0\\.3\\.5'"
- name: program_exponent_number
  about: 1e3 (the language has no exponents)
  run: [program, check, '{dir}/program/exponent_number.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: "exponent_number\\.rl:2:10: error: bad number '1e3'"
- name: program_undefined_variable
  about: MOVEP P7 without CREAT P7
  run: [program, check, '{dir}/program/undefined_variable.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'undefined_variable\.rl:3:7: error: undefined variable P7'
- name: program_created_twice
  about: CREAT P1 twice
  run: [program, check, '{dir}/program/created_twice.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'created_twice\.rl:2:7: error: P1 is already created \(at line 1\)'
- name: program_binary
  about: NUL bytes in the middle of a program
  run: [program, check, '{dir}/program/binary.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'program/binary\.rl:6:1: error: the file holds binary data'
- name: program_empty
  about: zero bytes
  run: [program, check, '{dir}/program/empty.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'program/empty\.rl:1:1: error: the program is empty'
- name: program_long_line
  about: a line of 5007 characters
  run: [program, check, '{dir}/program/long_line.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'long_line\.rl:3:1: error: line of 5007 characters is too long \(at most 4096\)'
- name: program_hand_bad_word
  about: HAND MAYBE
  run: [program, check, '{dir}/program/hand_bad_word.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: "hand_bad_word\\.rl:6:6: error: HAND expects ON or OFF, found 'MAYBE'"
- name: program_negative_speed
  about: V -1
  run: [program, check, '{dir}/program/negative_speed.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'negative_speed\.rl:5:12: error: speed V -1 is out of range'
- name: program_timer_no_value
  about: TIMER without a duration
  run: [program, check, '{dir}/program/timer_no_value.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'timer_no_value\.rl:6:6: error: missing operand: TIMER needs a duration'
- name: program_unreachable
  about: a point 5 m away (compile refuses it before any motion)
  run: [program, compile, '{dir}/program/unreachable.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'unreachable\.rl:5:7: error: MOVEP: \(5\.000, 0\.000, 0\.600\) is out of reach'
- name: program_unreachable_run
  about: the same program given to run (nothing moves, the stored world stays)
  run: [program, run, '{dir}/program/unreachable.rl', --config, '{configs}/program_cell.yaml', --state, '{state}']
  exit: 1
  stderr: 'unreachable\.rl:5:7: error: MOVEP: .* is out of reach'
- name: program_statement_after_end
  about: a motion after END
  run: [program, check, '{dir}/program/statement_after_end.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'statement_after_end\.rl:4:\d+: error: '
- name: program_missing_file
  about: a program path that does not exist
  run: [program, check, '{dir}/program/no_such_program.rl', --config, '{configs}/program_cell.yaml']
  exit: 1
  stderr: 'no_such_program\.rl'

# --- commands: sortcell parse (exit 0 for any text) and sortcell run --script -------------
- name: command_empty
  about: no text at all
  run: [parse]
  stdin: '{dir}/command/empty.txt'
  exit: 0
  stdout: '"intent":"unknown"'
- name: command_blank
  about: spaces, tabs and newlines
  run: [parse]
  stdin: '{dir}/command/blank.txt'
  exit: 0
  stdout: '"intent":"unknown"'
- name: command_binary
  about: control bytes, 0xff, NUL
  run: [parse]
  stdin: '{dir}/command/binary.txt'
  exit: 0
  stdout: '"intent":'
- name: command_invalid_utf8
  about: broken UTF-8 sequences inside words
  run: [parse]
  stdin: '{dir}/command/invalid_utf8.txt'
  exit: 0
  stdout: '"intent":'
- name: command_mixed_scripts
  about: English with Chinese nouns
  run: [parse]
  stdin: '{dir}/command/mixed_scripts.txt'
  exit: 0
  stdout: '"name":"apple"'
- name: command_cyrillic
  about: a language the cell does not speak
  run: [parse]
  stdin: '{dir}/command/cyrillic.txt'
  exit: 0
  stdout: '"intent":"unknown"'
- name: command_emoji
  about: emoji after a command
  run: [parse]
  stdin: '{dir}/command/emoji.txt'
  exit: 0
  stdout: '"location":"left"'
- name: command_punctuation
  about: punctuation only
  run: [parse]
  stdin: '{dir}/command/punctuation.txt'
  exit: 0
  stdout: '"intent":"unknown"'
- name: command_1mb
  about: one command repeated to 1 MB on stdin
  generate: {file: big.txt, text: 'put the red apple in the left basket', bytes: 1048576, newline: true}
  run: [parse]
  stdin: '{tmp}/big.txt'
  exit: 0
  stdout: '"intent":"sort"'
- name: command_1mb_argument
  about: 1 MB of words as one argument
  generate: {file: words.txt, text: 'lorem ipsum dolor', bytes: 1048576}
  run: [parse, --lang, en, '@{tmp}/words.txt']   # @FILE: the file's words as arguments
  exit: 0
  stdout: '"intent":'
- name: script_binary
  about: a session script of binary bytes (nothing stored changes)
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/binary.txt', --state, '{state}']
  exit: 0
  stdout: 'robot: '
- name: script_empty
  about: an empty session script
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{dir}/command/empty.txt', --state, '{state}']
  exit: 0
  stdout: 'robot: I stop here'
- name: script_1mb_line
  about: one line of 1 MB that is no command
  generate: {file: big_script.txt, text: 'lorem ipsum dolor sit amet', bytes: 1048576, newline: true}
  run: [run, --config, '{configs}/fruit_cell.yaml', --script, '{tmp}/big_script.txt', --state, '{state}']
  exit: 0
  stdout: 'robot: '

# --- audio: sortcell listen --wav ----------------------------------------------------------
- name: audio_empty
  about: zero bytes
  run: [listen, --json, --wav, '{dir}/audio/empty.wav']
  exit: 1
  stderr: "audio/empty\\.wav: error: not a RIFF/WAVE file"
- name: audio_not_a_wav
  about: a text file named .wav
  run: [listen, --json, --wav, '{dir}/audio/not_a_wav.wav']
  exit: 1
  stderr: 'not_a_wav\.wav: error: not a RIFF/WAVE file'
- name: audio_mp3
  about: an MP3 (ID3) file named .wav
  run: [listen, --json, --wav, '{dir}/audio/mp3_id3.wav']
  exit: 1
  stderr: 'mp3_id3\.wav: error: not a RIFF/WAVE file'
- name: audio_big_endian
  about: RIFX (big-endian) instead of RIFF
  run: [listen, --json, --wav, '{dir}/audio/rifx_big_endian.wav']
  exit: 1
  stderr: 'rifx_big_endian\.wav: error: not a RIFF/WAVE file'
- name: audio_header_only
  about: RIFF....WAVE and nothing else
  run: [listen, --json, --wav, '{dir}/audio/header_only.wav']
  exit: 1
  stderr: "header_only\\.wav: error: no 'fmt ' chunk"
- name: audio_truncated_fmt
  about: cut off inside the fmt chunk
  run: [listen, --json, --wav, '{dir}/audio/truncated_fmt.wav']
  exit: 1
  stderr: "truncated_fmt\\.wav: error: no 'fmt ' chunk"
- name: audio_no_data_chunk
  about: a fmt chunk and no data
  run: [listen, --json, --wav, '{dir}/audio/no_data_chunk.wav']
  exit: 1
  stderr: "no_data_chunk\\.wav: error: no 'data' chunk"
- name: audio_alaw
  about: A-law samples
  run: [listen, --json, --wav, '{dir}/audio/alaw.wav']
  exit: 1
  stderr: 'alaw\.wav: error: unsupported sample format 6 with 8 bits'
- name: audio_float64
  about: 64-bit float samples
  run: [listen, --json, --wav, '{dir}/audio/float64.wav']
  exit: 1
  stderr: 'float64\.wav: error: unsupported sample format 3 with 64 bits'
- name: audio_zero_channels
  about: 0 channels
  run: [listen, --json, --wav, '{dir}/audio/zero_channels.wav']
  exit: 1
  stderr: 'zero_channels\.wav: error: implausible header: 0 channels at 16000 Hz'
- name: audio_rate_900hz
  about: 900 samples a second
  run: [listen, --json, --wav, '{dir}/audio/rate_900hz.wav']
  exit: 1
  stderr: 'rate_900hz\.wav: error: implausible header: 1 channels at 900 Hz'
- name: audio_rate_8000
  about: 8 kHz (the decoder wants 16 kHz; resampled, a tone is no speech)
  run: [listen, --json, --wav, '{dir}/audio/rate_8000.wav']
  exit: 0
  stdout: '"status": "(silence|rejected)"'
- name: audio_stereo_44k
  about: stereo at 44.1 kHz (mixed down and resampled)
  run: [listen, --json, --wav, '{dir}/audio/stereo_44k.wav']
  exit: 0
  stdout: '"status": "(silence|rejected)"'
- name: audio_data_size_lies
  about: a data chunk that claims 4 GB in a 60-byte file
  run: [listen, --json, --wav, '{dir}/audio/data_size_lies.wav']
  exit: 0
  stdout: '"status": "(silence|rejected)"'
- name: audio_no_samples
  about: a valid header with zero samples
  run: [listen, --json, --wav, '{dir}/audio/no_samples.wav']
  exit: 0
  stdout: '"status": "silence"'
- name: audio_missing_file
  about: a WAV path that does not exist
  run: [listen, --json, --wav, '{dir}/audio/no_such.wav']
  exit: 1
  stderr: 'no_such\.wav'
