gyroscope_noise_density: &a 1e-4
accelerometer_noise_density: *a
T_i_b: [[1,0],[0,1]]
