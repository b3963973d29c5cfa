# Sourced: sets `mirror` to the build machine's own Debian mirror (the first Debian archive URI
# of its apt sources, deb822 .sources or one-line .list), or $HESA_DEBIAN_MIRROR when set.
mirror=${HESA_DEBIAN_MIRROR:-}
if [ -z "$mirror" ]; then
  mirror=$(cat /etc/apt/sources.list.d/*.sources 2>/dev/null |
    awk '/^URIs:/ { for (i = 2; i <= NF; i++) if ($i ~ /\/debian\/?$/) { print $i; exit } }')
fi
if [ -z "$mirror" ]; then
  mirror=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null |
    awk '$1 == "deb" { for (i = 2; i <= NF; i++) if ($i ~ /\/debian\/?$/) { print $i; exit } }')
fi
if [ -z "$mirror" ]; then
  echo "no Debian mirror in /etc/apt/sources.list*; set HESA_DEBIAN_MIRROR" >&2
  exit 1
fi
