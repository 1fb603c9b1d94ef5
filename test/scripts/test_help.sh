#!/usr/bin/env bash
# Every program in build/bin follows one command-line convention (apps/common/cli_args.h):
#   --help    usage on stdout, one line per option, exit 0, nothing on stderr;
#   -h        the same;
#   an unknown option: a message naming it and the usage on stderr, nothing on stdout, exit 2.
# Programs are found by listing build/bin, so a new one is checked without editing this file.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD="${BUILD:-build}"
BIN="$ROOT/$BUILD/bin"
if ! ls "$BIN"/* > /dev/null 2>&1; then
    echo "SKIP help: no programs in $BUILD/bin (make BUILD=$BUILD)"; exit 0
fi
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
BOGUS="--no-such-option-xyz"

for exe in "$BIN"/*; do
    [[ -f "$exe" && -x "$exe" ]] || continue
    name="$(basename "$exe")"
    # --help: exit 0, a usage line naming the program, at least one option line ("  --x ..."), quiet stderr.
    timeout 20 "$exe" --help > "$TMP/out" 2> "$TMP/err" < /dev/null; rc=$?
    if [[ $rc == 0 ]] && grep -q "^usage: .*$name" "$TMP/out" && grep -q '^ \{1,\}-' "$TMP/out" && [[ ! -s "$TMP/err" ]]; then
        echo "PASS ${name}_help"
    else
        echo "FAIL ${name}_help"
        echo "    rc=$rc; stdout:"; sed 's/^/    /' "$TMP/out" | head -5; echo "    stderr:"; sed 's/^/    /' "$TMP/err" | head -5
    fi
    # Every option line has a description after the option (no bare "  --flag" lines).
    bare=$(grep -E '^ +-[-a-zA-Z0-9]+( [A-Z_:.|,/a-z0-9]+)?$' "$TMP/out" || true)
    if [[ -z "$bare" ]]; then
        echo "PASS ${name}_help_describes_every_option"
    else
        echo "FAIL ${name}_help_describes_every_option"; echo "$bare" | sed 's/^/    /'
    fi
    timeout 20 "$exe" -h > "$TMP/out_h" 2> /dev/null < /dev/null; rc=$?
    if [[ $rc == 0 ]] && cmp -s "$TMP/out" "$TMP/out_h"; then echo "PASS ${name}_short_help"; else echo "FAIL ${name}_short_help"; echo "    rc=$rc"; fi
    # An unknown option: exit 2, the option named on the first stderr line, then the usage; stdout empty.
    timeout 20 "$exe" "$BOGUS" > "$TMP/out" 2> "$TMP/err" < /dev/null; rc=$?
    if [[ $rc == 2 ]] && head -1 "$TMP/err" | grep -q -- "^$name: .*$BOGUS" && grep -q "^usage: " "$TMP/err" && [[ ! -s "$TMP/out" ]]; then
        echo "PASS ${name}_unknown_option"
    else
        echo "FAIL ${name}_unknown_option"
        echo "    rc=$rc; stderr:"; sed 's/^/    /' "$TMP/err" | head -5
    fi
done

# make help: one line per target declared .PHONY in the Makefile and the fragments, each with a description.
make --no-print-directory -s help > "$TMP/make_help" 2> "$TMP/make_help.err"; rc=$?
phony=$(grep -h '^\.PHONY:' Makefile $(find . -name module.mk -not -path "./$BUILD/*") | sed 's/^\.PHONY://' | tr ' ' '\n' | sort -u | grep .)
missing=""
for t in $phony; do grep -qE "^  make $t +[^ ].+" "$TMP/make_help" || missing="$missing $t"; done
if [[ $rc == 0 && -z "$missing" && $(wc -l < "$TMP/make_help") -ge 10 ]]; then
    echo "PASS make_help_lists_every_target"
else
    echo "FAIL make_help_lists_every_target"; echo "    rc=$rc; missing:$missing"; sed 's/^/    /' "$TMP/make_help.err" | head -5
fi
