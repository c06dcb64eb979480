#!/usr/bin/env bash
# Writes $1: a valid-JSON .gltf whose extras nest 100,000 arrays deep.
set -euo pipefail
{ printf '{"asset": {"version": "2.0"}, "extras": '; head -c 100000 /dev/zero | tr '\0' '['
  head -c 100000 /dev/zero | tr '\0' ']'; printf '}\n'; } > "$1"
