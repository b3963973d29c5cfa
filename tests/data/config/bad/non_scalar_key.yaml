? [torso, thigh_left]
: 1
