#!/usr/bin/env bash
# Faults while sc_jam and sc_analyze write: the output directory missing or read-only, the
# disk full (a file-size limit, `ulimit -f`, and where this machine lets us mount one, a tiny
# tmpfs), the checkpoint on another filesystem than the output, an output that is an input.
# Each: the expected exit code, one clear line on stderr, the inputs and any previous output
# byte for byte as they were, no file under the output name unless it is complete, and no
# temporary file left behind. Outputs that are devices, FIFOs or links, sc_analyze's output that
# is an input, a checkpoint.path that names a file the run did not write, a NUL in a path.
# A table of the cases and their outcome is printed.
#   faults.sh SC_JAM SC_ANALYZE H5_COMPARE WORKDIR
set -u
sc_jam=$1 sc_analyze=$2 compare=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0 cases=0 skips=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
row() { printf '%-4s %-58s %s\n' "$1" "$2" "$3"; }
sums() { sha256sum "$@" 2> /dev/null; }
temps() { compgen -G "${1:-.}/.*.tmp.*"; } # temporary files left in a directory

printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75,"seed":3}}' > cfg.json
"$sc_jam" cfg.json --output prev.h5 --quiet --threads 1 || { echo "FAIL: the reference run"; exit 1; }
"$sc_analyze" prev.h5 --output prev.json --quiet || { echo "FAIL: the reference analysis"; exit 1; }
cp prev.h5 ref.h5

# A read-only directory: chmod where that stops us (not root), else a read-only bind mount in
# a private mount namespace (root with CAP_SYS_ADMIN); neither: the case is skipped.
mkdir -p ro
can_ro=
if [[ $(id -u) -ne 0 ]]; then can_ro=chmod
elif unshare -m --propagation private sh -c 'mount --bind ro ro && mount -o remount,bind,ro ro && ! touch ro/x' 2> /dev/null; then can_ro=mount
fi
with_ro_dir() { # DIR CMD...: run CMD with DIR read-only
  local dir=$1; shift
  case $can_ro in
    chmod) chmod a-w "$dir"; "$@"; local rc=$?; chmod u+w "$dir"; return $rc ;;
    mount) unshare -m --propagation private sh -c 'mount --bind "$1" "$1" && mount -o remount,bind,ro "$1" && shift && exec "$@"' sh "$dir" "$@" ;;
  esac
}
can_tmpfs=
mkdir -p tiny
unshare -m --propagation private sh -c 'mount -t tmpfs -o size=64k tmpfs tiny' 2> /dev/null && can_tmpfs=yes

# expect ID TOOL WHAT RC MESSAGE OUTPUT [DIR] -- ARGS...: run TOOL with ARGS (stdout, stderr to
# ID.out, ID.err), then check the exit code, that one stderr line holds MESSAGE, that OUTPUT is
# as it was before (absent, or prev.h5 / prev.json byte for byte), the inputs unchanged, and
# no temporary file in DIR (default .). The prefix of ARGS may be a wrapper (ulimit etc.).
expect() {
  local id=$1 what=$2 rc_want=$3 msg=$4 out=$5 dir=. ; shift 5
  [[ $1 != -- ]] && { dir=$1; shift; }
  shift
  cases=$((cases + 1))
  local before_out before_in
  before_out=$(sums "$out"); before_in=$(sums cfg.json ref.h5 prev.h5 prev.json)
  "$@" > "$id.out" 2> "$id.err"; local rc=$?
  local bad=
  [[ $rc -eq $rc_want ]] || bad="exit $rc, expected $rc_want"
  if [[ -z $bad && -z $msg ]]; then [[ -s $id.err ]] && bad="stderr is not empty"
  elif [[ -z $bad ]]; then
    ! grep -q -F -- "$msg" "$id.err" && bad="stderr lacks '$msg'"
    [[ $(grep -c -v -e 'warning: checkpoint' -e 'is kept (continue' "$id.err") -eq 1 ]] || bad="stderr is not one line (and the notes on checkpoints)"
  fi
  [[ -z $bad && $out != - && $(sums "$out") != "$before_out" ]] && bad="$out changed"
  [[ -z $bad && $(sums cfg.json ref.h5 prev.h5 prev.json) != "$before_in" ]] && bad="an input changed"
  [[ -z $bad ]] && temps "$dir" > /dev/null && bad="temporary file left: $(temps "$dir")"
  if [[ -n $bad ]]; then fail "$id $what: $bad; stderr: $(cat "$id.err")"; row "$id" "$what" "FAIL"
  else row "$id" "$what" "ok (exit $rc): $(tail -1 "$id.err")"; fi
}
skip() { cases=$((cases + 1)); skips=$((skips + 1)); row "$1" "$2" "skipped: $3"; }
limit() { local kb=$1; shift; (ulimit -f "$kb"; exec "$@"); } # a file-size limit of KB KiB
limit_ign() { local kb=$1; shift; (trap '' XFSZ; ulimit -f "$kb"; exec "$@"); } # ... and SIGXFSZ ignored

ckpt_cfg() { printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75,"seed":3},"checkpoint":{%s}}' "$1"; }
ckpt_cfg '"path":"nodir/c.ckpt"' > ckpt_nodir.json
ckpt_cfg '"path":"ro/c.ckpt"' > ckpt_ro.json
ckpt_cfg '"path":"prev.h5"' > ckpt_is_out.json
ckpt_cfg '"every_steps":500,"path":"run.ckpt"' > ckpt.json
ckpt_cfg '"every_steps":500,"path":"keep.ckpt","keep":true' > ckpt_keep.json

echo "case what                                                       outcome"
# --- the output directory ---------------------------------------------------------------------
expect F1 "sc_jam: output directory missing" 2 'output.path = "nodir/out.h5": its directory does not exist' nodir/out.h5 -- \
  "$sc_jam" cfg.json --output nodir/out.h5 --quiet
[[ ! -e nodir ]] || fail "F1: nodir was created"
expect F2 "sc_jam: output path is a directory" 2 'output.path = "ro": is a directory' ro/x -- \
  "$sc_jam" cfg.json --output ro --quiet
if [[ -n $can_ro ]]; then
  expect F3 "sc_jam: output directory read-only ($can_ro)" 2 'output.path = "ro/out.h5": its directory is not writable' ro/out.h5 ro -- \
    with_ro_dir ro "$sc_jam" cfg.json --output ro/out.h5 --quiet
  expect F4 "sc_jam: checkpoint directory read-only ($can_ro)" 2 'checkpoint.path = "ro/c.ckpt": its directory is not writable' out4.h5 ro -- \
    with_ro_dir ro "$sc_jam" ckpt_ro.json --output out4.h5 --quiet
  expect F5 "sc_jam --from: output directory read-only ($can_ro)" 2 'its directory is not writable' ro/resp.h5 ro -- \
    with_ro_dir ro "$sc_jam" --from ref.h5 --protocol bulk --output ro/resp.h5 --quiet
  expect F6 "sc_analyze: output directory read-only ($can_ro)" 1 'cannot write ro/a.json: ' ro/a.json ro -- \
    with_ro_dir ro "$sc_analyze" ref.h5 --output ro/a.json --quiet
else
  for id in F3 F4 F5 F6; do skip $id "read-only directory" "root without a mount namespace"; done
fi
expect F7 "sc_jam: checkpoint directory missing" 2 'checkpoint.path = "nodir/c.ckpt": its directory does not exist' out7.h5 -- \
  "$sc_jam" ckpt_nodir.json --output out7.h5 --quiet
expect F8 "sc_analyze: output directory missing" 1 'cannot write nodir/a.json: No such file or directory' nodir/a.json -- \
  "$sc_analyze" ref.h5 --output nodir/a.json --quiet
expect F9 "sc_jam --from: output directory missing" 2 'output.path = "nodir/r.h5": its directory does not exist' nodir/r.h5 -- \
  "$sc_jam" --from ref.h5 --protocol bulk --output nodir/r.h5 --quiet
# --- an output that is an input ---------------------------------------------------------------
expect F10 "sc_jam: output is the config file" 2 'output.path = "cfg.json": is an input (cfg.json)' cfg.json -- \
  "$sc_jam" cfg.json --output cfg.json --quiet
expect F11 "sc_jam --from: output is the input" 2 'is the --from file' ref.h5 -- \
  "$sc_jam" --from ref.h5 --protocol bulk --output ./ref.h5 --quiet
expect F12 "sc_jam: checkpoint is the output" 2 'checkpoint.path = "prev.h5": is the output file' prev.h5 -- \
  "$sc_jam" ckpt_is_out.json --output prev.h5 --quiet
# --- outputs that are not regular files (issue 28, items 1-3) ----------------------------------
# rename() puts a regular file in place of whatever the name held: for root even a device.
# Device nodes are made here (a character device as /dev/null is, 1:3), never the system's.
mkfifo fifo.out
special_ok() { [[ -p fifo.out ]] || fail "$1: fifo.out is no longer a FIFO"; [[ -z $can_dev || -c dev.out ]] || fail "$1: dev.out is no longer a character device"; }
can_dev=; mknod dev.out c 1 3 2> /dev/null && can_dev=yes
if [[ -n $can_dev ]]; then
  expect F24 "sc_jam: output is a character device" 2 'output.path = "dev.out": is a character device' - -- \
    "$sc_jam" cfg.json --output dev.out --quiet --threads 1
  special_ok F24
  expect F25 "sc_jam --from: output is a character device" 2 'is a character device' - -- \
    "$sc_jam" --from ref.h5 --protocol bulk --output dev.out --quiet --threads 1
  special_ok F25
  expect F26 "sc_analyze: output is a character device" 2 '--output dev.out: is a character device' - -- \
    "$sc_analyze" ref.h5 --output dev.out --quiet
  special_ok F26
else
  for id in F24 F25 F26; do skip $id "output is a character device" "mknod not permitted (not root)"; done
fi
expect F27 "sc_jam: output is a FIFO" 2 'output.path = "fifo.out": is a FIFO' - -- \
  "$sc_jam" cfg.json --output fifo.out --quiet --threads 1
expect F28 "sc_analyze: output is a FIFO" 2 '--output fifo.out: is a FIFO' - -- "$sc_analyze" ref.h5 --output fifo.out --quiet
special_ok F28
ln -s ref.h5 link.out
expect F29 "sc_jam: output is a symbolic link" 2 'output.path = "link.out": is a symbolic link' ref.h5 -- \
  "$sc_jam" cfg.json --output link.out --quiet --threads 1
[[ -L link.out ]] || fail "F29: link.out is no longer a link"
# sc_analyze's output is one of its inputs: by name, by another name, through a folder, a hard link
mkdir -p in_dir && cp ref.h5 in_dir/a.h5 && cp ref.h5 in_dir/b.h5
ln in_dir/a.h5 hard.h5
expect F30 "sc_analyze: output is the input" 2 '--output ref.h5 is an input (ref.h5)' ref.h5 -- \
  "$sc_analyze" ref.h5 --output ref.h5 --quiet
expect F31 "sc_analyze: output is a file of an input folder" 2 'is an input (in_dir/b.h5)' in_dir/b.h5 -- \
  "$sc_analyze" in_dir --output ./in_dir/../in_dir/b.h5 --quiet
expect F32 "sc_analyze: output is a hard link to an input" 2 '--output hard.h5 is an input (in_dir/a.h5)' hard.h5 -- \
  "$sc_analyze" in_dir --output hard.h5 --quiet
# checkpoint.path names a file this run did not write: refused before the run, the file kept
echo "not a checkpoint" > victim.txt
ckpt_cfg '"path":"victim.txt"' > ckpt_victim.json
expect F33 "sc_jam: checkpoint.path names an unrelated file" 2 'checkpoint.path = "victim.txt": a file is already there' victim.txt -- \
  "$sc_jam" ckpt_victim.json --output out33.h5 --quiet --threads 1
[[ $(cat victim.txt) == "not a checkpoint" ]] || fail "F33: victim.txt changed"
ckpt_cfg '"path":"ref.h5"' > ckpt_ref.json
expect F34 "sc_jam: checkpoint.path names an older packing" 2 'checkpoint.path = "ref.h5": a file is already there' ref.h5 -- \
  "$sc_jam" ckpt_ref.json --output out34.h5 --quiet --threads 1
cp ref.h5 out35.h5.ckpt
expect F35 "sc_jam: a file at the default <output>.ckpt" 2 'checkpoint.path = "out35.h5.ckpt": a file is already there' out35.h5.ckpt -- \
  "$sc_jam" cfg.json --output out35.h5 --quiet --threads 1
cmp -s ref.h5 out35.h5.ckpt || fail "F35: out35.h5.ckpt changed"
# a NUL in a path: a C string would end there ("a\0b.h5" wrote ./a, then removed it)
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75},"output":{"path":"nul\\u0000b.h5"}}' > nul.json
expect F36 "sc_jam: a NUL in output.path" 2 'output.path = "nul\u0000b.h5": must not contain a NUL character' - -- \
  "$sc_jam" nul.json --quiet --threads 1
compgen -G 'nul*.h5' > /dev/null && fail "F36: a file was written: $(compgen -G 'nul*.h5')"
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75},"checkpoint":{"path":"c\\u0000.ckpt"}}' > nul_ckpt.json
expect F37 "sc_jam: a NUL in checkpoint.path" 2 'checkpoint.path = "c\u0000.ckpt": must not contain a NUL character' - -- \
  "$sc_jam" nul_ckpt.json --output out37.h5 --quiet --threads 1
# the checkpoint this run wrote is removed at its end; a file put under its name mid-run is
# neither overwritten by the later checkpoints nor removed (a 5 s run, checkpoints every 100 steps)
printf '{"scene":{"n":512,"alpha":3,"phi":0.66,"seed":4},"run":{"check_interval":100},"checkpoint":{"path":"swap.ckpt","every_steps":100}}' > swap.json
swap_run() {
  "$sc_jam" swap.json --output swap.h5 --quiet --threads 1 & local pid=$!
  local k=0; while [[ ! -e swap.ckpt && $k -lt 500 ]]; do sleep 0.01; k=$((k + 1)); done
  [[ -e swap.ckpt ]] && kill -0 $pid 2> /dev/null && echo swapped > swap.state
  cp ref.h5 swap.other && mv swap.other swap.ckpt
  wait $pid
}
rm -f swap.state
cases=$((cases + 1))
swap_run > F38.out 2> F38.err; rc=$?
if [[ $rc -ne 0 ]]; then fail "F38: exit $rc: $(cat F38.err)"
elif [[ ! -e swap.state ]]; then fail "F38: the run ended before its first checkpoint could be replaced"
elif ! cmp -s swap.ckpt ref.h5; then fail "F38: the file put in place of the checkpoint was overwritten or removed"
elif ! grep -q -F 'not written to swap.ckpt: another file is there now' F38.err; then fail "F38: no warning: $(cat F38.err)"
else row F38 "sc_jam: its checkpoint replaced by another file mid-run" "ok (exit 0): the file kept; $(head -c 90 F38.err)..."; fi
ckpt_cfg '"every_steps":500,"path":"own.ckpt"' > own.json
"$sc_jam" own.json --output own.h5 --quiet --threads 1 || fail "F38b: the plain checkpointed run"
[[ ! -e own.ckpt ]] || fail "F38b: the run's own checkpoint was not removed at its end"
# --- the disk full: a file-size limit ---------------------------------------------------------
expect F13 "sc_jam: file-size limit on the output (SIGXFSZ default)" 1 'cannot write prev.h5: File too large' prev.h5 -- \
  limit 64 "$sc_jam" cfg.json --output prev.h5 --quiet --threads 1
expect F14 "sc_jam: file-size limit on the output (SIGXFSZ ignored)" 1 'cannot write prev.h5: File too large' prev.h5 -- \
  limit_ign 64 "$sc_jam" cfg.json --output prev.h5 --quiet --threads 1
expect F15 "sc_jam: file-size limit on checkpoints and output" 1 'cannot write prev.h5: File too large' prev.h5 -- \
  limit 8 "$sc_jam" ckpt.json --output prev.h5 --quiet --threads 1
grep -q -F 'warning: checkpoint at step 500 not written to run.ckpt: File too large' F15.err || fail "F15: no checkpoint warning"
[[ $(grep -c 'warning: checkpoint' F15.err) -eq 1 ]] || fail "F15: the checkpoint warning is not given once"
[[ ! -e run.ckpt ]] || fail "F15: a checkpoint was written under the limit"
expect F16 "sc_jam --from: file-size limit on the output" 1 'cannot write resp.h5: File too large' resp.h5 -- \
  limit 64 "$sc_jam" --from ref.h5 --protocol bulk --output resp.h5 --quiet --threads 1
# a checkpoint to resume from, then the resumed run under the limit: the checkpoint is kept
"$sc_jam" ckpt_keep.json --output kept.h5 --quiet --threads 1 || fail "the run with checkpoint.keep"
cp keep.ckpt keep.ckpt.orig
expect F17 "sc_jam --resume: file-size limit on the output" 1 'cannot write resumed.h5: File too large' resumed.h5 -- \
  limit 32 "$sc_jam" --resume keep.ckpt --output resumed.h5 --quiet --threads 1
cmp -s keep.ckpt keep.ckpt.orig || fail "F17: the checkpoint changed"
grep -q -F 'the checkpoint keep.ckpt is kept (continue with sc_jam --resume keep.ckpt)' F17.err || fail "F17: no line on the kept checkpoint"
expect F18 "sc_analyze: file-size limit on the output (SIGXFSZ default)" 1 'cannot write prev.json: File too large' prev.json -- \
  limit 1 "$sc_analyze" ref.h5 --output prev.json --quiet
# SIGTERM while checkpoints cannot be written: exit 143, and the line says there is no new one
printf '{"scene":{"n":384,"alpha":2,"phi":0.7,"seed":2},"run":{"check_interval":100},"checkpoint":{"path":"term.ckpt"}}' > term.json
term_run() {
  (ulimit -f 8; exec "$sc_jam" term.json --output term.h5 --quiet --threads 1) & local pid=$!
  sleep 1; kill -TERM $pid; wait $pid
}
expect F23 "sc_jam: SIGTERM, the checkpoint over the file-size limit" 143 \
  'interrupted by SIGTERM at step' term.h5 -- term_run
grep -q -F '; the checkpoint could not be written to term.ckpt (File too large' F23.err || fail "F23: the line does not say the checkpoint failed"
[[ ! -e term.ckpt ]] || fail "F23: a checkpoint was written"
# --- the disk full: a tiny tmpfs holding a previous output and a filler ---------------------
if [[ -n $can_tmpfs ]]; then
  full() { # FREE_KB CMD...: CMD in a private 320 KiB tmpfs at tiny/ holding prev.h5, prev.json and a filler
    unshare -m --propagation private bash -c '
      free=$1; shift
      mount -t tmpfs -o size=320k tmpfs tiny && cp prev.h5 prev.json tiny/ || exit 99
      head -c 1000000 /dev/zero > tiny/filler 2> /dev/null   # fails when the tmpfs is full: meant
      [[ $free -eq 0 ]] || truncate -s -"${free}K" tiny/filler || exit 99
      sum0=$(sha256sum tiny/prev.h5 tiny/prev.json)
      "$@"; rc=$?
      [[ $(sha256sum tiny/prev.h5 tiny/prev.json) == "$sum0" ]] || { echo "previous output in the tmpfs changed" >&2; exit 98; }
      t=$(ls -A tiny | grep "\.tmp\.") && { echo "temporary file left in the tmpfs: $t" >&2; exit 97; }
      exit $rc' bash "$@"
  }
  expect F19 "sc_jam: disk full (tmpfs) on the output" 1 'cannot write tiny/prev.h5: No space left on device' prev.h5 -- \
    full 16 "$sc_jam" cfg.json --output tiny/prev.h5 --quiet --threads 1
  expect F20 "sc_analyze: disk full (tmpfs) on the output" 1 'cannot write tiny/prev.json: No space left on device' prev.json -- \
    full 0 "$sc_analyze" ref.h5 --output tiny/prev.json --quiet
else
  skip F19 "disk full (tmpfs)" "no mount namespace"; skip F20 "disk full (tmpfs)" "no mount namespace"
fi
# --- the checkpoint on another filesystem than the output --------------------------------------
shm=/dev/shm
if [[ -d $shm && -w $shm && $(stat -c %d "$shm") != $(stat -c %d .) ]]; then
  c=$shm/scpack-faults-$$.ckpt
  trap 'rm -f "$c" "$shm"/.scpack-faults-$$.ckpt.tmp.*' EXIT
  printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75,"seed":3},"checkpoint":{"every_steps":500,"keep":true,"path":"%s"}}' "$c" > shm.json
  expect F21 "sc_jam: checkpoints on $shm, output here" 0 '' - -- "$sc_jam" shm.json --output shm_out.h5 --quiet --threads 1
  [[ -s $c ]] || fail "F21: no checkpoint in $shm"
  temps "$shm" > /dev/null && fail "F21: temporary file left in $shm"
  "$compare" ref.h5 shm_out.h5 > F21.cmp || fail "F21: the packing differs from the reference: $(cat F21.cmp)"
  rm -f shm_out.h5
  expect F22 "sc_jam --resume: checkpoint on $shm, output here" 0 '' - -- "$sc_jam" --resume "$c" --output shm_out.h5 --quiet --threads 1
  "$compare" ref.h5 shm_out.h5 > F22.cmp || fail "F22: the resumed packing differs from the reference: $(cat F22.cmp)"
else
  skip F21 "checkpoint on another filesystem" "$shm is missing or on the work directory's filesystem"
  skip F22 "resume across filesystems" "as F21"
fi

echo "$cases cases, $skips skipped, $fails failure(s)"
[[ $fails -eq 0 ]]
