# The bad-input corpus: files a user may hand symgrasp by mistake or malice, each with
# the outcome the harness must show. test_bad_inputs runs every case through the bench CLI (and
# meshes and clouds through the io API as well) and checks it against this file; docs/CONVENTIONS.md
# §6 and §9 say why each outcome is the right one.
#
# Keys of a case:
#   name        unique; the test is called BadInputs/Corpus.Bench/<name> (and .Api/<name>)
#   kind        mesh | config | cloud
#   file        the input, relative to this folder; or the file name a generator writes (generate)
#   generate    binary or large inputs are written by the test into a temporary folder: the name of
#               the generator in test_bad_inputs.cpp
#   expect      exit2      bad input: exit code 2, the message names the input and says what is wrong
#               failed_row the run goes on (exit 0); a trial row has status failed and this reason
#               warning    it loads (exit 0, a usable result) and a warning says what is unusual
#               no_completion  clouds: a valid cloud the method cannot complete: exit 4, the reason
#                          in parameters.json (status failed)
#   message     text the error, reason or warning must contain
#   key         configs: the dotted key the message must name
#   names       what the message names when that is not the input's path (a file the config refers to)
#   units       meshes: the `units` of the object in the generated config (default m)
#   experiment  meshes: the experiment that loads the mesh (default dataset)
#   assimp      meshes: what Debian's assimp 5.2.5 does with the file on its own, checked by
#               Isolation.RawAssimpOutcomeIsAsRecorded: crash (a signal: SIGSEGV or an assertion's
#               SIGABRT), hang (still running after 5 s), accepts (a scene, however wrong), error;
#               the structural pre-check must refuse every crash and hang before assimp sees it
#   layer       exit2 cases: where the refusal comes from: io (default: the io API throws the same
#               InputError) or app (the io API accepts the input; the bench verb refuses it)
#   faces, volume_ml, extent_mm
#               meshes that load: face count, volume and largest extent after normalization
#   note        what the case is

cases:
  # ------------------------------------------------------------------------------------------
  # Meshes, loaded by a dataset config naming the file: objects: [{name, mesh, units}].
  - {name: mesh_empty, kind: mesh, file: meshes/empty.obj, expect: exit2, message: "mesh file is empty", assimp: error}
  - {name: mesh_only_nan_vertices, kind: mesh, file: meshes/only_nan.obj, expect: exit2, message: "NaN or Inf", assimp: accepts}
  - {name: mesh_degenerate_faces_only, kind: mesh, file: meshes/degenerate_only.obj, expect: exit2,
     message: "every face is degenerate", assimp: accepts}
  - {name: mesh_two_corner_faces, kind: mesh, file: meshes/two_corner_faces.obj, expect: exit2,
     message: "needs at least 3 corners", assimp: error}
  - {name: mesh_non_manifold_edges, kind: mesh, file: meshes/non_manifold_fin.obj, expect: warning,
     message: "1 non-manifold edges", assimp: accepts, faces: 13}
  - {name: mesh_inverted_normals, kind: mesh, file: meshes/inverted_normals.obj, expect: warning,
     message: "faces pointed inward", assimp: accepts, faces: 12, volume_ml: 24, extent_mm: 40,
     note: "a closed box wound inside out; before the orientation check it loaded silently with volume -24 ml"}
  - {name: mesh_millimetres_without_unit_hint, kind: mesh, file: meshes/millimetres.obj, units: auto, expect: warning,
     message: "read the mesh as millimetres", assimp: accepts, volume_ml: 24, extent_mm: 40}
  - {name: mesh_two_million_faces, kind: mesh, generate: torus_2m_faces, file: torus_2m.ply, expect: warning,
     message: "large mesh: 2000000 faces", faces: 2000000, extent_mm: 140, note: "binary PLY torus, 1000 x 1000 quads, 38 MB"}
  - {name: mesh_tiny, kind: mesh, file: meshes/tiny_1mm.obj, expect: exit2, message: "absurd size", assimp: accepts}
  - {name: mesh_too_small_to_see, kind: mesh, file: meshes/cube_4mm.obj, experiment: simulate, expect: failed_row,
     message: "perception found no cluster", assimp: accepts,
     note: "a valid 4 mm cube: loads, but the Kinect sees a handful of points where a cluster needs 50"}
  - {name: mesh_truncated_binary_ply, kind: mesh, generate: box_binary_ply_cut, file: box_cut.ply, expect: exit2,
     message: "truncated", assimp: error}
  - {name: mesh_ply_header_cut_binary, kind: mesh, generate: ply_header_cut_binary, file: header_cut.ply, expect: exit2,
     message: "binary bytes inside the PLY header", assimp: crash,
     note: "a binary PLY cut inside its header: SIGSEGV in assimp"}
  - {name: mesh_ply_no_end_header, kind: mesh, file: meshes/ply_no_end_header.ply, expect: exit2,
     message: "no 'end_header'", assimp: hang, note: "assimp loops forever on a header that never ends"}
  - {name: mesh_ply_truncated_before_faces, kind: mesh, file: meshes/ply_truncated_before_faces.ply, expect: exit2,
     message: "truncated: element 'face'", assimp: crash, note: "assimp aborts (ai_assert in TriangulateProcess)"}
  - {name: mesh_ply_truncated_ascii, kind: mesh, file: meshes/ply_truncated_ascii.ply, expect: exit2,
     message: "truncated: element 'face' announces 12 items", assimp: accepts,
     note: "2 of 12 faces present: assimp makes up the other 10"}
  - {name: mesh_ply_face_zero_corners, kind: mesh, file: meshes/ply_face_zero_corners.ply, expect: exit2,
     message: "face 0 has 0 corners", assimp: crash}
  - {name: mesh_ply_vertex_count_mismatch, kind: mesh, file: meshes/ply_vertex_count_mismatch.ply, expect: exit2,
     message: "face 0 has 0 corners", assimp: error, note: "7 vertices declared, 8 written: the 8th is read as a face"}
  - {name: mesh_ply_index_out_of_range, kind: mesh, file: meshes/ply_index_out_of_range.ply, expect: exit2,
     message: "refers to vertex 8, but the file has 8 vertices", assimp: error}
  - {name: mesh_ply_missing_x, kind: mesh, file: meshes/ply_missing_x.ply, expect: exit2,
     message: "lacks a scalar x, y or z", assimp: accepts, note: "assimp fills x with zeros"}
  - {name: mesh_ply_tristrips, kind: mesh, file: meshes/ply_tristrips.ply, expect: exit2,
     message: "triangle strips ('tristrips') are not supported", assimp: accepts,
     note: "two strips, four triangles: assimp keeps one triangle and drops three without a word"}
  - {name: mesh_ply_points_only, kind: mesh, file: meshes/ply_points_only.ply, expect: exit2,
     message: "no faces (a point cloud, not a mesh)", assimp: error}
  - {name: mesh_obj_index_zero, kind: mesh, file: meshes/index_zero.obj, expect: exit2,
     message: "index 0", assimp: error}
  - {name: mesh_obj_vertex_out_of_range, kind: mesh, file: meshes/vertex_out_of_range.obj, expect: exit2,
     message: "vertex index 8 is out of range (the file defines 6)", assimp: error}
  - {name: mesh_obj_texcoord_out_of_range, kind: mesh, file: meshes/texcoord_out_of_range.obj, expect: exit2,
     message: "texture coordinate index 5 is out of range", assimp: accepts}
  - {name: mesh_obj_binary_garbage, kind: mesh, generate: obj_binary_garbage, file: garbage.obj, expect: exit2,
     message: "NUL byte"}
  - {name: mesh_off_index_out_of_range, kind: mesh, file: meshes/off_index_out_of_range.off, expect: exit2,
     message: "refers to vertex '12'", assimp: accepts, note: "assimp clamps the index to the last vertex"}
  - {name: mesh_off_huge_counts, kind: mesh, file: meshes/off_huge_counts.off, expect: exit2,
     message: "4000000000", assimp: error, note: "assimp tries to allocate 48 GB (bad_alloc)"}
  - {name: mesh_stl_truncated_ascii, kind: mesh, file: meshes/stl_truncated_ascii.stl, expect: exit2,
     message: "'vertex' needs 3 numbers", assimp: error}
  - {name: mesh_stl_truncated_binary, kind: mesh, generate: box_binary_stl_cut, file: box_cut.stl, expect: exit2,
     message: "not a binary STL", assimp: error}
  - {name: mesh_unsupported_format, kind: mesh, file: meshes/unsupported.vtk, expect: exit2,
     message: "unsupported mesh format '.vtk'"}
  - {name: mesh_unreadable_step, kind: mesh, file: meshes/unreadable.step, expect: exit2,
     message: "assimp could not read the mesh", assimp: error,
     note: "an extension assimp claims, content it cannot read: not pre-checked, assimp's error is passed on"}
  - {name: mesh_broken_gltf, kind: mesh, file: meshes/broken.gltf, expect: exit2, message: "not valid glTF JSON",
     assimp: error, note: "refused by the glTF pre-check (assimp's own error before the pre-check existed)"}
  - {name: mesh_directory, kind: mesh, generate: directory, file: cup.obj, expect: exit2, message: "not a regular file"}
  # Formats without our pre-check run in the isolated importer (symgrasp-import): what kills
  # assimp there is a refusal naming the file.
  - {name: mesh_directx_normal_index, kind: mesh, file: meshes/directx_normal_index.x, expect: exit2,
     message: "the importer crashed", assimp: crash, note: "a normal index of 10^8: SIGSEGV in assimp 5.2.5"}
  - {name: mesh_nff_negative_count, kind: mesh, file: meshes/nff_negative_count.nff, expect: exit2,
     message: "the importer crashed", assimp: crash, note: "a polygon of -2^31 vertices: SIGABRT in assimp"}
  - {name: mesh_md5_bad_index, kind: mesh, file: meshes/md5_bad_index.md5mesh, expect: exit2,
     message: "the importer crashed", assimp: crash, note: "a triangle index of 2^32 - 1: SIGSEGV in assimp"}
  - {name: mesh_collada_huge_index, kind: mesh, file: meshes/collada_huge_index.dae, expect: exit2,
     message: "index '1e30' is not a whole number below 3",
     note: "a triangle index of 1e30: assimp allocates without bound (8.7 GB at 60 s); the Collada pre-check refuses it (and the helper's 2 GiB limit would end it)"}
  - {name: mesh_collada_huge_stride, kind: mesh, file: meshes/collada_huge_stride.dae, expect: exit2,
     message: "do not fit the array's 9 values",
     note: "an accessor stride of 65536 over 9 values: assimp reads past the array (SIGSEGV or garbage, by heap layout); the pre-check refuses it"}
  - {name: mesh_gltf_buffer_outside_folder, kind: mesh, file: meshes/escape/escape.gltf, expect: exit2,
     message: "outside the mesh's folder", note: "a buffer uri climbing out of the mesh's folder: loaded before the importer was confined to that folder"}

  # ------------------------------------------------------------------------------------------
  # Configs, run as `bench run --config FILE --out DIR`.
  - {name: config_unknown_key, kind: config, file: configs/unknown_key.yaml, expect: exit2, key: sede,
     message: "unknown key 'sede'"}
  - {name: config_wrong_type, kind: config, file: configs/wrong_type.yaml, expect: exit2, key: seed,
     message: "expected an integer, found 'many'"}
  - {name: config_negative_trials, kind: config, file: configs/negative_trials.yaml, expect: exit2, key: trials,
     message: "value -2 is outside"}
  - {name: config_negative_cut_samples, kind: config, file: configs/negative_cut_samples.yaml, expect: exit2,
     key: cut.samples, message: "value -5000 is outside"}
  - {name: config_negative_width_directions, kind: config, file: configs/negative_width_directions.yaml, expect: exit2,
     key: measure.width_directions, message: "value -1 is outside"}
  - {name: config_negative_hole_count, kind: config, file: configs/negative_hole_count.yaml, expect: exit2,
     key: sensor.hole_count, message: "value -3 is outside"}
  - {name: config_missing_mesh, kind: config, file: configs/missing_mesh.yaml, expect: exit2, key: "objects[0].mesh",
     message: "nowhere/cup.obj"}
  - {name: config_missing_household_manifest, kind: config, file: configs/missing_household_manifest.yaml, expect: exit2,
     message: "nowhere/household.yaml: configuration file not found"}
  - {name: config_missing_ycb_folder, kind: config, file: configs/missing_ycb_folder.yaml, expect: exit2,
     message: "from key 'datasets.ycb' at", names: "configs/nowhere/MANIFEST.yaml"}
  - {name: config_empty, kind: config, file: configs/empty.yaml, expect: exit2, message: "the configuration is empty"}
  - {name: config_yaml_syntax_error, kind: config, file: configs/yaml_syntax_error.yaml, expect: exit2,
     message: "YAML syntax error"}
  - {name: config_tab_indentation, kind: config, file: configs/tab_indentation.yaml, expect: exit2,
     message: "tab_indentation.yaml:4:18: YAML syntax error"}
  - {name: config_duplicate_key, kind: config, file: configs/duplicate_key.yaml, expect: exit2, key: seed,
     message: "appears twice in one mapping (first at line 4)",
     note: "before the reader refused duplicate keys the second value was dropped silently (exit 0)"}
  - {name: config_second_document, kind: config, file: configs/second_document.yaml, expect: exit2,
     message: "a second YAML document", note: "before the reader refused it the second document was ignored silently"}
  - {name: config_top_level_list, kind: config, file: configs/top_level_list.yaml, expect: exit2,
     message: "the top level must be a mapping"}
  - {name: config_complex_key, kind: config, file: configs/complex_key.yaml, expect: exit2,
     message: "a key must be a plain name, found a mapping"}
  - {name: config_null_value, kind: config, file: configs/null_value.yaml, expect: exit2, key: seed,
     message: "has no value"}
  - {name: config_nan_value, kind: config, file: configs/nan_value.yaml, expect: exit2, key: camera.fx,
     message: "expected a finite number"}
  - {name: config_unknown_location, kind: config, file: configs/unknown_location.yaml, expect: exit2, key: locations,
     message: "unknown table location 'Z9'"}
  - {name: config_unknown_object, kind: config, file: configs/unknown_object.yaml, expect: exit2, key: "objects[0]",
     message: "no object 'teapot'"}
  - {name: config_inverted_eps_bounds, kind: config, file: configs/inverted_eps_bounds.yaml, expect: exit2,
     key: superquadric.eps_min, message: "expected eps_min <= eps_max",
     note: "each key is in range, the pair is not: the config reader refuses the pair before any trial runs"}
  - {name: config_perception_too_strict, kind: config, file: configs/perception_too_strict.yaml, expect: failed_row,
     message: "perception found no cluster"}

  # ------------------------------------------------------------------------------------------
  # Clouds, completed as `bench complete --cloud FILE --method superquadric --out DIR`.
  - {name: cloud_empty, kind: cloud, file: clouds/empty.xyz, expect: exit2, message: "the cloud has no points"}
  - {name: cloud_fewer_than_20_points, kind: cloud, file: clouds/few_points.xyz, expect: no_completion,
     message: "12 points are too few",
     note: "a cloud the method cannot complete: exit 4 (exit 2 before exit 4 meant no completion)"}
  - {name: cloud_collinear, kind: cloud, file: clouds/collinear.xyz, expect: exit2, message: "lie on one line",
     note: "before the cloud checks: exit 0 with a 0.47 m needle-shaped superquadric"}
  - {name: cloud_coincident, kind: cloud, file: clouds/coincident.xyz, expect: exit2, message: "all 40 points coincide",
     note: "before the cloud checks: exit 1 (internal error) from the superquadric fit"}
  - {name: cloud_coplanar, kind: cloud, file: clouds/coplanar.xyz, expect: warning, message: "lie in one plane"}
  - {name: cloud_duplicates, kind: cloud, file: clouds/duplicates.xyz, expect: warning,
     message: "40 of the 160 points repeat an earlier point"}
  - {name: cloud_millimetres, kind: cloud, file: clouds/millimetres.xyz, expect: exit2, message: "in millimetres",
     note: "before the unit check: a superquadric 1000 times too large, exit 0"}
  - {name: cloud_nan, kind: cloud, file: clouds/nan.xyz, expect: exit2, message: "nan.xyz:4: point coordinates include NaN"}
  - {name: cloud_inf, kind: cloud, file: clouds/inf.xyz, expect: exit2, message: "inf.xyz:3: point coordinates include NaN or Inf"}
  - {name: cloud_wrong_columns, kind: cloud, file: clouds/wrong_columns.xyz, expect: exit2,
     message: "wrong_columns.xyz:5: expected 'x y z' or 'x y z nx ny nz', found 2 numbers"}
  - {name: cloud_not_numbers, kind: cloud, file: clouds/not_numbers.txt, expect: exit2,
     message: "not_numbers.txt:4: 'zero' is not a number"}
  - {name: cloud_ply_negative_count, kind: cloud, file: clouds/ply_negative_count.ply, expect: exit2,
     message: "element 'vertex' has no valid count ('-1')"}
  - {name: cloud_ply_no_xyz, kind: cloud, file: clouds/ply_no_xyz.ply, expect: exit2, message: "no x, y, z fields"}
  - {name: cloud_ply_truncated_binary, kind: cloud, generate: cloud_ply_cut, file: cut.ply, expect: exit2,
     message: "truncated: 120 vertices"}
  - {name: cloud_ply_huge_count, kind: cloud, generate: cloud_ply_huge_count, file: huge.ply, expect: exit2,
     message: "truncated: 4611686018427387904 vertices",
     note: "before the PLY reader checked counts: count x stride overflowed, heap-buffer-overflow read"}
  - {name: cloud_pcd_huge_points, kind: cloud, generate: cloud_pcd_huge_points, file: huge.pcd, expect: exit2,
     message: "truncated binary PCD data", note: "before the PCD reader checked counts: heap-buffer-overflow read"}
  - {name: cloud_pcd_size_not_a_number, kind: cloud, file: clouds/pcd_size_not_a_number.pcd, expect: exit2,
     message: "SIZE value 'four' is not a count", note: "before the PCD reader checked its header: std::invalid_argument, exit 1"}
  - {name: cloud_pcd_huge_count, kind: cloud, file: clouds/pcd_huge_count.pcd, expect: exit2,
     message: "COUNT 4000000000", note: "before the PCD reader bounded COUNT: four billion column names, a hang"}
  - {name: cloud_pcd_unsupported_size, kind: cloud, generate: cloud_pcd_uint64, file: u64.pcd, expect: exit2,
     message: "TYPE U SIZE 8", note: "before the PCD reader checked TYPE and SIZE: read as 4-byte integers, wrong points and no error"}
  - {name: cloud_pcd_ascii_garbage, kind: cloud, file: clouds/pcd_ascii_garbage.pcd, expect: exit2,
     message: "point 6: 'abc' is not a number", note: "before the PCD reader checked every number: read as 0 without a word"}
  - {name: cloud_unsupported_format, kind: cloud, file: clouds/unsupported.obj, expect: exit2,
     message: "unsupported cloud format '.obj'"}
  - {name: cloud_directory, kind: cloud, generate: directory, file: view.ply, expect: exit2, message: "view.ply"}
