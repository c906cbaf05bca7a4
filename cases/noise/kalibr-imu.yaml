# The imu.yaml of Kalibr's IMU noise model (continuous-time densities, SI), for a small MEMS IMU.
# isu import-noise cases/noise/kalibr-imu.yaml --out imu-spec.json, or isu budget --spec this file.

#Accelerometers
accelerometer_noise_density: 1.5e-03   #Noise density (continuous-time) [m/s^2/sqrt(Hz)]
accelerometer_random_walk:   3.0e-05   #Bias random walk [m/s^3/sqrt(Hz)]

#Gyroscopes
gyroscope_noise_density:     1.7e-04   #Noise density (continuous-time) [rad/s/sqrt(Hz)]
gyroscope_random_walk:       2.0e-06   #Bias random walk [rad/s^2/sqrt(Hz)]

rostopic:                    /imu0     #the IMU ROS topic
update_rate:                 200.0     #Hz (for discretization of the values above)
