"""Material models of the SMC: pure, vectorised numpy functions in SI units.

- :mod:`.viscosity`  Cross-WLF-like paste viscosity, equivalent shear rate, eta2
- :mod:`.compaction` tabulated compaction equation of state p(rho)
- :mod:`.friction`   power-law hydrodynamic mold friction
- :mod:`.thermal`    transverse heat conduction with gap conductance
"""
