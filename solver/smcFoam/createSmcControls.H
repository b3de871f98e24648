// smcFoam's switches, declared once and read by readSmcControls.H
bool correctPhi, checkMeshCourantNo, viscousTranspose, wallViscosityFromCell;
bool alphaOuterCorrectors, smcMassCorrection, compactionRelaxation;
bool scaleFlowWithSpeed, initialisePotentialFlow;
word relaxationForm, consistentCoupling;
scalar maxRAtURatio, viscosityRelaxation, maxVelocity;

#include "readSmcControls.H"
