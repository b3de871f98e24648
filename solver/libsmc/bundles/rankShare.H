/*---------------------------------------------------------------------------*\
  foamsmc: compression molding of SMC
-------------------------------------------------------------------------------
Description
    The share [begin, end) of n items that rank proc takes: contiguous
    ranges in rank order, so the shares joined are the serial order
    (bundleCloud moves its share of the bundles, bundleContact finds the
    pairs of its share of the segments), of equal counts or of equal
    weights.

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

//- The share of the items 0 .. w.size() that rank proc takes, contiguous
//  in rank order, each about its part of the total weight w (the items'
//  costs)
inline labelPair rankShare
(
    const UList<scalar>& w,
    const label proc = Pstream::myProcNo()
)
{
    scalar total = 0;
    for (const scalar v : w) total += v;
    const scalar p = Pstream::nProcs();
    const scalar from = total*proc/p, to = total*(proc + 1)/p;
    label begin = 0, end = w.size();
    scalar sum = 0;
    forAll(w, i)
    {
        // an item goes to the rank its weight's middle falls in
        const scalar middle = sum + 0.5*w[i];
        if (middle < from) begin = i + 1;
        if (middle >= to && end == w.size()) end = i;
        sum += w[i];
    }
    if (proc == 0) begin = 0;
    if (proc == Pstream::nProcs() - 1) end = w.size();
    return labelPair(begin, max(begin, end));
}

} // End namespace Foam

#endif
