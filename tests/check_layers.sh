#!/usr/bin/env bash
# check_layers.sh ROOT: every #include "..." in the folders of ROOT/engine/layers.txt against
# their order there. An include is resolved as the compiler would find it: next to the file,
# then in each listed folder, engine/include, tools/ and ROOT. One found in the file's own
# folder, a folder listed before it or engine/include is fine; one found only in folders listed
# after it is an upward include: "file:line: includes X from FOLDER, above FOLDER". Headers
# found nowhere (system, generated) are not judged. Exit 1 when any include goes up.
set -u
ROOT=${1:?usage: check_layers.sh ROOT}
cd "$ROOT" || exit 2
mapfile -t layers < <(grep -v '^[[:space:]]*\(#\|$\)' engine/layers.txt)
rank() { # r: the layer index of a path (-1: not in a listed folder, -2: the public API)
    local p=$1 k
    r=-1
    [[ $p == engine/include/* ]] && { r=-2; return; }
    for k in "${!layers[@]}"; do [[ $p == "${layers[$k]}"/* ]] && { r=$k; return; }; done
}
norm() { realpath -m --relative-to=. "$1"; }
bad=0 checked=0
for i in "${!layers[@]}"; do
    dir=${layers[$i]}
    [ -d "$dir" ] || { echo "check_layers: $dir (engine/layers.txt) is not a folder" >&2; bad=1; continue; }
    while IFS= read -r f; do
        while IFS=: read -r line inc; do
            checked=$((checked + 1))
            fdir=${f%/*}
            if [ -f "$fdir/$inc" ]; then
                [[ $inc == */* ]] || continue # next to the file: its own folder
                cands=("$(norm "$fdir/$inc")")
            else
                cands=()
                for root in "${layers[@]}" engine/include tools .; do
                    [ -f "$root/$inc" ] && cands+=("$(norm "$root/$inc")")
                done
            fi
            [ ${#cands[@]} -eq 0 ] && continue
            ok=0 up=""
            for c in "${cands[@]}"; do
                rank "$c"
                if [ "$r" -eq -2 ] || { [ "$r" -ge 0 ] && [ "$r" -le "$i" ]; }; then ok=1
                elif [ "$r" -gt "$i" ]; then up=$c
                elif [ "$r" -eq -1 ]; then ok=1 # outside the listed folders (a test's helper): not judged
                fi
            done
            if [ $ok -eq 0 ] && [ -n "$up" ]; then
                echo "$f:$line: includes \"$inc\" from $(dirname "$up"), above $dir (engine/layers.txt)"
                bad=1
            fi
        done < <(grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$f" | sed 's/^\([0-9]*\):[^"]*"\([^"]*\)".*/\1:\2/')
    done < <(find "$dir" -maxdepth 1 -type f \( -name '*.c' -o -name '*.h' -o -name '*.cpp' -o -name '*.glsl' -o -name '*.def' \) | sort)
done
echo "check_layers: $checked includes in ${#layers[@]} folders, $([ $bad -eq 0 ] && echo none goes up || echo some go up)"
exit $bad
