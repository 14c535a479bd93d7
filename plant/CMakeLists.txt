# plant/: the ODE worlds (two-wheeled robot, spherical robot with axis or IR sensors, flat ground
# or basin) as the hk_plant library and the hk-plant daemon. They arrive with issue 3
# ("ODE plants"); ODE itself is found at the top level (PkgConfig::ODE, double precision).
