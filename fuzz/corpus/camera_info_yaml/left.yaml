image_width: 720
image_height: 576
camera_name: davinci_endoscope/left
camera_matrix:
  rows: 3
  cols: 3
  data: [854.73545,   0.     , 319.27086,
           0.     , 935.12673, 254.39946,
           0.     ,   0.     ,   1.     ]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.233388, 0.148033, -0.005827, 0.001001, 0.000000]
rectification_matrix:
  rows: 3
  cols: 3
  data: [ 0.99469118,  0.0257596 ,  0.09962881,
         -0.02410641,  0.99955159, -0.01776208,
         -0.10004168,  0.01526609,  0.99486613]
projection_matrix:
  rows: 3
  cols: 4
  data: [959.86008,   0.     , 235.64155,   0.     ,
           0.     , 959.86008, 268.54583,   0.     ,
           0.     ,   0.     ,   1.     ,   0.     ]
