/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "fiberClosures.H"
#include "mathematicalConstants.H"

// * * * * * * * * * * * * * * * Static Data  * * * * * * * * * * * * * * * //

const Foam::Enum<Foam::fiberClosures::closureType>
Foam::fiberClosures::closureTypeNames
({
    { closureType::linear, "linear" },
    { closureType::quadratic, "quadratic" },
    { closureType::hybrid, "hybrid" },
    { closureType::ibof, "ibof" },
});


namespace
{

// Chung & Kwon (2002), fifth-order fit: exponents (p, q) of II^p III^q and
// the coefficients of beta_3, beta_4, beta_6, in the paper's order (the
// table of foamsmc/orientation/closures.py, checked against fiberoripy)
struct ibofTerm { int p; int q; double b3; double b4; double b6; };

const ibofTerm ibofTable[21] =
{
    {0, 0, 24.940908165786, -0.497217790110754, 23.4146291570999},
    {1, 0, -435.101153160329, 23.4980797511405, -412.048043372534},
    {2, 0, 3723.89335663877, -391.044251397838, 3195.53200392089},
    {0, 1, 7034.43657916476, 153.965820593506, 5732.59594331015},
    {0, 2, 823995.187366106, 152772.950743819, -48521.2803064813},
    {1, 1, -133931.929894245, -2137.55248785646, -60500.6113515592},
    {2, 1, 880683.515327916, -4001.38947092812, -47717.3740017567},
    {1, 2, -9916306.90741981, -1859493.05922308, 5990664.86689836},
    {3, 0, -15939.2396237307, 2960.04865275814, -11065.6935176569},
    {0, 3, 8009700.26849796, 2477178.10054366, -46054358.0680696},
    {3, 1, -2370104.58689252, 101013.983339062, 2030429.60322874},
    {2, 2, 37901059.9355267, 7323414.94213578, -55660615.6734835},
    {1, 3, -33701082.0273821, -14791902.7644202, 567424911.007837},
    {4, 0, 32221.9416256417, -10409.2072189767, 12896.7058686204},
    {0, 4, -257258805.870567, -63514992.9624336, -1527528549.56514},
    {4, 1, 2144190.90344474, -247435.106210237, -4993217.46092534},
    {3, 2, -44927559.185149, -9029803.78929272, 132124828.143333},
    {2, 3, -21313392.0223355, 7249697.96807399, -1623599946.20983},
    {1, 4, 1570767023.72204, 487093452.892595, 7925268498.82218},
    {5, 0, -23215.3488525298, 13808.8690964946, 4667.67581292985},
    {0, 5, -3957693983.04473, -1601621786.14234, -12805077827.9459},
};

} // End anonymous namespace


// * * * * * * * * * * * * * * * Functions  * * * * * * * * * * * * * * * * //

Foam::FixedList<Foam::scalar, 6>
Foam::fiberClosures::ibofBetas(const symmTensor& A)
{
    const scalar II = 0.5*(sqr(tr(A)) - (A && A));
    const scalar III = det(A);

    scalar powII[6], powIII[6];
    powII[0] = powIII[0] = 1;
    for (int k = 1; k < 6; ++k)
    {
        powII[k] = powII[k-1]*II;
        powIII[k] = powIII[k-1]*III;
    }

    scalar b3 = 0, b4 = 0, b6 = 0;
    for (const ibofTerm& t : ibofTable)
    {
        const scalar m = powII[t.p]*powIII[t.q];
        b3 += t.b3*m;
        b4 += t.b4*m;
        b6 += t.b6*m;
    }

    const scalar b1 =
        3.0/5.0
       *(
          - 1.0/7.0
          + 1.0/5.0*b3*(1.0/7.0 + 4.0/7.0*II + 8.0/3.0*III)
          - b4*(1.0/5.0 - 8.0/15.0*II - 14.0/15.0*III)
          - b6
           *(
                1.0/35.0 - 24.0/105.0*III - 4.0/35.0*II
              + 16.0/15.0*II*III + 8.0/35.0*sqr(II)
            )
        );
    const scalar b2 =
        6.0/7.0
       *(
            1.0 - 1.0/5.0*b3*(1.0 + 4.0*II) + 7.0/5.0*b4*(1.0/6.0 - II)
          - b6*(-1.0/5.0 + 2.0/3.0*III + 4.0/5.0*II - 8.0/5.0*sqr(II))
        );
    const scalar b5 = -4.0/5.0*b3 - 7.0/5.0*b4 - 6.0/5.0*b6*(1.0 - 4.0/3.0*II);

    FixedList<scalar, 6> b;
    b[0] = b1; b[1] = b2; b[2] = b3; b[3] = b4; b[4] = b5; b[5] = b6;
    return b;
}


Foam::symmTensor Foam::fiberClosures::contract
(
    const closureType closure,
    const symmTensor& A,
    const symmTensor& D
)
{
    const symmTensor& I = symmTensor::I;

    switch (closure)
    {
        case closureType::linear:
        {
            return
                -3.0/35.0*symOuterContract(I, I, D)
              + 6.0/7.0*symOuterContract(I, A, D);
        }
        case closureType::quadratic:
        {
            return A*(A && D);
        }
        case closureType::hybrid:
        {
            const scalar f = 1 - 27*det(A);
            return
                (1 - f)*contract(closureType::linear, A, D)
              + f*contract(closureType::quadratic, A, D);
        }
        case closureType::ibof:
        {
            const FixedList<scalar, 6> b = ibofBetas(A);
            const symmTensor A2(symm(A & A));

            // S is linear: group the six products by their first factor
            return
                symOuterContract(I, b[0]*I + b[1]*A + b[3]*A2, D)
              + symOuterContract(A, b[2]*A + b[4]*A2, D)
              + symOuterContract(A2, b[5]*A2, D);
        }
    }
    return Zero;
}


Foam::symmTensor Foam::fiberClosures::jefferyRate
(
    const closureType closure,
    const symmTensor& A,
    const tensor& L,
    const scalar xi,
    const scalar CI
)
{
    const symmTensor D(symm(L));
    const tensor W(skew(L));

    // W.A - A.W is symmetric for symmetric A and skew W: keep its symmetric
    // part (drops the rounding)
    symmTensor rate
    (
        symm((W & A) - (A & W))
      + xi*(twoSymm(D & A) - 2*contract(closure, A, D))
    );

    if (CI > 0)
    {
        const scalar gammaDot = Foam::sqrt(2*(D && D));
        rate += 2*CI*gammaDot*(symmTensor::I - 3*A);
    }

    return rate;
}


Foam::vector Foam::fiberClosures::spectrum(const symmTensor& A)
{
    // Closed form for symmetric 3x3 (trigonometric solution of the
    // characteristic cubic); OpenFOAM v1912's eigenValues fails on the
    // degenerate spectra orientation tensors have (planar isotropic: 1/2,
    // 1/2, 0)
    const scalar q = tr(A)/3;
    const scalar p1 = sqr(A.xy()) + sqr(A.xz()) + sqr(A.yz());
    const scalar p2 =
        sqr(A.xx() - q) + sqr(A.yy() - q) + sqr(A.zz() - q) + 2*p1;

    if (p2 <= sqr(SMALL*mag(q)) || p2 == 0)
    {
        return vector(q, q, q);
    }

    const scalar p = Foam::sqrt(p2/6);
    const scalar r =
        max(min(det((A - q*symmTensor::I)/p)/2, scalar(1)), scalar(-1));
    const scalar phi = Foam::acos(r)/3;

    const scalar l3 = q + 2*p*Foam::cos(phi);
    const scalar l1 = q + 2*p*Foam::cos(phi + constant::mathematical::twoPi/3);
    return vector(l1, 3*q - l1 - l3, l3);
}


Foam::vector Foam::fiberClosures::eigenDirection
(
    const symmTensor& A,
    const scalar lambda
)
{
    // The null direction of A - lambda I: the largest cross product of two
    // of its rows; zero if lambda is not a simple eigenvalue
    const symmTensor M(A - lambda*symmTensor::I);
    const vector r0(M.xx(), M.xy(), M.xz());
    const vector r1(M.xy(), M.yy(), M.yz());
    const vector r2(M.xz(), M.yz(), M.zz());

    vector e(r0 ^ r1);
    for (const vector& c : {r0 ^ r2, r1 ^ r2})
    {
        if (magSqr(c) > magSqr(e))
        {
            e = c;
        }
    }

    const scalar scale = magSqr(r0) + magSqr(r1) + magSqr(r2);
    return magSqr(e) > 1e-24*sqr(scale) ? e/mag(e) : vector::zero;
}


Foam::symmTensor Foam::fiberClosures::projectPhysical(const symmTensor& A)
{
    const vector lambda(spectrum(A));    // ascending

    // Eigenvalues above -1e-8 count as zero: the closed form is accurate to
    // about that near a double eigenvalue (aligned: 1, 0, 0)
    symmTensor P(A);
    if (lambda.x() < -1e-8)
    {
        // Rare (IBOF drifts a planar A_zz slightly negative). One negative
        // eigenvalue: remove its part; two: keep the largest one's part.
        if (lambda.y() >= 0)
        {
            const vector e(eigenDirection(A, lambda.x()));
            P = A - lambda.x()*sqr(e);
        }
        else
        {
            const vector e(eigenDirection(A, lambda.z()));
            P = lambda.z()*sqr(e);
        }
    }

    const scalar trP = tr(P);
    return trP > 0 ? P/trP : symmTensor::I/3;
}


// ************************************************************************* //
