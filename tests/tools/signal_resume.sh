#!/usr/bin/env bash
# SIGTERM and SIGINT (what a scheduler sends before it kills): sc_jam stops at the next check
# window, writes a checkpoint (checkpoints off in the config: <output>.ckpt), writes no packing,
# leaves no temporary file and exits 143 / 130 within 2 s with one line on stderr; --resume
# then ends with the uninterrupted run's packing bit for bit. Several random moments, both
# signals, a double SIGTERM, a resumed run interrupted again; then the protocols (--from and
# after a jam): the same exit codes, nothing written.
#   signal_resume.sh SC_JAM H5_COMPARE WORKDIR
set -u
sc_jam=$1 compare=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
# Job control: a background job gets its own process group and keeps SIGINT (without it bash
# starts background jobs with SIGINT ignored, and sc_jam keeps a signal ignored at its start).
set -m
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
now_ms() { echo $(($(date +%s%N) / 1000000)); }
sleep_ms() { sleep "$(printf '%d.%03d' $(($1 / 1000)) $(($1 % 1000)))"; }

# ~4 s on one thread (more on a busy machine); the check window is 100 steps (~0.05 s)
printf '{"scene":{"n":384,"alpha":2,"phi":0.7,"seed":2},"run":{"check_interval":100}}' > cfg.json
t0=$(now_ms)
"$sc_jam" cfg.json --output ref.h5 --threads 1 --quiet || { echo "FAIL: reference run exit $?"; exit 1; }
ref_ms=$(($(now_ms) - t0))
echo "reference run: ${ref_ms} ms"
(( ref_ms >= 1000 )) || { echo "FAIL: the reference run took ${ref_ms} ms: make the scene larger"; exit 1; }
hi_ms=$((ref_ms * 8 / 10))

# start NAME CONFIG-OR-ARGS...: sc_jam in the background, $pid
start() { "$sc_jam" "$@" --threads 1 --quiet 2> "$name.err" & pid=$!; }

# interrupt NAME SIGNAL DELAY_MS [SECOND]: send SIGNAL (twice if SECOND) DELAY_MS after the
# start; check the exit code, the line, the checkpoint, no packing, no temporary file, latency
interrupt() {
  local sig=$2 delay=$3 twice=${4:-} ckpt=${5:-$1.h5.ckpt} code
  [[ $sig == TERM ]] && code=143 || code=130
  sleep_ms "$delay"
  kill -"$sig" "$pid"
  local ts=$(now_ms)
  [[ -n $twice ]] && { sleep 0.01; kill -"$sig" "$pid" 2> /dev/null; }
  wait "$pid"; local rc=$? dt=$(($(now_ms) - ts))
  local what="$1 (SIG$sig${twice:+ twice} after ${delay} ms)"
  echo "$what: exit $rc after ${dt} ms: $(cat "$1.err")"
  [[ $rc -eq $code ]] || fail "$what: exit $rc, expected $code"
  (( dt <= 2000 )) || fail "$what: exit ${dt} ms after the signal"
  [[ ! -e $1.h5 ]] || fail "$what: a packing was written (the run ended before the signal? make the scene larger)"
  [[ -s $ckpt ]] || fail "$what: no checkpoint $ckpt"
  compgen -G '.*.tmp.*' > /dev/null && fail "$what: temporary file left: $(compgen -G '.*.tmp.*')"
  [[ $(wc -l < "$1.err") -eq 1 ]] &&
    grep -q -E "^sc_jam: interrupted by SIG$sig at step [0-9]+; checkpoint written to $ckpt \(continue with sc_jam --resume $ckpt\)$" "$1.err" ||
    fail "$what: stderr is not the one expected line"
}

# resume NAME [CKPT]: run the checkpoint to the end; the same packing as the reference
resume() {
  local ckpt=${2:-$1.h5.ckpt}
  "$sc_jam" --resume "$ckpt" --threads 1 --quiet 2> "$1.err"; local rc=$?
  [[ $rc -eq 0 ]] || { fail "$1: resumed run exit $rc ($(cat "$1.err"))"; return; }
  "$compare" ref.h5 "$1.h5" > "$1.cmp" || fail "$1: the resumed packing differs from the reference: $(cat "$1.cmp")"
  [[ ! -e $ckpt ]] || fail "$1: checkpoint left after the resumed run finished"
}

sigs=(TERM INT)
for k in 0 1 2 3 4 5; do
  sig=${sigs[k % 2]} delay=$((200 + RANDOM % (hi_ms - 200)))
  name=run$k; start cfg.json --output $name.h5
  interrupt $name "$sig" "$delay"
  resume $name
done

# two SIGTERMs 10 ms apart (the second one may land in the checkpoint's write); periodic
# checkpoints on, at checkpoint.path
printf '{"scene":{"n":384,"alpha":2,"phi":0.7,"seed":2},"run":{"check_interval":100},"checkpoint":{"every_steps":300,"path":"twice.ckpt"}}' > twice.json
name=twice; start twice.json --output twice.h5
interrupt twice TERM $((200 + RANDOM % (hi_ms - 200))) yes twice.ckpt
resume twice twice.ckpt

# a resumed run interrupted again, then resumed to the end
name=chain; start cfg.json --output chain.h5
interrupt chain INT $((200 + RANDOM % (hi_ms / 3)))
name=chain; start --resume chain.h5.ckpt
interrupt chain TERM 200
resume chain

# the protocols keep no checkpoint: exit 143/130, one line, nothing written, no temporary file
protocol_interrupt() { # NAME SIGNAL DELAY_MS
  local sig=$2 code; [[ $sig == TERM ]] && code=143 || code=130
  sleep_ms "$3"; kill -"$sig" "$pid"; local ts=$(now_ms)
  wait "$pid"; local rc=$? dt=$(($(now_ms) - ts))
  echo "$1 (SIG$sig after $3 ms): exit $rc after ${dt} ms: $(cat "$1.err")"
  [[ $rc -eq $code ]] || fail "$1: exit $rc, expected $code"
  (( dt <= 2000 )) || fail "$1: exit ${dt} ms after the signal"
  [[ ! -e $1.h5 ]] || fail "$1: output written"
  compgen -G '.*.tmp.*' > /dev/null && fail "$1: temporary file left: $(compgen -G '.*.tmp.*')"
  [[ $(wc -l < "$1.err") -eq 1 ]] &&
    grep -q "^sc_jam: interrupted by SIG$sig during the protocols; nothing written" "$1.err" ||
    fail "$1: stderr is not the one expected line"
}
# --from on the reference: its bulk steps take about as long as the reference run
name=from; start --from ref.h5 --protocol bulk --output from.h5
protocol_interrupt from TERM $((ref_ms / 4))
# a jam of ~0.2 reference runs, then ~1.3 of protocols
printf '{"scene":{"n":128,"alpha":2,"large_fraction":0,"phi":0.75,"seed":3},"protocol":{"steps":80}}' > proto.json
name=proto; start proto.json --protocol bulk,shear --output proto.h5
protocol_interrupt proto INT $((ref_ms * 6 / 10))

[[ $fails -eq 0 ]] || { echo "$fails failure(s)"; exit 1; }
echo "all interrupted runs resumed to the reference packing"
