# Sourced by the full-disk tests: mounts a tmpfs of $1 at "$tmp/full" (unmounted on exit).
mount_small_disk() {
  mkdir -p "$tmp/full"
  if ! mount -t tmpfs -o "size=$1" hesa-test-full "$tmp/full" 2>"$tmp/mount.err"; then
    echo "FAIL: cannot mount a $1 tmpfs to fill (needs root, as in CI): $(cat "$tmp/mount.err")"
    exit 1
  fi
  trap 'umount "$tmp/full" 2>/dev/null; rm -rf "$tmp"' EXIT
}
