"""foamsmc: compression molding of Sheet Molding Compound.

Material models, characterization fits, a 1D press-rheometer model and an
OpenFOAM case pipeline, after Meyer et al., J. Non-Newtonian Fluid Mech. 310
(2022) 104940.  Everything inside the package works in SI units (m, s, kg, Pa,
K); engineers' units are converted once, by :mod:`foamsmc.units`, where input
is read and output written.
"""

__version__ = "0.1.0"
