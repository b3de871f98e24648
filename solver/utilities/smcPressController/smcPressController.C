/*---------------------------------------------------------------------------*\
    foamsmc: compression molding of Sheet Molding Compound (smcFoam).
    Built on OpenFOAM v1912; GPL-3.0-or-later like OpenFOAM.
-------------------------------------------------------------------------------
Application
    smcPressController

Description
    libsmc's pressController driven by calls read from standard input, for
    comparing it with foamsmc/press.py on the same inputs (tests).

    smcPressController [CASE] < input

    The controller is built as smcFoam builds it, from
    CASE/constant/pressProperties (CASE defaults to the current folder;
    nothing else of a case is read). Each input line is one call, in SI units
    and in the order smcFoam makes them; blank lines and lines starting
    with # are skipped:

        start t h           start(t, h): the run begins at time t at gap h
        deltaT t dt         limitDeltaT(t, dt): the step from t the press
                            allows when the solver wants dt
        step t dt h F       update(t, dt, h, F): an accepted step ending at
                            t, of size dt, at gap h with force F
        trial i hdot F      constrain(i, hdot, F): the force F converged at
                            trial speed hdot in time step i; the speed it
                            returns becomes the step's (setSpeed), as in
                            smcFoam's pressConstraint.H
        profile h           profileSpeed(h)

    One output line per call, 17 significant digits: the call's value (the
    speed for start and step, the time step for deltaT, the next trial speed
    for trial, the profile speed for profile), then speed(), mode()
    (velocity | force), switchTime() (-1 before the switch), hdotM() and
    constrained() (0 | 1). The controller's own messages (Info) go to
    standard error. An unknown call or a short line: message, exit code 2.

\*---------------------------------------------------------------------------*/

#include "pressController.H"
#include "Time.H"

#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

using namespace Foam;

int main(int argc, char* argv[])
{
    if (argc > 2)
    {
        std::cerr << "usage: smcPressController [CASE] < input" << std::endl;
        return 2;
    }
    fileName caseDir(argc == 2 ? argv[1] : ".");
    caseDir.toAbsolute();
    caseDir.clean();

    // The results on standard output, Info (Sout writes to std::cout) to
    // standard error: a reader of the results sees only them
    std::ostream out(std::cout.rdbuf());
    std::cout.rdbuf(std::cerr.rdbuf());
    out << std::setprecision(17);

    autoPtr<Time> runTimePtr(Time::New(caseDir));
    pressController press(runTimePtr());

    std::string line;
    while (std::getline(std::cin, line))
    {
        std::istringstream is(line);
        std::string call;
        if (!(is >> call) || call[0] == '#')
        {
            continue;
        }

        scalar a = 0, b = 0, c = 0, d = 0, value = 0;
        bool ok = true;
        if (call == "start")
        {
            ok = bool(is >> a >> b);
            if (ok)
            {
                press.start(a, b);
                value = press.speed();
            }
        }
        else if (call == "deltaT")
        {
            ok = bool(is >> a >> b);
            value = ok ? press.limitDeltaT(a, b) : 0;
        }
        else if (call == "step")
        {
            ok = bool(is >> a >> b >> c >> d);
            if (ok)
            {
                press.update(a, b, c, d);
                value = press.speed();
            }
        }
        else if (call == "trial")
        {
            label i = 0;
            ok = bool(is >> i >> b >> c);
            if (ok)
            {
                value = press.constrain(i, b, c);
                press.setSpeed(value);
            }
        }
        else if (call == "profile")
        {
            ok = bool(is >> a);
            value = ok ? press.profileSpeed(a) : 0;
        }
        else
        {
            std::cerr << "smcPressController: unknown call " << call
                << std::endl;
            return 2;
        }
        if (!ok)
        {
            std::cerr << "smcPressController: too few numbers in: " << line
                << std::endl;
            return 2;
        }

        out << value << ' ' << press.speed() << ' ' << press.mode() << ' '
            << press.switchTime() << ' ' << press.hdotM() << ' '
            << press.constrained() << std::endl;
    }

    return 0;
}


// ************************************************************************* //
