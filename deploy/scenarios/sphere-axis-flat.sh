# SPDX-License-Identifier: Apache-2.0
# Exp. III (Fig. 3): the spherical robot with the axis sensor (the body z-axis in world
# coordinates) on flat ground, from "do nothing / know nothing": C and A small and random. Noise
# is amplified into activity, then rolling modes appear (a dominant sensor frequency held for a
# while) and change over time; the sphere travels.
description="sphere, axis sensors, flat ground (Exp. III, Fig. 3)"
frames=60000
plant_args=(--robot sphere --sensors axis --env flat --noise 0.03 --seed 3)
controller_args=(--c-init 0 --a-init 0.1 --init-random 0.05 --seed 3 --eps-c 0.1 --eps-a 0.05
                 --damping 0.001 --reg 0.001 --clip-c 0.01 --clip-a 0.1 --noise 0.05)
monitor_args=(--motor-window 2 --motor-hop 0.5 --sensor-window 10 --sensor-hop 1 --max-hz 3)
signature_args=()
