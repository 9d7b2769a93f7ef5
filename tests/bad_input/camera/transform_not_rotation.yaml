# A scaled matrix is not a rotation.
width: 640
height: 480
fx: 525.0
fy: 525.0
cx: 319.5
cy: 239.5
T_robot_camera: [0.0, 1.5, -0.682318, 1.25, 1.0, 0.0, 0.0, 0.0, 0.0, -0.682318, -0.731055, 0.75, 0.0, 0.0, 0.0, 1.0]
