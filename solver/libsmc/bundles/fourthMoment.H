/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
-------------------------------------------------------------------------------
Class
    Foam::fourthMoment

Description
    A fully symmetric fourth-order tensor, sum w p p p p over directions p
    (15 components): the bundles' own A4, exact, where an orientation
    tensor model needs a closure. B:D gives (B:D)_ij = B_ijkl D_kl.

\*---------------------------------------------------------------------------*/

#ifndef fourthMoment_H
#define fourthMoment_H

#include "symmTensor.H"
#include "FixedList.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

class fourthMoment
{
    //- Component of the multiset {i, j, k, l} with the powers a of x and
    //  b of y (4 - a - b of z), in the order add() fills them
    static label index(const label a, const label b)
    {
        // a from 4 down to 0; within, b from 4 - a down to 0
        label i = 0;
        for (label A = 4; A > a; --A) i += 5 - A;
        return i + (4 - a - b);
    }

    FixedList<scalar, 15> c_;


public:

    fourthMoment()
    {
        c_ = scalar(0);
    }

    //- The 15 components (powers of x, y, z: 400, 310, 301, 220, ...)
    const FixedList<scalar, 15>& components() const
    {
        return c_;
    }

    FixedList<scalar, 15>& components()
    {
        return c_;
    }

    //- Add w p p p p
    void add(const vector& p, const scalar w)
    {
        const scalar x[5] = {1, p.x(), sqr(p.x()), pow3(p.x()), pow4(p.x())};
        const scalar y[5] = {1, p.y(), sqr(p.y()), pow3(p.y()), pow4(p.y())};
        const scalar z[5] = {1, p.z(), sqr(p.z()), pow3(p.z()), pow4(p.z())};
        label i = 0;
        for (label a = 4; a >= 0; --a)
        {
            for (label b = 4 - a; b >= 0; --b)
            {
                c_[i++] += w*x[a]*y[b]*z[4 - a - b];
            }
        }
    }

    //- Add f B
    void add(const fourthMoment& B, const scalar f)
    {
        forAll(c_, i)
        {
            c_[i] += f*B.c_[i];
        }
    }

    //- B_ijkl
    scalar component(const label i, const label j, const label k, const label l)
    const
    {
        label n[3] = {0, 0, 0};
        ++n[i]; ++n[j]; ++n[k]; ++n[l];
        return c_[index(n[0], n[1])];
    }

    //- (B:D)_ij = B_ijkl D_kl
    symmTensor operator&&(const symmTensor& D) const
    {
        symmTensor s(Zero);
        const label ij[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
        for (label m = 0; m < 6; ++m)
        {
            scalar sum = 0;
            for (label k = 0; k < 3; ++k)
            {
                for (label l = 0; l < 3; ++l)
                {
                    // D_kl of a symmTensor (xx xy xz yy yz zz)
                    const label a = min(k, l), b = max(k, l);
                    sum +=
                        component(ij[m][0], ij[m][1], k, l)
                       *D.component(3*a + b - a*(a + 1)/2);
                }
            }
            s.component(m) = sum;
        }
        return s;
    }
};


} // End namespace Foam

#endif

// ************************************************************************* //
