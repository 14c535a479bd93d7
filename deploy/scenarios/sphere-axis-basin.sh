# SPDX-License-Identifier: Apache-2.0
# Exp. IV (Fig. 5): the spherical robot in the paraboloid basin z = 0.05 r^2 (rim at r = 5 m,
# 1.25 m high), from "do nothing / know nothing". Its sensors are the paper's for this experiment:
# "the projections of the z-axis of the body coordinate system on the z-axis of the world
# coordinates", read as the z components of the three body axes (hk-plant --sensors vertical; the
# world's vertical in body coordinates). With the flat experiments' axis sensor (the body z axis in
# world coordinates) the sphere explored the bowl for an hour without circulating. Expected:
# exploration, then a circulation mode at near-constant radius; det A falls while a mode lasts and
# recovers in the exploration that follows.
description="sphere, vertical sensors, basin (Exp. IV, Fig. 5)"
frames=60000
plant_args=(--robot sphere --sensors vertical --env basin --noise 0.03 --seed 5)
controller_args=(--c-init 0 --a-init 0.1 --init-random 0.05 --seed 5 --eps-c 0.1 --eps-a 0.05
                 --damping 0.001 --reg 0.001 --clip-c 0.01 --clip-a 0.1 --noise 0.05)
monitor_args=(--motor-window 2 --motor-hop 0.5 --sensor-window 10 --sensor-hop 1 --max-hz 3)
signature_args=()
