arm: PSM2
T_cam_base: [[1, 0, 0], [0, 1, 0, 0]]
