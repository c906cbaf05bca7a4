imu0:
  gyroscope_noise_density: 1e-4
  gyroscope_random_walk: 1e300
