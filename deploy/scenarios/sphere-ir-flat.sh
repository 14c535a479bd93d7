# SPDX-License-Identifier: Apache-2.0
# Exp. III (Fig. 4): the spherical robot with six IR sensors (one on each end of the three body
# axes, x = s^1.5, range 1.5 diameters; they see the ground) on flat ground, from "do nothing /
# know nothing": C and A small and random. Rolling modes appear in the spectra of the IR values
# (10 s windows) and change over time; the sphere travels.
description="sphere, IR sensors, flat ground (Exp. III, Fig. 4)"
frames=60000
plant_args=(--robot sphere --sensors ir --env flat --noise 0.03 --seed 4)
controller_args=(--c-init 0 --a-init 0.1 --init-random 0.05 --seed 4 --eps-c 0.1 --eps-a 0.05
                 --damping 0.001 --reg 0.001 --clip-c 0.01 --clip-a 0.1 --noise 0.05)
monitor_args=(--motor-window 2 --motor-hop 0.5 --sensor-window 10 --sensor-hop 1 --max-hz 3)
signature_args=()
