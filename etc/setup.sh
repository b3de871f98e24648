# Shared set-up of ./Allrun and ./Alltest (sourced, not run).
# Idempotent: each step checks whether it is needed and says what it does.
set -euo pipefail

FOAMSMC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${FOAMSMC_VENV:-$FOAMSMC_ROOT/.venv}"
STAMP="$VENV/.foamsmc-installed"

say() { printf '==> %s\n' "$*"; }

setup_python() {
    local py="${PYTHON:-python3}"
    if [ ! -x "$VENV/bin/python" ]; then
        say "creating the virtual environment $VENV"
        "$py" -m venv "$VENV"
    fi
    # Reinstall only when the dependency declaration or the lock changed.
    local want
    want="$(cat "$FOAMSMC_ROOT/pyproject.toml" "$FOAMSMC_ROOT/requirements.lock" | sha256sum | cut -d' ' -f1)"
    if [ ! -f "$STAMP" ] || [ "$(cat "$STAMP")" != "$want" ]; then
        say "installing foamsmc and its pinned dependencies (requirements.lock)"
        "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
        "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check \
            -c "$FOAMSMC_ROOT/requirements.lock" -e "$FOAMSMC_ROOT[test]"
        echo "$want" > "$STAMP"
    else
        say "python environment up to date ($VENV)"
    fi
    export PATH="$VENV/bin:$PATH"
    export MPLBACKEND=Agg
}

# OpenFOAM: Debian's v1912 with headers and wmake from its source package, then smcFoam
# (etc/openfoam.sh).
setup_foam() {
    source "$FOAMSMC_ROOT/etc/openfoam.sh"
    setup_openfoam
    setup_solver
}
