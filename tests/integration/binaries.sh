# SPDX-License-Identifier: Apache-2.0
# The binaries of a build tree, sourced by the integration tests once `build` is set.
plant=$build/plant/hk-plant
controller=$build/controller/hk-controller
monitor=$build/monitor/hk-monitor
param=$build/controller/hk-param
tap=$build/tests/hk_test_report_tap
responder=$build/tests/hk_test_motor_responder
injector=$build/tests/hk_test_frame_injector
adversary=$build/tests/hk_test_adversary
