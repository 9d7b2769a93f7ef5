# PCL's real Kinect scene with the milk carton (shared data, pcl/): a library of
# the two milk models (configs/models/milk, written by global_make_milk_models),
# an identity camera extrinsic and no table geometry (the camera frame is the
# "robot" frame; the table plane is found in any orientation).
#   sortcell recognise --config configs/milk_scene.yaml \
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
    plugin: global
    params:
      models: models/milk
      crop_to_table: false       # no work area: the whole frame
      plane_max_tilt_deg: 0      # the table may lie in any orientation
      max_object_height: 0.5
      icp: all                   # the carton is not symmetric: refine every pose
      scales: [0.95, 1.0, 1.05]  # one carton size: the bigger white bottles are not milk
      max_match_distance: 1.5    # the white bottles beside it come within 2.4
