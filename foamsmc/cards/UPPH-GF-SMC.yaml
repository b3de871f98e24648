# Material card: UPPH glass-fiber SMC (23 vol-% glass, 25 mm fibers, 200 fibers per bundle).
# Values from Meyer, Ilinzeer, Hrymak, Henning, Kärger, J. Non-Newtonian Fluid Mech. 310 (2022)
# 104940, tables 1-4 and the compaction figure/appendix; corrections in docs/physics.md.
# Units are written as engineers write them and converted to SI when the card is read.
name: UPPH-GF-SMC
source: Meyer et al. 2022, J. Non-Newtonian Fluid Mech. 310, 104940
density: 1480 kg/m^3

viscosity:                  # Cross-WLF-like paste viscosity (paper table 2)
  model: cross_wlf
  D1: 72 kPa s
  shear_rate_0: 0.1 1/s     # fixed, not fitted
  n: 0.385
  T_star: 40.73 degC
  alpha1: 7.94
  alpha2: 105.96 K          # a temperature difference

compaction:                 # equation of state p(E), E = ln(h/h0) = ln(rho0/rho)
  table: interpolation      # the averaged curve of the paper's compaction figure
  interpolation: pchip
  tension_modulus: 0 bar    # E > 0 carries no tension
  tables:
    interpolation:
      source: averaged rising flank, compaction figure ("Interpolation")
      pressure_unit: bar
      hencky_strain: [0, -0.0668219, -0.0968282, -0.11722, -0.134944, -0.148811, -0.160234, -0.169341, -0.177165, -0.183107, -0.187687, -0.19185, -0.195594, -0.199551, -0.203702, -0.20774, -0.211331, -0.214258, -0.21665, -0.218996]
      pressure: [0, 6.31, 12.63, 18.94, 25.26, 31.57, 37.89, 44.21, 50.52, 56.84, 63.15, 69.47, 75.78, 82.1, 88.42, 94.73, 101.05, 107.36, 113.68, 120]
    appendix:
      source: appendix table; printed as MPa, the values are bar (they end at the nominal 122 bar)
      pressure_unit: bar
      hencky_strain: [-0, -0.077, -0.1098, -0.1325, -0.1496, -0.1638, -0.1749, -0.184, -0.1923, -0.1982, -0.2029, -0.2073, -0.2116, -0.2167, -0.2219, -0.227, -0.2317, -0.2349, -0.2378, -0.2407]
      pressure: [0, 6.3, 12.6, 18.9, 25.3, 31.6, 37.9, 44.2, 50.5, 56.8, 63.2, 69.5, 75.8, 82.1, 88.4, 94.7, 101.1, 107.4, 113.7, 120]

friction:                   # hydrodynamic power-law mold friction (paper table 4)
  model: power_law
  lambda: 3.0 MN s/m^3
  m: 0.6
  v0: 1 mm/s

thermal:                    # transverse properties (paper table 1)
  specific_heat: 1530 J/(kg K)
  conductivity: 0.163 W/(m K)
  gap_conductance: 403 W/(m^2 K)

fibers:
  volume_fraction: 0.23
  length: 25 mm
  bundle_area: 0.03 mm^2    # equivalent radius 0.0977 mm, aspect ratio l/(2R) = 127.9
  youngs_modulus: 72 GPa
  shape_factor: 1.0         # xi of Jeffery's equation: long slender bundles
  interaction: 0.0          # Folgar-Tucker C_I; plain Jeffery for planar SMC flow
  closure: ibof
