hesa_config_version: 1
? [torso, thigh_left]
: 1
