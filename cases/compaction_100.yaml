# Compaction trial at 100 % mold coverage: nothing flows sideways, the mold pressure is the
# compaction equation of state (model.md §6.4).  Slow closing keeps the viscous part small.
name: compaction_100
description: compaction test, 100 % coverage, 800 x 450 mm, 4.5 mm

geometry:
  tool_length: 800 mm
  tool_width: 450 mm
  stack_length: 800 mm
  stack_height: 4.5 mm
  sensors:
    P1: 32 mm
    P5: 450 mm
    P9: 709 mm

material: UPPH-GF-SMC

process:
  mold_temperature: 145 degC
  initial_temperature: 24 degC
  preheat_time: 10 s

press:
  profile:
    - [10 mm, -0.1 mm/s]
    - [0 mm, -0.1 mm/s]
  max_force: 4400 kN
  controller: exact

output:
  end_after_switch: 2 s
  profile_times: [-5 s, 0 s, 2 s]
