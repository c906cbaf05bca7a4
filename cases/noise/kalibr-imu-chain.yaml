%YAML:1.0 # the OpenCV header some tools (OpenVINS) put first; isu reads it as a comment

imu0:
  T_i_b:
    - [1.0, 0.0, 0.0, 0.0]
    - [0.0, 1.0, 0.0, 0.0]
    - [0.0, 0.0, 1.0, 0.0]
    - [0.0, 0.0, 0.0, 1.0]
  accelerometer_noise_density: 2.0e-03  # [ m / s^2 / sqrt(Hz) ]
  accelerometer_random_walk: 3.0e-04    # [ m / s^3 / sqrt(Hz) ]
  gyroscope_noise_density: 1.6e-04      # [ rad / s / sqrt(Hz) ]
  gyroscope_random_walk: 2.2e-05        # [ rad / s^2 / sqrt(Hz) ]
  model: calibrated
  rostopic: /imu0
  time_offset: 0.0
  update_rate: 200.0
