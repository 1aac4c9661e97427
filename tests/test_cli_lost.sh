#!/usr/bin/env bash
# Nothing lost (issue 24): a write that fails, a full disk, an interrupt mid-write and the
# temporaries of dead runs. MODE: fault (the NACRE_FAULT_WRITE seam, runs everywhere), tmpfs (a
# real 200 KiB file system; exit 77, skipped, where no mount namespace can be made) or
# interrupt, or caps (input caps: sniffed formats, file sizes, decoded pixels). Ends with the "N passed, N failed" line.
set -u
NACRE=$1 MODE=$2
. "$(dirname "$0")/support/check.sh"

precious() { printf 'precious' > "$1"; }
intact() { [ "$(cat "$1" 2>/dev/null)" = precious ] && ok || bad "$2: $(basename "$1") was changed"; }
no_temps() {
  local left; left=$(find "$1" -name '.*.tmp*' | head -3)
  [ -z "$left" ] && ok || bad "$2: temporaries left: $left"
}

case $MODE in
fault)
  # Every writer sees a full disk: after 4 KiB (the short write OIIO's PNG writer ignored) and
  # at once. Exit 1 with the reason, the old file as it was, no temporary left.
  for ext in png exr; do
    precious "$T/old.$ext"
    expect 1 "full disk $ext" -- env NACRE_FAULT_WRITE=ENOSPC@4096 "$NACRE" render materials/heart.json -o "$T/old.$ext" --size 128x128
    has "$T/err" "old.$ext: write failed: No space left on device" "full disk $ext reason"
    intact "$T/old.$ext" "full disk $ext"
  done
  precious "$T/s.json"
  expect 1 "full disk stats" -- env NACRE_FAULT_WRITE=ENOSPC "$NACRE" render materials/heart.json -o "$T/new.png" --size 32x32 --stats "$T/s.json"
  has "$T/err" "write failed: No space left on device" "full disk stats reason"
  intact "$T/s.json" "full disk stats"
  [ ! -e "$T/new.png" ] && ok || bad "full disk stats: the image was written through the seam"
  expect 1 "EIO" -- env NACRE_FAULT_WRITE=EIO "$NACRE" render materials/heart.json -o "$T/old.png" --size 32x32
  has "$T/err" "Input/output error" "EIO reason"
  intact "$T/old.png" "EIO"
  no_temps "$T" "fault"
  # Without the seam the same command writes.
  expect 0 "no fault" -- "$NACRE" render materials/heart.json -o "$T/old.png" --size 32x32
  [ "$(head -c 4 "$T/old.png" | od -An -c | tr -d ' ')" = '211PNG' ] && ok || bad "no fault: not a PNG"

  # Temporaries of dead runs go at the next write into their directory; a live run's stay.
  sh -c 'exit 0' & dead=$!; wait $dead
  : > "$T/.x.png.tmp$dead-0.png"; : > "$T/.s.json.tmp$dead-3"; : > "$T/.x.png.tmp$$-0.png"
  : > "$T/.notours.tmp$dead"
  expect 0 "sweep" -- "$NACRE" render materials/heart.json -o "$T/y.png" --size 16x16
  [ ! -e "$T/.x.png.tmp$dead-0.png" ] && [ ! -e "$T/.s.json.tmp$dead-3" ] && ok || bad "sweep: a dead run's temporary is still there"
  [ -e "$T/.x.png.tmp$$-0.png" ] && ok || bad "sweep: a live run's temporary was removed"
  [ -e "$T/.notours.tmp$dead" ] && ok || bad "sweep: a file not named as ours was removed"
  ;;
tmpfs)
  # The issue's case: a 200 KiB tmpfs with 12 KiB free, a 512x512 PNG over an old file.
  if ! unshare -m true 2>/dev/null && ! unshare -rm true 2>/dev/null; then
    echo "no mount namespace here: skipped"; exit 77
  fi
  mkdir -p "$T/full"
  cat > "$T/run.sh" <<'INNER'
set -u
mount -t tmpfs -o size=200k tmpfs "$1/full" || exit 77
printf precious > "$1/full/old.png"
head -c $((200 * 1024 - 12 * 1024 - 4096)) /dev/zero > "$1/full/filler" 2>/dev/null
"$2" render materials/heart.json -o "$1/full/old.png" --size 512x512 >"$1/out" 2>"$1/err"
echo $? > "$1/rc"
cp "$1/full/old.png" "$1/old.after"
ls -a "$1/full" > "$1/ls"
INNER
  { unshare -m bash "$T/run.sh" "$T" "$NACRE" || unshare -rm bash "$T/run.sh" "$T" "$NACRE"; } 2>/dev/null
  [ -f "$T/rc" ] || { echo "no tmpfs mount here: skipped"; exit 77; }
  [ "$(cat "$T/rc")" = 1 ] && ok || bad "tmpfs: exit $(cat "$T/rc"), wanted 1"
  has "$T/err" "old.png: write failed: No space left on device" "tmpfs reason"
  intact "$T/old.after" "tmpfs"
  grep -q '\.tmp' "$T/ls" && bad "tmpfs: a temporary was left: $(cat "$T/ls")" || ok
  ;;
interrupt)
  # SIGINT and SIGTERM while the image is written (the seam holds the write open after 1 KiB):
  # the temporary removed, 130 or 143, one line saying what was kept, the old file as it was.
  for sig in INT TERM; do
    precious "$T/old.png"
    NACRE_FAULT_WRITE=PAUSE@1024 "$NACRE" render materials/heart.json -o "$T/old.png" --size 64x64 \
      >"$T/out" 2>"$T/err" & pid=$!
    for _ in $(seq 600); do
      [ -n "$(find "$T" -name '.old.png.tmp*' -size +0 | head -1)" ] && break
      sleep 0.1
    done
    [ -n "$(find "$T" -name '.old.png.tmp*' | head -1)" ] && ok || bad "$sig: the write never started"
    kill -$sig $pid; wait $pid; rc=$?
    want=$([ $sig = INT ] && echo 130 || echo 143)
    [ $rc = "$want" ] && ok || bad "$sig: exit $rc, wanted $want"
    has "$T/err" "interrupted by SIG$sig; removed 1 temporary file; kept: .*old.png as it was" "$sig line"
    [ "$(grep -c . "$T/err")" = 1 ] && ok || bad "$sig: more than one line: $(cat "$T/err")"
    intact "$T/old.png" "$sig"
    no_temps "$T" "$sig"
  done
  # bench: interrupted as it writes its tables, it names the references it cached (a rerun
  # reuses them) and the points it loses.
  if "$NACRE" --help | grep -q "^  bench"; then
    . "$(dirname "$0")/bench_tiny.sh"
    NACRE_FAULT_WRITE=PAUSE@0:bench.csv "$NACRE" bench "${TINY[@]}" -o "$T/b" >"$T/out" 2>"$T/err" & pid=$!
    for _ in $(seq 1200); do
      [ -n "$(find "$T/b" -name '.bench.csv.tmp*' 2>/dev/null | head -1)" ] && break
      sleep 0.1
    done
    kill -INT $pid; wait $pid; rc=$?
    [ $rc = 130 ] && ok || bad "bench: exit $rc, wanted 130"
    has "$T/err" "nacre: interrupted by SIGINT; removed 1 temporary file; kept: 1 reference in $T/b/ref/ (reused by a rerun with the same settings); not the 11 of 11 points measured" "bench line"
    [ -n "$(find "$T/b/ref" -name '*.exr' | head -1)" ] && ok || bad "bench: no cached reference"
    no_temps "$T/b" "bench"
  fi
  # phys: interrupted while Blender renders, it names the cache and the reference not cached.
  if "$NACRE" --help | grep -q "^  phys"; then
    printf '#!/bin/sh\necho $$ > "%s/blender.pid"\nexec sleep 60\n' "$T" > "$T/blender"
    chmod +x "$T/blender"
    "$NACRE" phys materials/heart.json --size 16x16 --cache "$T/cache" --blender "$T/blender" -o "$T/p.png" \
      >"$T/out" 2>"$T/err" & pid=$!
    for _ in $(seq 600); do [ -s "$T/blender.pid" ] && break; sleep 0.1; done
    kill -TERM $pid; wait $pid; rc=$?
    [ $rc = 143 ] && ok || bad "phys: exit $rc, wanted 143"
    # Blender goes with nacre (it would otherwise render on for minutes after an interrupt).
    bpid=$(cat "$T/blender.pid" 2>/dev/null)
    for _ in $(seq 50); do [ -n "$bpid" ] && kill -0 "$bpid" 2>/dev/null || break; sleep 0.1; done
    if [ -n "$bpid" ] && kill -0 "$bpid" 2>/dev/null; then
      kill "$bpid" 2>/dev/null; bad "phys: Blender ($bpid) still runs after nacre was interrupted"
    else ok; fi
    has "$T/err" "nacre: interrupted by SIGTERM; removed 1 temporary file; kept: the references cached in $T/cache/ (reused by later runs); not [0-9a-f]*, which is cached only when Blender finishes" "phys line"
    no_temps "$T/cache" "phys"
  fi
  ;;
caps)
  t0=$(date +%s%N); "$NACRE" --version >/dev/null
  echo "for scale: nacre --version takes $(( ($(date +%s%N) - t0) / 1000000 )) ms here"
  # 256 MB of zeros (sparse) as a texture: refused by its first bytes, naming the formats read,
  # not after every reader OIIO has (24 s before).
  truncate -s 256M "$T/zeros.png"
  printf '{"nacre": 1, "layers": [{"base": "zeros.png"}]}' > "$T/zeros.json"
  t0=$(date +%s%N)
  expect 1 "zeros" -- "$NACRE" check "$T/zeros.json"
  echo "256 MB of zeros refused in $(( ($(date +%s%N) - t0) / 1000000 )) ms"
  has "$T/err" "zeros.png: cannot read image: not an image format nacre reads (nacre reads PNG, JPEG" "zeros reason"
  # A decompression bomb: a 1 MB PNG of 16384x16384 RGBA zeros, refused by the decoded-pixel cap
  # on its header; raised by the option or the environment, the cap moves.
  python3 - "$T/bomb.png" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
w = h = 16384
co = zlib.compressobj(9); row = b'\0' * (1 + w * 4)
z = b''.join(co.compress(row) for _ in range(h)) + co.flush()
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 6, 0, 0, 0))
                              + chunk(b'IDAT', z) + chunk(b'IEND', b''))
PY
  printf '{"nacre": 1, "layers": [{"base": "bomb.png"}]}' > "$T/bomb.json"
  t0=$(date +%s%N)
  expect 1 "bomb" -- "$NACRE" check "$T/bomb.json"
  echo "16384^2 PNG bomb of $(stat -c %s "$T/bomb.png") bytes refused in $(( ($(date +%s%N) - t0) / 1000000 )) ms"
  has "$T/err" "16384x16384, 4096 MiB decoded as float RGBA, over the cap on decoded pixels of 1024 MiB (raise it with --max-decoded-bytes or NACRE_MAX_DECODED_BYTES)" "bomb reason"
  expect 1 "bomb, cap lowered" -- env NACRE_MAX_DECODED_BYTES=1K "$NACRE" check materials/heart.json
  has "$T/err" "over the cap on decoded pixels of 0 MiB" "env cap"
  expect 1 "bomb, option over env" -- env NACRE_MAX_DECODED_BYTES=8G "$NACRE" check materials/heart.json --max-decoded-bytes 1K
  has "$T/err" "NACRE_MAX_DECODED_BYTES" "option cap"
  expect 0 "cap raised" -- env NACRE_MAX_DECODED_BYTES=1K "$NACRE" check materials/heart.json --max-decoded-bytes 1G
  expect 2 "bad cap" -- "$NACRE" check materials/heart.json --max-decoded-bytes lots
  has "$T/err" "takes a size in bytes" "bad cap"
  # The file-size cap, on a texture and a glTF mesh.
  expect 1 "texture file cap" -- "$NACRE" check materials/heart.json --max-input-bytes 1K
  has "$T/err" "over the cap on input files of 1024 bytes (0 MiB; raise it with --max-input-bytes or NACRE_MAX_INPUT_BYTES)" "texture file cap"
  printf '{"nacre": 1, "layers": [{}]}' > "$T/plain.json"
  expect 1 "glTF file cap" -- env NACRE_MAX_INPUT_BYTES=2K "$NACRE" check "$T/plain.json" --mesh tests/data/scenes/parts.gltf
  has "$T/err" "parts.gltf: the file is 30304 bytes, over the cap on input files of 2048 bytes" "glTF file cap"
  # fuzz_scene_gltf's finding: an embedded image whose buffer view runs past its buffer
  # (tinygltf passes it on unchecked; it was read past the end) is refused, named.
  printf '{"nacre_scene": 1, "objects": [{"mesh": "%s"}]}' "$PWD/fuzz/corpus/scene_gltf/finding_view_past_buffer.glb" > "$T/view.json"
  expect 1 "image view past its buffer" -- "$NACRE" check "$T/view.json"
  has "$T/err" "image 1: buffer view 17 (137 bytes at offset 19008) runs past the end of buffer 0 (19144 bytes)" "view past buffer"
  # A real texture of each kind still reads: the sniffed reader is the right one.
  expect 0 "png texture" -- "$NACRE" check materials/heart.json
  ;;
esac
finish "cli_lost_$MODE"
