#!/usr/bin/env bash
# Proves the OpenFOAM toolchain of etc/openfoam.sh end to end:
#   1. setup_openfoam (installs/fetches/builds what is missing),
#   2. builds a renamed copy of Debian's interFoam source (interFoamCheck) with
#      wmake against the packaged libraries in /usr/lib, into build/bin,
#   3. runs the damBreak tutorial, shortened to endTime 0.1, with the stock
#      /usr/bin/interFoam (once with WM_PROJECT_DIR = the source tree, as
#      etc/openfoam.sh exports it, once with Debian's /usr/share/openfoam) and
#      with interFoamCheck,
#   4. compares: same time steps, same final time, sum of alpha.water within
#      1e-10, solver ends normally.
# Prints the time of each step and a closing 'N passed, N failed' line.
# Work folder: a temporary dir, removed at the end (FOAMSMC_KEEP=1 keeps it).
set -euo pipefail
source "$(dirname "$0")/openfoam.sh"

T0=$(date +%s.%N)
T_LAST=$T0
TIMINGS=()
lap() {  # lap LABEL: record the seconds since the previous lap
    local now; now=$(date +%s.%N)
    TIMINGS+=("$(awk -v a="$T_LAST" -v b="$now" -v l="$1" 'BEGIN { printf "%-28s %6.1f s", l, b - a }')")
    T_LAST=$now
}

setup_openfoam
lap setup_openfoam

WORK="$(mktemp -d "${TMPDIR:-/tmp}/foamsmc-openfoam-check.XXXXXX")"
if [ "${FOAMSMC_KEEP:-0}" = 1 ]; then
    say "work folder kept: $WORK"
else
    trap 'rm -rf "$WORK"' EXIT
fi

# --- build the renamed copy of interFoam --------------------------------------
APP="$WORK/interFoamCheck"
mkdir -p "$APP"
cp "$FOAM_SOLVERS"/multiphase/interFoam/*.[CH] "$APP"/
cp -r "$FOAM_SOLVERS/multiphase/interFoam/Make" "$APP"/
mv "$APP/interFoam.C" "$APP/interFoamCheck.C"
printf 'interFoamCheck.C\n\nEXE = $(FOAM_USER_APPBIN)/interFoamCheck\n' > "$APP/Make/files"
# The original refers to ../VoF relative to its own folder.
sed -i 's|-I\.\./VoF|-I$(FOAM_SOLVERS)/multiphase/VoF|' "$APP/Make/options"
rm -f "$FOAM_USER_APPBIN/interFoamCheck"
say "building interFoamCheck with wmake (log: $WORK/log.wmake)"
if ! (cd "$APP" && wmake) > "$WORK/log.wmake" 2>&1; then
    tail -n 40 "$WORK/log.wmake" >&2
    echo "error: wmake of interFoamCheck failed" >&2
    exit 1
fi
lap "wmake interFoamCheck"
if ldd "$FOAM_USER_APPBIN/interFoamCheck" | grep -q 'not found'; then
    ldd "$FOAM_USER_APPBIN/interFoamCheck" | grep 'not found' >&2
    echo "error: interFoamCheck has unresolved libraries" >&2
    exit 1
fi

# --- the case ----------------------------------------------------------------
BASE="$WORK/damBreak"
cp -r "$FOAM_TUTORIALS/multiphase/interFoam/laminar/damBreak/damBreak" "$BASE"
sed -i -e 's/^endTime .*/endTime         0.1;/' \
       -e 's/^writePrecision .*/writePrecision  17;/' "$BASE/system/controlDict"
say "meshing damBreak (blockMesh, setFields), endTime 0.1"
(cd "$BASE" && cp 0/alpha.water.orig 0/alpha.water && blockMesh > log.blockMesh 2>&1 \
    && setFields > log.setFields 2>&1) || { tail -n 20 "$BASE"/log.* >&2; exit 1; }
lap "blockMesh + setFields"

# run NAME SOLVER [VAR=VALUE...]: solve a copy of the meshed case
run() {
    local name="$1" solver="$2"; shift 2
    cp -r "$BASE" "$WORK/$name"
    say "running $name: $solver${*:+ with $*}"
    if ! (cd "$WORK/$name" && env "$@" "$solver" > log.solver 2>&1); then
        tail -n 20 "$WORK/$name/log.solver" >&2
        echo "error: $solver failed on damBreak" >&2
        return 1
    fi
    lap "damBreak $name"
}
run stock /usr/bin/interFoam
run stock-debian-etc /usr/bin/interFoam WM_PROJECT_DIR=/usr/share/openfoam
run check "$FOAM_USER_APPBIN/interFoamCheck"

# --- compare -----------------------------------------------------------------
steps() { grep -c '^Time = ' "$WORK/$1/log.solver"; }
latest() { (cd "$WORK/$1" && ls -d [0-9]* | sort -g | tail -n 1); }
alpha_sum() {  # sum of the internalField of alpha.water at the latest time
    awk '/^internalField/ { f = 1; next }
         f == 1 && /^[0-9]+$/ { n = $1; f = 2; next }
         f == 2 && /^\($/ { f = 3; next }
         f == 3 && /^\)$/ { f = 4; next }
         f == 3 { s += $1; c++ }
         END { if (c != n || n == 0) exit 1; printf "%.17g\n", s }' \
        "$WORK/$1/$(latest "$1")/alpha.water"
}
PASS=0 FAIL=0
expect() {  # expect DESCRIPTION CONDITION...
    local what="$1"; shift
    if "$@"; then PASS=$((PASS + 1)); echo "    ok    $what"
    else FAIL=$((FAIL + 1)); echo "    FAIL  $what"; fi
}
same_steps() { [ "$(steps "$1")" = "$(steps "$2")" ] && [ "$(steps "$1")" -gt 0 ]; }
same_latest() { [ "$(latest "$1")" = "$(latest "$2")" ]; }
close_alpha() {
    awk -v a="$(alpha_sum "$1")" -v b="$(alpha_sum "$2")" \
        'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-10) }'
}
ended() { grep -q '^End' "$WORK/$1/log.solver"; }

say "comparing (steps, final time, sum of alpha.water)"
for c in stock stock-debian-etc check; do
    printf '    %-17s %4s steps, final time %s, sum(alpha.water) = %s, %s\n' "$c" \
        "$(steps "$c")" "$(latest "$c")" "$(alpha_sum "$c")" \
        "$(awk '/^ExecutionTime/ { t = $3 } END { printf "ExecutionTime %.2f s", t }' "$WORK/$c/log.solver")"
done
for c in stock stock-debian-etc check; do expect "$c ended normally" ended "$c"; done
for c in stock-debian-etc check; do
    expect "$c: same number of time steps as stock" same_steps stock "$c"
    expect "$c: same final time as stock" same_latest stock "$c"
    expect "$c: sum(alpha.water) within 1e-10 of stock" close_alpha stock "$c"
    if diff -rq "$WORK/stock/$(latest stock)" "$WORK/$c/$(latest "$c")" > /dev/null 2>&1; then
        echo "    (info) $c: final fields byte-identical to stock"
    else
        echo "    (info) $c: final fields differ in the bytes from stock"
    fi
done

say "timings"
T_LAST=$T0; lap total
printf '    %s\n' "${TIMINGS[@]}"
echo "openfoam-check: $PASS passed, $FAIL failed"
[ "$FAIL" -eq 0 ]
