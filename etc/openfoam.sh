# OpenFOAM toolchain set-up (sourced, not run), in the style of etc/setup.sh.
#
#   source etc/openfoam.sh
#   setup_openfoam            # install/fetch/build what is missing, export the environment
#   wmake                     # in a solver folder: builds into $FOAM_USER_APPBIN (build/bin)
#
# What it does, each step only when needed (checks are cheap; stamp files
# mark finished steps, so a rerun with nothing missing takes well under 1 s):
#   1. apt-get install Debian's `openfoam` (OpenFOAM v1912: binaries in /usr/bin,
#      libraries directly in /usr/lib, etc/ in /usr/share/openfoam/etc) and what
#      wmake needs: g++, make, dpkg-dev. Debian's wmake rules (30_hardening.patch)
#      call `dpkg-buildflags`, and dpkg-source unpacks the source, hence dpkg-dev.
#      flex/bison are NOT needed (wmake/src builds lemon and wmkdepend from C/C++;
#      only the "old" flex wmkdep uses flex), nor libopenmpi-dev (libPstream is
#      prebuilt; copies of interFoam, compressibleInterFoam and MPPICInterFoam
#      build without mpi.h), nor zlib1g-dev (zlib.h is only used by gzstream.h,
#      which no solver header pulls in; the images have zlib1g-dev anyway).
#      `apt-get update` is run only if a package has no install candidate or the
#      install fails on stale lists.
#   2. Debian's source package of exactly the installed version, fetched through
#      a private deb-src list under build/ (the system's apt sources, lists and
#      caches are not touched), unpacked with dpkg-source -x (Debian patches applied).
#      The mirror is the system's own (its apt sources) or FOAMSMC_DEBSRC_URI.
#   3. wmake's own tools (lemon, wmkdepend) built into the source tree.
#   4. lnInclude folders for the src/ libraries whose headers a solver derived
#      from interFoam / compressibleInterFoam (plus lagrangian clouds) includes.
#   5. exports the environment (see _foamsmc_of_env).
#
# Layout (build/ is git-ignored):
#   build/openfoam-src/apt/            private sources.list.d, lists, cache
#   build/openfoam-src/dl/             .dsc, .orig.tar.bz2, .debian.tar.xz
#   build/openfoam-src/openfoam-VER/   unpacked source tree = WM_PROJECT_DIR
#   build/openfoam-src/log/            logs of the steps (shown on failure)
#   build/bin, build/lib               FOAM_USER_APPBIN, FOAM_USER_LIBBIN
set -euo pipefail

FOAMSMC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FOAMSMC_OF_ROOT="$FOAMSMC_ROOT/build/openfoam-src"

say() { printf '==> %s\n' "$*"; }

# Packages needed to run and to compile solvers against the packaged libraries.
FOAMSMC_OF_PACKAGES=(openfoam g++ make dpkg-dev)

# lnInclude folders (relative to the source tree). This is the transitive
# closure of the -I$(LIB_SRC)/X/lnInclude entries over the Make/options of
# interFoam, compressibleInterFoam (+ its VoFphaseCompressibleTurbulenceModels
# and twoPhaseMixtureThermo), MPPICInterFoam and DPMFoam, i.e. each listed
# library's own Make/options pulled in recursively, plus the two folders every
# wmake build includes (OpenFOAM, OSspecific/POSIX) and a few libraries those
# solvers link whose headers a derived solver may want (lagrangian/turbulence,
# transportModels/twoPhaseProperties, waveModels). More can be added later with
# `openfoam_lninclude DIR...`.
FOAMSMC_OF_LNINCLUDE=(
    src/OpenFOAM
    src/OSspecific/POSIX
    src/fileFormats
    src/surfMesh
    src/meshTools
    src/finiteVolume
    src/fvOptions
    src/sampling
    src/dynamicMesh
    src/dynamicFvMesh
    src/mesh/extrudeModel
    src/parallel/decompose/decompositionMethods
    src/parallel/distributed
    src/transportModels/incompressible
    src/transportModels/compressible
    src/transportModels/interfaceProperties
    src/transportModels/twoPhaseMixture
    src/transportModels/immiscibleIncompressibleTwoPhaseMixture
    src/transportModels/twoPhaseProperties
    src/TurbulenceModels/turbulenceModels
    src/TurbulenceModels/incompressible
    src/TurbulenceModels/compressible
    src/TurbulenceModels/phaseCompressible
    src/TurbulenceModels/phaseIncompressible
    src/thermophysicalModels/specie
    src/thermophysicalModels/basic
    src/thermophysicalModels/reactionThermo
    src/thermophysicalModels/radiation
    src/thermophysicalModels/thermophysicalProperties
    src/thermophysicalModels/SLGThermo
    src/thermophysicalModels/solidSpecie
    src/thermophysicalModels/solidThermo
    src/regionModels/regionModel
    src/regionModels/surfaceFilmModels
    src/lagrangian/basic
    src/lagrangian/distributionModels
    src/lagrangian/intermediate
    src/lagrangian/turbulence
    src/waveModels
    applications/solvers/multiphase/compressibleInterFoam/VoFphaseCompressibleTurbulenceModels
)

# Run "$@" with its output in log file $1 (under build/openfoam-src/log);
# on failure show the end of the log.
_foamsmc_of_logged() {
    local log="$FOAMSMC_OF_ROOT/log/$1"; shift
    mkdir -p "${log%/*}"
    if ! "$@" >"$log" 2>&1; then
        tail -n 40 "$log" >&2
        printf '\nerror: %s failed, full log: %s\n' "$*" "$log" >&2
        return 1
    fi
}

_foamsmc_of_installed() {  # is Debian package $1 installed?
    case "$(dpkg-query -W -f='${db:Status-Abbrev}' "$1" 2>/dev/null || true)" in
        ii*) return 0 ;;
    esac
    return 1
}

_foamsmc_of_in() { (cd "$1" && shift && "$@"); }  # run "${@:2}" in folder $1

_foamsmc_of_sudo() {  # run as root (the machines run as root; sudo elsewhere)
    if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

# Step 1: Debian packages.
_foamsmc_of_packages() {
    local p missing=() need_update=
    for p in "${FOAMSMC_OF_PACKAGES[@]}"; do
        _foamsmc_of_installed "$p" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    for p in "${missing[@]}"; do
        apt-cache show "$p" >/dev/null 2>&1 || need_update=1
    done
    local apt=(env DEBIAN_FRONTEND=noninteractive apt-get -y -q)
    if [ -n "$need_update" ]; then
        say "apt-get update (the package lists lack ${missing[*]})"
        _foamsmc_of_logged apt-update.log _foamsmc_of_sudo "${apt[@]}" update
    fi
    say "installing Debian packages: ${missing[*]}"
    if ! _foamsmc_of_logged apt-install.log \
            _foamsmc_of_sudo "${apt[@]}" install --no-install-recommends "${missing[@]}"; then
        [ -z "$need_update" ] || return 1
        say "retrying after apt-get update (stale package lists?)"
        _foamsmc_of_logged apt-update.log _foamsmc_of_sudo "${apt[@]}" update
        _foamsmc_of_logged apt-install.log \
            _foamsmc_of_sudo "${apt[@]}" install --no-install-recommends "${missing[@]}"
    fi
}

# Print "URI<TAB>Signed-By" of the system's Debian mirror for suite $1 (first
# 'deb' entry serving that suite), read from the deb822 *.sources files and the
# one-line sources.list / *.list files (of $FOAMSMC_APT_ETC, default /etc/apt).
_foamsmc_of_mirror() {
    local suite="$1" f etc="${FOAMSMC_APT_ETC:-/etc/apt}"
    for f in "$etc"/sources.list.d/*.sources; do
        [ -f "$f" ] || continue
        awk -v suite="$suite" '
            function flush() {
                if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " suite " ") && enabled != "no" && uris != "") {
                    split(uris, u, " "); printf "%s\t%s\n", u[1], signed; found = 1; exit
                }
                types = uris = suites = signed = enabled = ""
            }
            /^[ \t]*$/ { flush(); next }
            /^[ \t]*#/ { next }
            /^[ \t]/ { next }   # continuation line (e.g. an inline key)
            { key = tolower($1); sub(/:$/, "", key); $1 = ""; sub(/^ +/, "")
              if (key == "types") types = $0; else if (key == "uris") uris = $0
              else if (key == "suites") suites = $0; else if (key == "signed-by") signed = $0
              else if (key == "enabled") enabled = tolower($0) }
            END { if (!found) flush() }' "$f"
    done
    for f in "$etc"/sources.list "$etc"/sources.list.d/*.list; do
        [ -f "$f" ] || continue
        awk -v suite="$suite" '
            $1 == "deb" {
                signed = ""; i = 2
                if ($2 ~ /^\[/) {
                    for (; i <= NF; i++) {
                        if ($i ~ /^\[?signed-by=/) { s = $i; sub(/^\[?signed-by=/, "", s); sub(/\]$/, "", s); signed = s }
                        if ($i ~ /\]$/) { i++; break }
                    }
                }
                if ($(i + 1) == suite) { printf "%s\t%s\n", $i, signed; exit }
            }' "$f"
    done
}

# Step 2: Debian's source package of the installed openfoam, unpacked.
_foamsmc_of_source() {
    local pkg ver tree
    pkg="$(dpkg-query -W -f='${source:Package}' openfoam)"
    ver="$(dpkg-query -W -f='${source:Version}' openfoam)"
    ver="${ver#*:}"                       # no epoch in file names
    tree="$FOAMSMC_OF_ROOT/$pkg-$ver"
    FOAMSMC_OF_SRC="$tree"
    [ -f "$tree/.foamsmc-unpacked" ] && return 0

    local dl="$FOAMSMC_OF_ROOT/dl" dsc="$FOAMSMC_OF_ROOT/dl/${pkg}_$ver.dsc"
    if [ ! -f "$dl/.foamsmc-downloaded-$ver" ]; then
        local apt="$FOAMSMC_OF_ROOT/apt" codename mirror uri signed
        codename="$(. /etc/os-release && echo "${VERSION_CODENAME:-}")"
        mirror="$(_foamsmc_of_mirror "$codename")"
        mirror="${mirror%%$'\n'*}"
        uri="${FOAMSMC_DEBSRC_URI:-${mirror%%$'\t'*}}"
        if [ -z "$uri" ]; then
            echo "error: no Debian mirror for '$codename' in /etc/apt/sources.list or" \
                 "/etc/apt/sources.list.d/ to fetch the openfoam source package from;" \
                 "set FOAMSMC_DEBSRC_URI to a Debian mirror's URI" >&2
            return 1
        fi
        signed="${mirror#*$'\t'}"
        [ -n "$signed" ] && [ "$signed" != "$mirror" ] || signed=/usr/share/keyrings/debian-archive-keyring.gpg
        mkdir -p "$apt/sources.list.d" "$apt/lists/partial" "$apt/cache/archives/partial" "$dl"
        {
            echo "Types: deb-src"
            echo "URIs: $uri"
            echo "Suites: $codename"
            echo "Components: main"
            [ ! -f "$signed" ] || echo "Signed-By: $signed"
        } > "$apt/sources.list.d/debian-src.sources"
        # Private source list, lists and cache: the system's apt state is untouched.
        local opts=(
            -o Dir::Etc::SourceList=/dev/null
            -o Dir::Etc::SourceParts="$apt/sources.list.d"
            -o Dir::State::Lists="$apt/lists"
            -o Dir::Cache="$apt/cache"
        )
        # As root apt drops to the _apt user, who cannot write into build/.
        [ "$(id -u)" -ne 0 ] || opts+=(-o APT::Sandbox::User=root)
        say "downloading Debian source package $pkg=$ver (deb-src $uri $codename main, private lists in build/openfoam-src/apt)"
        _foamsmc_of_logged apt-src-update.log apt-get -q "${opts[@]}" update
        _foamsmc_of_logged apt-src-download.log \
            _foamsmc_of_in "$dl" apt-get -q "${opts[@]}" source --download-only "$pkg=$ver"
        touch "$dl/.foamsmc-downloaded-$ver"
    fi
    say "unpacking the source into ${tree#"$FOAMSMC_ROOT"/}"
    rm -rf "$tree" "$tree.part"
    _foamsmc_of_logged dpkg-source.log dpkg-source --no-copy -x "$dsc" "$tree.part"
    mv "$tree.part" "$tree"
    touch "$tree/.foamsmc-unpacked"
}

# Step 5 (done before 3 and 4, which need it): the environment.
#
# One environment serves both building and running, on purpose:
# - wmake needs WM_PROJECT_DIR to be a source tree: its makefiles set
#   LIB_SRC = $(WM_PROJECT_DIR)/src (the lnInclude headers) and look for their
#   tools in $(WM_PROJECT_DIR)/platforms/tools, so it cannot be /usr/share/openfoam.
# - at run time OpenFOAM only uses WM_PROJECT_DIR to find etc/ (controlDict,
#   caseDicts, ...). The source tree's etc/ is the same release's etc/; it differs
#   from /usr/share/openfoam/etc only in the ThirdParty version strings Debian's
#   foamConfigurePaths rewrote in etc/config.{sh,csh}, which no solver reads.
#   etc/openfoam-check.sh shows the stock /usr/bin/interFoam gives the same
#   result either way (byte-identical fields). With the source tree as project
#   dir, run-time compiled code (codeStream, coded BCs: dynamicCode runs wmake
#   with $WM_PROJECT_DIR/etc/codeTemplates) has what it needs (not tested yet).
# A run-only shell without the source tree would need WM_PROJECT_DIR=/usr/share/openfoam
# (that is what Debian's autopkgtests set); setup_openfoam always has the tree.
# The libraries are in /usr/lib, on the default linker and loader paths, so
# FOAM_LIBBIN=/usr/lib and nothing is added to LD_LIBRARY_PATH for them;
# /usr/lib/libPstream.so is already the Open MPI one.
_foamsmc_of_env() {
    local src="$1"
    export WM_PROJECT=OpenFOAM
    export WM_PROJECT_VERSION=v1912
    export WM_PROJECT_DIR="$src"
    export WM_PROJECT_USER_DIR="$FOAMSMC_ROOT/build"
    export WM_DIR="$src/wmake"
    export WM_ARCH=linux64
    export WM_ARCH_OPTION=64
    export WM_OSTYPE=POSIX
    export WM_COMPILER_TYPE=system
    export WM_COMPILER=Gcc
    export WM_COMPILER_LIB_ARCH=64
    export WM_COMPILE_OPTION=Opt
    export WM_PRECISION_OPTION=DP
    export WM_LABEL_SIZE=32
    export WM_LABEL_OPTION=Int32
    export WM_MPLIB=SYSTEMOPENMPI
    export WM_OPTIONS="$WM_ARCH$WM_COMPILER$WM_PRECISION_OPTION$WM_LABEL_OPTION$WM_COMPILE_OPTION"
    # The machines have 2 shared cores: never more than 2 compile jobs.
    local n; n="$(nproc)"; [ "$n" -le 2 ] || n=2
    if [ -z "${WM_NCOMPPROCS:-}" ] || [ "$WM_NCOMPPROCS" -gt 2 ]; then
        export WM_NCOMPPROCS="$n"
    fi
    # Debian's wmake rules add `dpkg-buildflags --get CXXFLAGS`, which has -g:
    # debug info made the interFoam build slower (170 s vs 108 s here, shared
    # cores) and its binary 10x bigger (16 MB vs 1.6 MB). -g0 (placed after it
    # on the command line) turns it off unless
    # the caller set FOAM_EXTRA_CXXFLAGS, e.g. to "" to keep -g for gdb.
    export FOAM_EXTRA_CXXFLAGS="${FOAM_EXTRA_CXXFLAGS--g0}"
    export FOAM_SRC="$src/src"
    export FOAM_ETC="$src/etc"
    export FOAM_APP="$src/applications"
    export FOAM_SOLVERS="$src/applications/solvers"
    export FOAM_UTILITIES="$src/applications/utilities"
    export FOAM_TUTORIALS="$src/tutorials"
    export FOAM_APPBIN=/usr/bin
    export FOAM_LIBBIN=/usr/lib
    export FOAM_MPI=openmpi-system
    export MPI_ARCH_PATH=/usr/lib/x86_64-linux-gnu/openmpi
    export FOAM_USER_APPBIN="$FOAMSMC_ROOT/build/bin"
    export FOAM_USER_LIBBIN="$FOAMSMC_ROOT/build/lib"
    mkdir -p "$FOAM_USER_APPBIN" "$FOAM_USER_LIBBIN"
    # Own binaries first, then wmake; $src/bin (scripts: foamCleanTutorials,
    # RunFunctions users, ...) last so it never shadows /usr/bin.
    # Each on its own: a shell that sourced etc/bashrc has the first already.
    case ":$PATH:" in *":$WM_DIR:"*) ;; *) PATH="$WM_DIR:$PATH" ;; esac
    case ":$PATH:" in *":$FOAM_USER_APPBIN:"*) ;; *) PATH="$FOAM_USER_APPBIN:$PATH" ;; esac
    case ":$PATH:" in *":$src/bin:"*) ;; *) PATH="$PATH:$src/bin" ;; esac
    export PATH
    case ":${LD_LIBRARY_PATH:-}:" in
        *":$FOAM_USER_LIBBIN:"*) ;;
        *) export LD_LIBRARY_PATH="$FOAM_USER_LIBBIN${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" ;;
    esac
    # Open MPI refuses to start as root without these (the machines run as root).
    export OMPI_ALLOW_RUN_AS_ROOT=1
    export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
}

# Step 3: wmake's own tools.
_foamsmc_of_wmake_tools() {
    local bin="$WM_PROJECT_DIR/platforms/tools/$WM_ARCH$WM_COMPILER"
    [ -x "$bin/wmkdepend" ] && [ -x "$bin/lemon" ] && return 0
    say "building wmake's tools (lemon, wmkdepend) into ${bin#"$FOAMSMC_ROOT"/}"
    _foamsmc_of_logged wmake-tools.log "$WM_DIR/src/Allmake"
}

_foamsmc_of_lninclude_each() {
    local d
    for d in "$@"; do
        case "$d" in /*) ;; *) d="$WM_PROJECT_DIR/$d" ;; esac
        [ -d "$d" ] || { echo "error: no folder $d" >&2; return 1; }
        # -u: also completes a folder whose lnInclude an interrupted run left half done.
        "$WM_DIR/wmakeLnInclude" -u "$d" || return 1
    done
}

# Step 4 and public helper: make the lnInclude folders of DIR... (relative to
# WM_PROJECT_DIR or absolute); each done folder is recorded in a stamp file.
openfoam_lninclude() {
    local stamp="$WM_PROJECT_DIR/.foamsmc-lninclude" d todo=()
    touch "$stamp"
    for d in "$@"; do
        grep -qxF "$d" "$stamp" || todo+=("$d")
    done
    [ ${#todo[@]} -eq 0 ] && return 0
    if [ ${#todo[@]} -eq 1 ]; then
        say "wmakeLnInclude of ${todo[0]}"
    else
        say "wmakeLnInclude of ${#todo[@]} source folders (${todo[0]##*/}, ..., ${todo[${#todo[@]}-1]##*/})"
    fi
    _foamsmc_of_logged lninclude.log _foamsmc_of_lninclude_each "${todo[@]}"
    printf '%s\n' "${todo[@]}" >> "$stamp"
}

setup_openfoam() {
    # && ... || return: callers test this function (if ! ...), where set -e does not act
    _foamsmc_of_packages && _foamsmc_of_source && _foamsmc_of_env "$FOAMSMC_OF_SRC" \
        && _foamsmc_of_wmake_tools && openfoam_lninclude "${FOAMSMC_OF_LNINCLUDE[@]}" || return 1
    say "OpenFOAM $WM_PROJECT_VERSION ready: WM_PROJECT_DIR=${WM_PROJECT_DIR#"$FOAMSMC_ROOT"/}, solvers -> build/bin, libraries -> build/lib"
}

# smcFoam and libsmc (solver/Allwmake) into build/bin and build/lib; wmake rebuilds only what
# changed (0.4 s when nothing did, about 2 min from clean). Needs setup_openfoam first.
setup_solver() {
    if [ -x "$FOAM_USER_APPBIN/smcFoam" ] && [ -f "$FOAM_USER_LIBBIN/libsmc.so" ]; then
        say "smcFoam: checking the build (solver/Allwmake)"
    else
        say "building smcFoam and libsmc (solver/Allwmake, about 2 minutes)"
    fi
    # || return: callers test this function (if ! ...), where set -e does not act
    _foamsmc_of_logged smcFoam-build.log "$FOAMSMC_ROOT/solver/Allwmake" -s || return 1
    say "smcFoam ready: ${FOAM_USER_APPBIN#"$FOAMSMC_ROOT"/}/smcFoam"
}
