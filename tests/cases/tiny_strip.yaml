# A tiny press-rheometer strip for the smcFoam tests: 200 mm tool, 150 mm stack, 4.5 mm gap,
# closing at 1 mm/s. The tests make the paste Newtonian and isothermal by overrides
# (material.viscosity.n=1, alpha1=0) to compare with the exact squeeze flows (model.md §6).
name: tiny_strip
description: 2D strip of 40 x 6 cells for the smcFoam tests

geometry:
  tool_length: 200 mm
  tool_width: 450 mm
  stack_length: 150 mm
  stack_height: 4.5 mm
  sensors:
    P1: 15 mm
    P2: 45 mm
    P3: 75 mm
    P4: 105 mm
    P5: 135 mm

material: UPPH-GF-SMC

process:
  mold_temperature: 145 degC
  initial_temperature: 24 degC
  preheat_time: 10 s

press:
  profile:
    - [10 mm, -1 mm/s]
    - [0 mm, -1 mm/s]
  max_force: 10000 kN   # not reached: velocity control throughout
  controller: exact

numerics:
  foam:
    cells_x: 40
    cells_z: 6
    max_delta_t: 2.5 ms
    write_interval: 25 ms

output:
  max_time: 50 ms
