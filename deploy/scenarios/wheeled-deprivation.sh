# SPDX-License-Identifier: Apache-2.0
# Exp. I (Fig. 1): deprivation and bootstrapping on the two-wheeled robot. The controller is fixed
# at C_ij = 0.6 + lambda u_ij (lambda = 0.01, u_ij uniform in [0, 1], a seeded draw) and its bias h
# is a square wave along p = (1, 1)/sqrt 2, so the robot only drives forward and backward: the
# model learns only that direction and A degenerates towards the projector alpha p p^T. At step 4550
# controller learning is switched on: rotational modes appear and A learns them back.
description="wheeled robot, deprivation then bootstrapping (Exp. I, Fig. 1)"
frames=8000
plant_args=(--robot wheeled --sensors wheel --env flat --noise 0.01 --seed 11)
controller_args=(--learn-controller 0 --learn-model 1 --eps-c 0.05 --eps-a 0.01 --damping 0
                 --reg 0.001 --clip-c 0.01 --clip-a 0.01 --noise 0.02 --a-init 0.1 --c-init 0)
monitor_args=(--motor-window 2 --motor-hop 0.5 --sensor-window 2 --sensor-hop 0.5)
schedule='
@0    C 0.6043,0.6072,0.6085,0.6011
@0    h 0.4,0.4
@500  h -0.4,-0.4
@1000 h 0.4,0.4
@1500 h -0.4,-0.4
@2000 h 0.4,0.4
@2500 h -0.4,-0.4
@3000 h 0.4,0.4
@3500 h -0.4,-0.4
@4000 h 0.4,0.4
@4550 learn_controller 1
'
# hk-signatures: the experiment's signatures and their thresholds.
signature_args=(--switch-step 4550)
