// No phase-fraction sources (included by VoF/alphaEqn.H)
zeroField Su;
zeroField Sp;
zeroField divU;
