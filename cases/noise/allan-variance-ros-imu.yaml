#Accelerometer
accelerometer_noise_density: 0.0011803285340136233 
accelerometer_random_walk: 4.2031773880052626e-05 

#Gyroscope
gyroscope_noise_density: 0.00012431206117347658 
gyroscope_random_walk: 1.4873361032416342e-06 

rostopic: '/imu/data' #Make sure this is correct
update_rate: 400.0 #Make sure this is correct
