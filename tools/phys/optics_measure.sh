#!/bin/sh
# The measurements of docs/physics.md, "Model changes measured": the optics test slab
# (tests/data/model/optics_checker*.json) on the plane at 0, 45, 70 and 80 degrees, nacre with
# ior off, ior on and ior + fresnel against the physical reference, which has the interface
# (the ior file's scene). Prints one row per view and variant: RMS, PSNR (against the reference
# at SIZE), the best gain and the RMS left after it (phys_diff), GPU frame ms (the median of 3
# renders at TIME_SIZE).
# Usage: tools/phys/optics_measure.sh [BUILD_DIR [OUT_DIR]]
set -eu
B=${1:-build}
O=${2:-/tmp/nacre-optics}
M=tests/data/model
SIZE=${SIZE:-128x128}
TIME_SIZE=${TIME_SIZE:-512x512}
# The interface traps light (total internal reflection), so paths are long: a noise floor of
# about 0.003 RMS is far below the errors measured.
PHYS="--tolerance ${TOLERANCE:-0.003} --max-samples ${MAX_SAMPLES:-512}"
mkdir -p "$O"
printf 'view  variant   rms      psnr   gain    rms_gain frame_ms\n'
for deg in 0 45 70 80; do
    "$B/nacre" phys "$M/optics_checker_ior.json" --mesh plane --size "$SIZE" --view "0,$deg" \
        $PHYS -o "$O/phys_$deg.exr" >"$O/phys_$deg.log" 2>&1
    for v in off ior fresnel; do
        f=$M/optics_checker.json
        [ "$v" = off ] || f=$M/optics_checker_$v.json
        "$B/nacre" render "$f" --mesh plane --size "$SIZE" --view "0,$deg" -o "$O/nacre_${deg}_$v.exr" >/dev/null
        ms=""
        for i in 1 2 3; do
            t=$("$B/nacre" render "$f" --mesh plane --size "$TIME_SIZE" --view "0,$deg" -o "$O/time.png" |
                sed -n 's/.*GPU frame \([0-9.]*\) ms.*/\1/p')
            ms="$ms $t"
        done
        med=$(printf '%s\n' $ms | sort -n | sed -n 2p)
        d=$("$B/tools/phys_diff" "$O/nacre_${deg}_$v.exr" "$O/phys_$deg.exr")
        printf '%-5s %-8s %s  %s\n' "$deg" "$v" "$(echo "$d" | awk '{print $2, $4, $6, $8}')" "$med"
    done
done
