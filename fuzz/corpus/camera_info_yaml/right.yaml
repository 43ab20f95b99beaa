image_width: 720
image_height: 576
camera_name: davinci_endoscope/right
camera_matrix:
  rows: 3
  cols: 3
  data: [846.53089,   0.     , 369.45325,
           0.     , 939.59694, 290.08969,
           0.     ,   0.     ,   1.     ]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.341256, 0.675441, -0.008466, -0.013605, 0.000000]
rectification_matrix:
  rows: 3
  cols: 3
  data: [ 0.99693195,  0.01706476,  0.07639027,
         -0.01832659,  0.99970645,  0.01584768,
         -0.07609741, -0.01719903,  0.99695204]
projection_matrix:
  rows: 3
  cols: 4
  data: [ 959.86008,    0.     ,  235.64155,   -5.25354,
            0.     ,  959.86008,  268.54583,    0.     ,
            0.     ,    0.     ,    1.     ,    0.     ]
