# PCL's real Kinect scene with the milk carton, recognised by `fpfh`
# (docs/recognition-local.md). Camera frame = robot frame, no table geometry:
# the table plane is found in any orientation, nothing is cropped, and no
# "upright on the table" poses are tried. The library holds two models of the
# same carton; `model_ids` picks one (both: each claims the carton in turn).
#   sortcell recognise --config configs/milk_scene_fpfh.yaml \
#     ../shared/data/pcl/milk_cartoon_all_small_clorox.pcd
version: 1
cell:
  name: milk-scene
  camera:
    width: 640
    height: 480
    fx: 525.0
    fy: 525.0
    cx: 319.5
    cy: 239.5
    T_robot_camera: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]
plugins:
  recogniser:
    plugin: fpfh
    params:
      models: models/milk
      crop_to_table: false
      plane_max_tilt_deg: 0
      upright_hypotheses: 0
