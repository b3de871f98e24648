/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Application
    smcClosure

Description
    libsmc's orientation functions (fiberClosures.H) on tensors from standard
    input, for comparing them with foamsmc/orientation (tests).

    smcClosure CLOSURE [xi CI] < input

    Each input line: the six components of A (xx xy xz yy yz zz) and the nine
    of the velocity gradient L_ij = dv_i/dx_j (row by row). Each output line,
    17 significant digits: A4:E for the six unit tensors E = e_k e_l sym
    (kl = xx xy xz yy yz zz; 36 numbers, rows of 6), the Jeffery rate
    (6 numbers) and projectPhysical(A) (6 numbers).

\*---------------------------------------------------------------------------*/

#include "fiberClosures.H"

#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string>

using namespace Foam;

int main(int argc, char* argv[])
{
    if (argc != 2 && argc != 4)
    {
        std::cerr << "usage: smcClosure linear|quadratic|hybrid|ibof [xi CI]"
            << std::endl;
        return 2;
    }
    const word name(argv[1]);
    if (!fiberClosures::closureTypeNames.found(name))
    {
        std::cerr << "smcClosure: unknown closure " << name << std::endl;
        return 2;
    }
    const fiberClosures::closureType closure =
        fiberClosures::closureTypeNames[name];
    const scalar xi = argc == 4 ? std::atof(argv[2]) : 1;
    const scalar CI = argc == 4 ? std::atof(argv[3]) : 0;

    std::cout << std::setprecision(17);

    scalar a[6], l[9];
    while (true)
    {
        for (scalar& x : a) { std::cin >> x; }
        for (scalar& x : l) { std::cin >> x; }
        if (!std::cin)
        {
            break;
        }
        const symmTensor A(a[0], a[1], a[2], a[3], a[4], a[5]);
        const tensor L(l[0], l[1], l[2], l[3], l[4], l[5], l[6], l[7], l[8]);

        for (direction c = 0; c < symmTensor::nComponents; ++c)
        {
            // E with E_kl = E_lk = 1 for component c: A4:E = A4_ij(kl) summed
            // over both orders, halved for the off-diagonal ones
            symmTensor E(Zero);
            E.component(c) = 1;
            const bool diagonal = (c == 0 || c == 3 || c == 5);
            const symmTensor r
            (
                fiberClosures::contract(closure, A, E)/(diagonal ? 1 : 2)
            );
            for (direction i = 0; i < symmTensor::nComponents; ++i)
            {
                std::cout << r.component(i) << ' ';
            }
        }
        const symmTensor rate =
            fiberClosures::jefferyRate(closure, A, L, xi, CI);
        const symmTensor P = fiberClosures::projectPhysical(A);
        for (direction i = 0; i < symmTensor::nComponents; ++i)
        {
            std::cout << rate.component(i) << ' ';
        }
        for (direction i = 0; i < symmTensor::nComponents; ++i)
        {
            std::cout << P.component(i) << (i == 5 ? '\n' : ' ');
        }
    }

    return 0;
}


// ************************************************************************* //
