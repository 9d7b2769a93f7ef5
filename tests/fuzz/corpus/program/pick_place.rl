# The paper's Figure 8 task: pick an object at A and place it at B.
# The paper gives A (-0.080, 0.331, 1.350) and B (0.486, 0.372, 1.230) in its
# robot's frame. Here they are moved into the default cell's frame by the offset
# (+0.350, 0.000, -1.150) m, which puts both over the table of the default arm:
#   A = (0.270, 0.331, 0.200), B = (0.836, 0.372, 0.080).
# Metres in the robot base frame, the gripper pointing down.
CREAT P1
SET P1 X 0.300 Y 0.000 Z 0.600    # home
CREAT P2
SET P2 X 0.270 Y 0.331 Z 0.200    # A: grasp
CREAT P3
SET P3 P2
ADD P3 Z 0.100                    # 100 mm above A
CREAT P4
SET P4 X 0.836 Y 0.372 Z 0.080    # B: release
CREAT P5
SET P5 P4
ADD P5 Z 0.100                    # 100 mm above B
INIT
BEGIN
MOVEP P1
MOVEP P3
HAND OFF
MOVEL P2 V 0.1
HAND ON
TIMER 0.5
MOVEL P3 V 0.1
MOVEP P5
MOVEL P4 V 0.1
HAND OFF
TIMER 0.5
MOVEL P5 V 0.1
MOVEP P1
END
