#!/usr/bin/env bash
# Writes $1: a GLB whose JSON chunk nests 100,000 arrays deep in extras (no BIN chunk).
set -euo pipefail
levels=100000
head='{"asset": {"version": "2.0"}, "extras": '
json_length=$(( ${#head} + 2 * levels + 1 ))
padding=$(( (4 - json_length % 4) % 4 ))
json_length=$(( json_length + padding ))
u32() { printf '\\x%02x\\x%02x\\x%02x\\x%02x' $(( $1 & 255 )) $(( ($1 >> 8) & 255 )) \
    $(( ($1 >> 16) & 255 )) $(( ($1 >> 24) & 255 )); }
{ printf 'glTF'; printf "$(u32 2)"; printf "$(u32 $(( 20 + json_length )))"
  printf "$(u32 $json_length)"; printf 'JSON'; printf '%s' "$head"
  head -c $levels /dev/zero | tr '\0' '['; head -c $levels /dev/zero | tr '\0' ']'
  printf '}'; head -c $padding /dev/zero | tr '\0' ' '; } > "$1"
