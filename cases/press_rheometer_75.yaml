# Press rheometer, 75 % mold coverage (Meyer et al. 2022, section 4):
# 4 sheets of 600 x 450 mm, 4.5 mm high, in the 800 x 450 mm tool at 145 degC.
name: press_rheometer_75
description: press rheometer trial, 75 % coverage, 4 sheets 600 x 450 mm, 4.5 mm

geometry:
  tool_length: 800 mm
  tool_width: 450 mm
  stack_length: 600 mm
  stack_height: 4.5 mm
  sensors:              # pressure sensors on the centre line, x from the tool's closed end
    P1: 32 mm
    P2: 146 mm
    P3: 248 mm
    P5: 450 mm
    P6: 552 mm
    P7: 604 mm
    P9: 709 mm

material: UPPH-GF-SMC

process:
  mold_temperature: 145 degC
  initial_temperature: 24 degC
  preheat_time: 10 s    # on the bottom mold before the upper mold touches

press:
  profile:              # (gap, closing speed), linear in the gap, until max_force
    - [10 mm, -1 mm/s]
    - [0 mm, -1 mm/s]
  max_force: 4400 kN    # nominal mold pressure 4400 kN / (0.8 m x 0.45 m) = 122 bar
  controller: exact     # exact | pi | pi_paper
  control_period: 10 ms # the press acts once per period (see docs/press.md)
  P_p: 0.5              # gains of the paper's discrete PI (controller: pi_paper)
  P_i: 0.5

numerics:
  oned:
    cells: 80             # converged; the paper used 40 points
    temperature: conduction
  foam:                   # a 2D strip through the hold (output.end_after_switch)
    cells_x: 160
    cells_z: 6
    max_delta_t: 5 ms
    max_delta_t_filled: 25 ms  # the hold (the charge at rest): 50 ms left the sensors 3-5 bar off
    processors: 2

output:
  end_after_switch: 8 s
  profile_times: [-1 s, 0 s, 0.5 s, 1 s, 2 s, 8 s]
