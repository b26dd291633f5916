#!/usr/bin/env bash
# Install a C++ compiler and Python's headers (Debian packages g++ and python3-dev) for the compiled plant step.
# Idempotent: does nothing when both are present. Usage: install-compiler.sh [PYTHON] (default python3).
# Without root (and without sudo) it says what is missing and goes on: pinsmc then installs without the compiled
# step and runs on the Python path (the same numbers, slower).
set -euo pipefail

PYTHON="${1:-python3}"
HEADER="$("$PYTHON" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')/Python.h"
PACKAGES=()
command -v g++ >/dev/null 2>&1 || PACKAGES+=(g++)
[ -f "$HEADER" ] || PACKAGES+=(python3-dev)
if [ "${#PACKAGES[@]}" -eq 0 ]; then
    echo "install-compiler: $(g++ --version | head -n 1) and $HEADER are present"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        SUDO="sudo"
    else
        echo "install-compiler: missing ${PACKAGES[*]} and this is not root (no sudo either); pinsmc installs" \
             "without the compiled plant step (run as root: apt-get install -y ${PACKAGES[*]})" >&2
        exit 0
    fi
fi

export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${PACKAGES[@]}"
g++ --version | head -n 1
