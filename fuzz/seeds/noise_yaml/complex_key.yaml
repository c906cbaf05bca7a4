? [a, b]
: 1
gyroscope_noise_density: 1e-4
