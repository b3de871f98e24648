/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
-------------------------------------------------------------------------------
Description
    The share [begin, end) of n items that rank proc takes: contiguous
    ranges in rank order, so the shares joined are the serial order
    (bundleCloud moves its share of the bundles, bundleContact finds the
    pairs of its share of the segments).

\*---------------------------------------------------------------------------*/

#ifndef rankShare_H
#define rankShare_H

#include "labelPair.H"
#include "Pstream.H"

namespace Foam
{

inline labelPair rankShare
(
    const label n,
    const label proc = Pstream::myProcNo()
)
{
    const scalar p = Pstream::nProcs();
    return labelPair
    (
        label(scalar(n)*proc/p),
        proc == Pstream::nProcs() - 1 ? n : label(scalar(n)*(proc + 1)/p)
    );
}

} // End namespace Foam

#endif
