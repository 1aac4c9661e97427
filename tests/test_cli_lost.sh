#!/usr/bin/env bash
# Nothing lost (issue 24): a write that fails, a full disk, an interrupt mid-write and the
# temporaries of dead runs. MODE: fault (the NACRE_FAULT_WRITE seam, runs everywhere), tmpfs (a
# real 200 KiB file system; exit 77, skipped, where no mount namespace can be made) or
# interrupt. Ends with the "N passed, N failed" line.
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
  ;;
esac
finish "cli_lost_$MODE"
