#!/bin/bash
# After start-up the control thread (named hesa-control) makes no system call other than the
# sleep (clock_nanosleep) and the CAN write: strace attached to that one thread for 3 s of a
# running `hesa run` (simulated drives: the in-process bus needs no syscall, so only
# clock_nanosleep is allowed; clock_gettime is served by the vDSO). A lock that is contended
# would show as futex, a heap growth as brk/mmap, a log write as write.
set -euo pipefail
: "${HESA:?}" "${HESA_SOURCE_DIR:?}"
command -v strace >/dev/null || { echo "FAIL: strace not installed (scripts/install-deps.sh)"; exit 1; }
cd "$HESA_SOURCE_DIR"
tmp=$(mktemp -d)
run=""
trap '[ -n "$run" ] && kill $run 2>/dev/null; rm -rf "$tmp"' EXIT
"$HESA" run --config config/hesa.yaml --duration 12 --domain 155 >"$tmp/run.out" 2>&1 &
run=$!
tid=""
for _ in $(seq 1 100); do  # bounded poll (10 s) for the control thread
  tid=$(grep -l '^hesa-control$' /proc/$run/task/*/comm 2>/dev/null | head -1 | cut -d/ -f5 || true)
  [ -n "$tid" ] && break
  sleep 0.1
done
[ -n "$tid" ] || { echo "FAIL: no hesa-control thread"; exit 1; }
sleep 3  # past start-up (not a synchronisation: the loop is already running)
timeout -s INT 3 strace -qq -p "$tid" -o "$tmp/trace" || true
wait $run
run=""
cat "$tmp/run.out"
calls=$(sed -n 's/^\([a-z_0-9]*\)(.*/\1/p' "$tmp/trace" | sort | uniq -c)
echo "control thread $tid system calls over 3 s:"; echo "$calls"
n_sleep=$(grep -c '^clock_nanosleep(' "$tmp/trace" || true)
[ "$n_sleep" -gt 100 ] || { echo "FAIL: strace saw no control loop ($n_sleep sleeps)"; exit 1; }
other=$(sed -n 's/^\([a-z_0-9]*\)(.*/\1/p' "$tmp/trace" | grep -v -x -e clock_nanosleep -e restart_syscall || true)
[ -z "$other" ] || { echo "FAIL: other system calls on the control thread: $(echo $other | tr ' ' '\n' | sort -u | tr '\n' ' ')"; exit 1; }
echo PASS
