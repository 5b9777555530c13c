#!/usr/bin/env bash
# Installs what the LAMMPS plugin (lammps/, docs/lammps.md) builds against on Debian: the
# distribution's LAMMPS library with its MPI, and the LAMMPS headers of the same version.
# Debian's liblammps-dev ships only part of the headers (no fmt/, lammpsplugin.h, version.h,
# fix_neigh_history.h), so the rest come from Debian's own source package of the installed
# liblammps0, fetched from the Debian archive and checked against the checksum its .dsc gives.
# Idempotent. The headers go to build/lammps-sdk/include (or $1). With LAMMPS_SOURCE_TREE=DIR, the
# source tree itself (src/, lib/, cmake/) is also kept in DIR, to build a LAMMPS of the same
# version with the PLUGIN package (scripts/lammps_plugin_check.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
sdk=${1:-build/lammps-sdk}

packages=(liblammps0 liblammps-dev mpi-default-dev mpi-default-bin xz-utils curl)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "lammps_sdk: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The source version of the installed library, e.g. 20220106.git7586adbb6a+ds1-2 (+b2 rebuilds
# share their source).
version=$(dpkg-query -W -f='${source:Version}' liblammps0)
tree=${LAMMPS_SOURCE_TREE:-}
have() { [ -f "$1/.version" ] && [ "$(cat "$1/.version")" = "$version" ]; }
headers_ok=false tree_ok=true
have "$sdk/include" && headers_ok=true
if [ -n "$tree" ] && ! have "$tree"; then tree_ok=false; fi
if $headers_ok && $tree_ok; then
  echo "lammps_sdk: headers of lammps $version present in $sdk/include${tree:+, its source in $tree}"
  exit 0
fi
upstream=${version#*:}
upstream=${upstream%-*}
pool=${LAMMPS_SOURCE_POOL:-http://deb.debian.org/debian/pool/main/l/lammps}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "lammps_sdk: fetching the source package of lammps $version"
curl -fsS -o "$tmp/lammps.dsc" "$pool/lammps_${version}.dsc"
orig="lammps_${upstream}.orig.tar.xz"
sum=$(awk -v f="$orig" '/^Checksums-Sha256:/ {s = 1; next} /^[A-Z]/ {s = 0} s && $3 == f {print $1}' \
  "$tmp/lammps.dsc")
if [ -z "$sum" ]; then
  echo "lammps_sdk: $orig is not listed in lammps_${version}.dsc" >&2
  exit 1
fi
curl -fsS -o "$tmp/$orig" "$pool/$orig"
echo "$sum  $tmp/$orig" | sha256sum -c --quiet
if ! $headers_ok; then
  mkdir -p "$tmp/src"
  tar -xJf "$tmp/$orig" -C "$tmp/src" --wildcards '*/src/*.h' '*/src/fmt/*'
  rm -rf "$sdk/include"
  mkdir -p "$sdk"
  mv "$tmp"/src/*/src "$sdk/include"
  echo "$version" > "$sdk/include/.version"
  echo "lammps_sdk: headers of lammps $version in $sdk/include"
fi
if ! $tree_ok; then
  rm -rf "$tree"
  mkdir -p "$tree"
  tar -xJf "$tmp/$orig" -C "$tree" --strip-components=1 --wildcards '*/src/*' '*/lib/*' '*/cmake/*'
  echo "$version" > "$tree/.version"
  echo "lammps_sdk: the source of lammps $version in $tree"
fi
