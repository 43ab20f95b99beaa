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
rectifica