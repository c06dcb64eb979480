#!/usr/bin/env bash
# Runs one bad-input case of the corpus and checks how vkmorph rejects it.
#
#   run_case.sh VKMORPH_BINARY NAME "ARGS" "SUBSTRING" OUTDIR [ulimit|asan]
#
# ARGS is one line of cases.txt's second field. {corpus} becomes this script's folder, {out}
# becomes OUTDIR/NAME.out (the stem every output of the case must start with), and
# {gen:REL} runs the script {corpus}/REL to write a file (too big to commit) into
# OUTDIR/NAME.gen/ and becomes that file's path (REL without its ".sh").
#
# The case passes when vkmorph, run under `timeout 20`, a 4 GiB memory limit and no stdin: exits with status exactly 2; writes exactly one line to stderr, which starts with
# "vkmorph: error: ", contains SUBSTRING (a fixed string) and is at most 1024 bytes; and leaves
# no file matching {out}* and no *.tmp-* file in OUTDIR.
#
# The memory limit is `ulimit -v` (address space), or with "asan" for an AddressSanitizer build,
# whose shadow memory alone needs terabytes of address space, ASan's hard_rss_limit_mb (resident
# memory) and max_allocation_size_mb (any one allocation): either way an attempt to allocate
# what a hostile size asks for fails the case instead of passing as an error exit.
set -u

if [ "$#" -ne 5 ] && [ "$#" -ne 6 ]; then
    echo "usage: run_case.sh VKMORPH_BINARY NAME ARGS SUBSTRING OUTDIR [ulimit|asan]" >&2
    exit 1
fi
binary=$1
name=$2
args=$3
substring=$4
outdir=$5
memory=${6:-ulimit}
memory_mib=4096
case $memory in
ulimit | asan) ;;
*)
    echo "run_case.sh: memory limit mode must be ulimit or asan, not '$memory'" >&2
    exit 1
    ;;
esac
corpus=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out="$outdir/$name.out"
max_line_bytes=1024

fail() {
    echo "FAIL corpus.$name: $*"
    echo "  command: $binary ${expanded:-$args}"
    if [ -n "${errfile:-}" ] && [ -f "$errfile" ]; then
        echo "  stderr ($(wc -l <"$errfile") lines, $(wc -c <"$errfile") bytes):"
        head -c 2000 "$errfile" | sed 's/^/    | /'
        echo
    fi
    exit 1
}

mkdir -p "$outdir" || fail "cannot create $outdir"
rm -rf "$out"* "$outdir/$name.gen"

# Expand placeholders. {gen:REL} first: it runs a generator.
expanded=$args
while [[ $expanded =~ \{gen:([^}]*)\} ]]; do
    rel=${BASH_REMATCH[1]}
    mkdir -p "$outdir/$name.gen" || fail "cannot create $outdir/$name.gen"
    generated="$outdir/$name.gen/$(basename "${rel%.sh}")"
    bash "$corpus/$rel" "$generated" || fail "generator $rel failed"
    expanded=${expanded//"{gen:$rel}"/$generated}
done
expanded=${expanded//\{corpus\}/$corpus}
expanded=${expanded//\{out\}/$out}
# The arguments are words separated by spaces; no case needs quoting.
read -r -a argv <<<"$expanded"

errfile="$outdir/$name.stderr"
stdoutfile="$outdir/$name.stdout"
rm -f "$errfile" "$stdoutfile"
(
    if [ "$memory" = asan ]; then
        # Appended, so these win over the same keys in the caller's ASAN_OPTIONS.
        export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}hard_rss_limit_mb=$memory_mib"
        ASAN_OPTIONS+=":max_allocation_size_mb=$memory_mib:allocator_may_return_null=0"
    else
        ulimit -v $((memory_mib * 1024))
    fi
    exec timeout 20 "$binary" "${argv[@]}" </dev/null >"$stdoutfile" 2>"$errfile"
)
status=$?

if [ "$status" -eq 124 ]; then
    fail "timed out after 20 s (hang?)"
fi
if [ "$status" -ne 2 ]; then
    fail "exit status $status, expected 2"
fi
lines=$(wc -l <"$errfile")
bytes=$(wc -c <"$errfile")
if [ "$bytes" -eq 0 ]; then
    fail "stderr is empty, expected one 'vkmorph: error: ' line"
fi
if [ "$lines" -ne 1 ] || [ "$(tail -c 1 "$errfile" | od -An -c | tr -d ' ')" != '\n' ]; then
    fail "stderr has $lines newline(s), expected exactly one line ending in a newline"
fi
line=$(cat "$errfile")
case $line in
"vkmorph: error: "*) ;;
*) fail "stderr does not start with 'vkmorph: error: '" ;;
esac
if [ "$bytes" -gt "$max_line_bytes" ]; then
    fail "the error line is $bytes bytes, over $max_line_bytes"
fi
if ! grep -qF -- "$substring" "$errfile"; then
    fail "the error line does not contain '$substring'"
fi
leftovers=$(find "$outdir" -maxdepth 1 \( -path "$out*" -o -name '*.tmp-*' \) -print)
if [ -n "$leftovers" ]; then
    fail "output left behind: $(echo "$leftovers" | tr '\n' ' ')"
fi
rm -rf "$outdir/$name.gen" "$stdoutfile" "$errfile"
echo "ok corpus.$name"
exit 0
