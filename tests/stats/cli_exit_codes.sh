#!/usr/bin/env bash
# snowfx stats / compare exit codes: 0 pass, 1 statistical failure, 2 usage,
# 3 unreadable input, 4 heat map not written.  usage: cli_exit_codes.sh SNOWFX SCENE TMPDIR
set -u
snowfx="$1"; scene="$2"; tmp="$3/cli"
mkdir -p "$tmp"
fail=0
expect() {  # expect CODE command...
    local want="$1"; shift
    "$@" >"$tmp/out.txt" 2>&1
    local got=$?
    if [[ $got -ne $want ]]; then
        echo "FAIL: exit $got, expected $want: $*" >&2
        sed 's/^/    /' "$tmp/out.txt" >&2
        fail=1
    fi
}
"$snowfx" render "$scene" --spp 16 --seed 1 --progress none -o "$tmp/a.exr" >/dev/null 2>&1 || { echo "render failed" >&2; exit 1; }
"$snowfx" render "$scene" --spp 16 --seed 2 --progress none -o "$tmp/b.exr" >/dev/null 2>&1 || { echo "render failed" >&2; exit 1; }
"$snowfx" render "$scene" --spp 16 --seed 2 -D 'materials/grey/color=[0.6,0.6,0.6]' --progress none -o "$tmp/c.exr" >/dev/null 2>&1 ||
    { echo "render failed" >&2; exit 1; }

expect 0 "$snowfx" stats "$tmp/a.exr" --json
expect 0 "$snowfx" stats "$tmp/a.exr" --region 12,12,20,20 --expect "mean(R)=0.5±4se"
expect 1 "$snowfx" stats "$tmp/a.exr" --region 12,12,20,20 --expect "mean(R)=0.6±4se"
expect 2 "$snowfx" stats "$tmp/a.exr" --region 1,2,3
expect 2 "$snowfx" stats "$tmp/a.exr" --bogus
expect 2 "$snowfx" stats
expect 3 "$snowfx" stats "$tmp/missing.exr"
expect 3 "$snowfx" stats "$tmp/a.exr" --mask no_such_aov
expect 3 "$snowfx" stats "$tmp/a.exr" --region 0,0,33,10
expect 0 "$snowfx" compare "$tmp/a.exr" "$tmp/b.exr"
expect 1 "$snowfx" compare "$tmp/c.exr" "$tmp/b.exr" --heatmap "$tmp/heat.png"
[[ -s "$tmp/heat.png" ]] || { echo "FAIL: no heat map written" >&2; fail=1; }
expect 2 "$snowfx" compare "$tmp/a.exr"
expect 2 "$snowfx" compare "$tmp/a.exr" "$tmp/b.exr" --alpha 2
expect 3 "$snowfx" compare "$tmp/a.exr" "$tmp/missing.exr"
expect 4 "$snowfx" compare "$tmp/c.exr" "$tmp/b.exr" --heatmap /nonexistent/dir/heat.png
# The failing comparison prints its numbers.
"$snowfx" compare "$tmp/c.exr" "$tmp/b.exr" >"$tmp/out.txt" 2>&1
grep -q "FAIL" "$tmp/out.txt" && grep -q "z " "$tmp/out.txt" || { echo "FAIL: no numbers printed" >&2; fail=1; }
[[ $fail -eq 0 ]] && echo "stats/compare exit codes: ok"
exit $fail
