#!/bin/bash
# Error against layer count for two media (docs/physics.md 7.4): epidermis over dermis under the
# knife edge of tools/model/knife.sh, stood for by n gaps, each n fitted to the same physical scene,
# with its error on the fitted and the held-out view and its cost.
#   tools/model/skin_layers.sh [BUILD_DIR] [OUT_DIR]
#
# The media, per mm for r, g and b (taken at 650, 550 and 450 nm):
# - dermis, 1 mm: Jensen et al. 2001 ("A practical model for subsurface light transport"), skin1:
#   reduced scattering 0.74/0.88/1.01, absorption 0.032/0.17/0.48 (scattering taken as isotropic
#   at the reduced coefficient, g = 0: the similarity relation);
# - epidermis, 0.1 mm: the same scattering; absorption from Jacques' skin optics summary
#   (omlc.org/news/jan98/skinoptics.html and omlc.org/spectra/melanin/mua.html):
#   f_mel mua_mel + (1 - f_mel) mua_base with mua_mel = 1.70e12 nm^-3.48 and
#   mua_base = 0.244 + 85.3 exp(-(nm - 154) / 66.2), per cm, and a melanosome fraction f_mel of 3%
#   (our choice: a light skin);
# - thicknesses: epidermis about 100 um and dermis about 1 mm (Optics Express 19(15) 14549, 2011,
#   "Modeling optical properties of human skin using Mie theory ...", section 1).
# Under them the white floor of knife.sh at 1.1 mm stands for the subcutis.
#
# The model: one gap (n = 1) through all 1.1 mm; else the epidermis as the first gap (its absorption
# fitted as layer 0's tint, "tint.outer") and the dermis cut into n - 1 gaps whose layers between
# scatter themselves (opacity and colour fitted, all alike), with blur_per_depth per channel,
# view_falloff and an absorption spread over the depth, under "blur_law": "depth".
# Blender needed; the references are cached.
set -euo pipefail
: "${NACRE_MODEL_LIGHTMAP:=256}"
epidermis_absorb=$(awk -v f=0.03 'function mua(nm) {
        return (f * 1.70e12 * nm ^ -3.48 + (1 - f) * (0.244 + 85.3 * exp(-(nm - 154) / 66.2))) / 10 }
    BEGIN { printf "%.4g/%.4g/%.4g", mua(650), mua(550), mua(450) }')
scatter=0.74/0.88/1.01
NACRE_MODEL_MEDIUM="$scatter,$epidermis_absorb,0@0.1;$scatter,0.032/0.17/0.48,0"
export NACRE_MODEL_MEDIUM
. "$(dirname "$0")/knife.sh" "${1:-build}" "${2:-build/model/skin_layers}"
echo "media: $medium"

# n gaps: the epidermis' 0.1 mm and the dermis' 1 mm in n - 1 slices (all 1.1 mm in one when n = 1).
write_skin() { # n file
    local n=$1 f=$2 d a
    d=$(awk -v n="$n" 'BEGIN { printf "%.9g", (n > 1 ? 1.0 / (n - 1) : 1.1) }')
    {
        printf '{ "nacre": 1, "name": "skin%s", "units": "mm", "ambient": 0, "lightmap_size": %s,\n' "$n" "$lm"
        printf '  "blur_law": "depth", "blur_per_depth": 1, "view_falloff": 0,\n  "layers": [\n'
        printf '    { "name": "edge", "base": [0, 0, 0], "opacity": "%s/tests/data/model/knife_edge.png" },\n' "$src"
        if [ "$n" -gt 1 ]; then
            # The slices start as a medium's would: the thinner, the more transparent (about the
            # share 1 - exp(-s d) of the light a slice of d mm meets at s = 0.45 per mm, half
            # the dermis' reduced scattering, sent back), grey.
            a=$(awk -v d="$d" 'BEGIN { printf "%.6g", 1 - exp(-0.45 * d) }')
            printf '    { "name": "dermis", "base": [0.5, 0.5, 0.5], "opacity": %s, "depth": 0.1 },\n' "$a"
            for ((k = 2; k < n; ++k)); do
                printf '    { "base": [0.5, 0.5, 0.5], "opacity": %s, "depth": %s },\n' "$a" "$d"
            done
        fi
        printf '    { "name": "floor", "base": [1, 1, 1], "depth": %s } ] }\n' "$d"
    } >"$f"
}

write_skin 1 "$out/skin1.json"
after() { grep "$1" "$out/fit.txt" | sed 's/.*RMS error [0-9.]* -> //; s/ (.*//'; } # the fitted error
before() { grep "$1" "$out/fit1.txt" | sed 's/.*RMS error //; s/ -> .*//'; } # the error of the start
printf '\n%-6s %-10s %-10s %-10s %-10s %-10s %s\n' gaps start fitted "held out" "frame ms" "light ms" "fitted values" |
    tee "$out/table.txt"
for n in 1 2 4 8 16 32 63; do # 63 gaps: 64 layers, the most a material has
    f="$out/skin$n.json"
    write_skin "$n" "$f"
    free=blur_per_depth.rgb,view_falloff,tint
    [ "$n" -gt 1 ] && free=$free,tint.outer,inner_opacity,inner_base
    # Nelder-Mead is a local search that can stall with 14 parameters: a second search restarted
    # from the first one's result (a fresh simplex) is reported.
    "$nacre" fit "$f" --reference "$out/skin1.json" --free "$free" --evals 240 "${common[@]}" \
        -o "$out/skin$n-fit1.json" >"$out/fit1.txt"
    "$nacre" fit "$out/skin$n-fit1.json" --reference "$out/skin1.json" --free "$free" --evals 120 "${common[@]}" \
        -o "$out/skin$n-fit.json" >"$out/fit.txt"
    # The median of three costs of each kind: a fit shares the cores with whatever else runs.
    runs=$(for r in 1 2 3; do cost "$out/skin$n-fit.json"; echo; done)
    frame=$(sort -n -k1,1 <<<"$runs" | awk 'NR == 2 { print $1 }')
    light=$(sort -n -k2,2 <<<"$runs" | awk 'NR == 2 { print $2 }')
    printf '%-6s %-10s %-10s %-10s %-10s %-10s %s\n' "$n" "$(before 'fitted pairs:')" "$(after 'fitted pairs:')" \
        "$(after 'held-out pairs:')" "$frame" \
        "$light" "$(grep '  after:' "$out/fit.txt" | sed 's/  after: *//')" | tee -a "$out/table.txt"
done

plot_count "$out/table.txt" "$out/skin_layers.png" 3 "GPU frame ms (256x256, lavapipe, median of 3)"
