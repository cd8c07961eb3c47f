#!/usr/bin/env bash
# The Debian package as a user gets it: cpack builds hrik_<version>_amd64.deb
# from the build, mmdebstrap makes a fresh, minimal Debian 12 (bookworm) of its
# own from the archive this machine's apt uses (its source lists and Acquire
# settings, read here at run time), apt installs the package there with its
# dependencies, and check_installed.sh checks the result inside (the unit,
# the options file, the installed hrikd). Needs root (else exit 77: skipped)
# and mmdebstrap.
# Usage: run_package_check.sh BUILD_DIR OUT_DIR SOURCE_DIR VERSION
set -euo pipefail
build=$1 out=$2 src=$3 version=$4
here=$(cd "$(dirname "$0")" && pwd)
if [ "$(id -u)" -ne 0 ]; then
  echo "skipped: making a Debian with mmdebstrap --mode=root needs root"
  exit 77
fi
rm -rf "$out" && mkdir -p "$out"
start=$SECONDS

cpack --config "$build/CPackConfig.cmake" -B "$out/package" >"$out/cpack.log"
deb="$out/package/hrik_${version}_amd64.deb"
[ -f "$deb" ] || { echo "FAIL: cpack made no $deb"; cat "$out/cpack.log"; exit 1; }
echo "package: $(basename "$deb"), $(stat -c %s "$deb") bytes, built in $((SECONDS - start)) s"
dpkg-deb --field "$deb" Depends

# The archive apt on this machine uses: its source lists and the Acquire
# settings that reaching it may need.
eval "$(apt-config shell list Dir::Etc::sourcelist/f parts Dir::Etc::sourceparts/d)"
sources=()
[ -s "${list:-}" ] && sources+=("$list")
for f in "${parts:-/nonexistent}"/*.list "${parts:-/nonexistent}"/*.sources; do
  [ -f "$f" ] && sources+=("$f")
done
((${#sources[@]})) || { echo "FAIL: apt has no source list to take the archive from"; exit 1; }
aptopts=()
for key in Acquire::Check-Valid-Until Acquire::Check-Date Acquire::http::Proxy Acquire::https::Proxy; do
  eval "$(apt-config shell value "$key")"
  [ -n "${value:-}" ] && aptopts+=(--aptopt="$key \"$value\"")
  unset value
done

# Minimal: apt and what it needs, systemd for systemd-analyze, no
# documentation; the package's own dependencies come through apt.
if ! mmdebstrap --variant=apt --mode=root --include=systemd "${aptopts[@]}" \
  --dpkgopt='path-exclude=/usr/share/man/*' --dpkgopt='path-exclude=/usr/share/doc/*' \
  --dpkgopt='path-exclude=/usr/share/locale/*' \
  --customize-hook="\"$here/check_installed.sh\" \"\$1\" \"$deb\" \"$src/tools/in_private_network.sh\"" \
  bookworm "$out/root" "${sources[@]}" >"$out/mmdebstrap.log" 2>&1; then
  grep -v '^I: \|^Get:\|^Selecting\|^Preparing\|^Unpacking\|^Setting up' "$out/mmdebstrap.log" | tail -60
  echo "FAIL: the package check in a fresh Debian 12 (log: $out/mmdebstrap.log)"
  exit 1
fi
sed -n '/^check:/p' "$out/mmdebstrap.log"
rm -rf "$out/root"
echo "package check passed in $((SECONDS - start)) s"
