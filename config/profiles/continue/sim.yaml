# Profile continue changes no simulator parameter (the launch files load a profile's sim.yaml and train.yaml).
{}
