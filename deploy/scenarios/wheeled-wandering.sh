# SPDX-License-Identifier: Apache-2.0
# Exp. II (Fig. 2): the two-wheeled robot from the controller's default start (C = A = I) for a
# long run. The time-loop error is invariant to rotations of xi, so the loop's frequency drifts:
# sequences of straight and rotational motion, now and then a jump to a high-frequency mode that
# the model does not capture well and that decays again. The monitor's STFT of the motor values
# (2 s windows, 0.5 s hop) shows it.
description="wheeled robot, frequency wandering (Exp. II, Fig. 2)"
frames=30000
plant_args=(--robot wheeled --sensors wheel --env flat --noise 0.01 --seed 2)
controller_args=(--seed 2 --eps-c 0.1 --eps-a 0.1 --damping 0.001 --reg 0.001 --clip-c 0.01
                 --clip-a 0.01 --noise 0.02 --init-random 0.05)
monitor_args=(--motor-window 2 --motor-hop 0.5 --sensor-window 2 --sensor-hop 0.5)
signature_args=()
