#!/usr/bin/env bash
# Writes $1: an OBJ whose second line is just over the loader's 1 MiB line limit.
set -euo pipefail
{ printf 'v 0 0 0\nv 1 '; head -c 1100000 /dev/zero | tr '\0' '0'; printf ' 0\nv 0 1 0\nf 1 2 3\n'; } > "$1"
