# Sourced by the storage tests. mount_small_disk SIZE: mounts a tmpfs of SIZE at "$tmp/full"
# (unmounted on exit).
mount_small_disk() {
  mkdir -p "$tmp/full"
  if ! mount -t tmpfs -o "size=$1" hesa-test-full "$tmp/full" 2>"$tmp/mount.err"; then
    echo "FAIL: cannot mount a $1 tmpfs to fill (needs root, as in CI): $(cat "$tmp/mount.err")"
    exit 1
  fi
  trap 'umount "$tmp/full" 2>/dev/null; rm -rf "$tmp"' EXIT
}

# Sets `n` to the rows that "$tmp/replay.csv" (a replay of "$tmp/rec") and the run's own
# "$tmp/rec/replay_out.csv" both hold whole (the recorded one may end earlier: its last rows were
# still buffered, or torn), and fails unless those rows are identical and more than 1000.
replay_matches_recording() {
  n=$(($(wc -l <"$tmp/replay.csv") - 1))
  local m=$(($(wc -l <"$tmp/rec/replay_out.csv") - 1))
  [ "$m" -lt "$n" ] && n=$m
  [ "$n" -gt 1000 ] || { echo "FAIL: only $n rows replayed"; exit 1; }
  head -n "$n" "$tmp/rec/replay_out.csv" >"$tmp/recorded.head"
  head -n "$n" "$tmp/replay.csv" >"$tmp/replayed.head"
  cmp "$tmp/recorded.head" "$tmp/replayed.head" || { echo "FAIL: replay differs from the run"; exit 1; }
}
