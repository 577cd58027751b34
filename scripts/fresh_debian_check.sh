#!/usr/bin/env bash
# The README's two commands on a fresh Debian 12, as a new user runs them. Builds a debootstrap
# minbase bookworm root (only git and ca-certificates added) from this machine's own apt source,
# clones this repository's HEAD into it, and runs `bash scripts/main.sh` and `bash scripts/test.sh`
# there with CI=true (a skip for a missing tool fails). ../shared is not copied in, so the tests
# that need it skip; that is the only skip allowed. Slow (tens of minutes): not part of CI.
#
#   scripts/fresh_debian_check.sh [--root DIR] [--rebuild-base] [--keep] [--shared]
#
#   --root DIR       where the root is laid (default /var/tmp/hils-fresh-debian); DIR.base keeps
#                    the untouched debootstrap output so later runs start from a copy of it
#   --rebuild-base   debootstrap the base again
#   --keep           leave the used root in place afterwards (to look inside)
#   --shared         also copy ../shared in beside the clone, as CI has it
# Needs root. Output: DIR.log (the whole transcript); the last line is test.sh's count.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
root=/var/tmp/hils-fresh-debian
rebuild=0 keep=0 shared=0
while (($#)); do
  case "$1" in
    --root) root=${2:?--root needs a directory}; shift 2 ;;
    --rebuild-base) rebuild=1; shift ;;
    --keep) keep=1; shift ;;
    --shared) shared=1; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "fresh_debian_check: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ $(id -u) -eq 0 ]] || { echo "fresh_debian_check: run as root (debootstrap, chroot)" >&2; exit 1; }
base="$root.base"
log="$root.log"

# This machine's apt source: the first deb822 URIs line, else the first sources.list deb line.
mirror=$(sed -n 's/^URIs:[[:space:]]*\([^[:space:]]*\).*/\1/p' /etc/apt/sources.list.d/*.sources \
           2>/dev/null | head -1 || true)
if [[ -z "$mirror" ]]; then
  mirror=$(awk '$1 == "deb" {print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
fi
[[ -n "$mirror" ]] || { echo "fresh_debian_check: no apt source found in /etc/apt" >&2; exit 1; }

command -v debootstrap >/dev/null || {
  echo "fresh_debian_check: installing debootstrap" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q debootstrap >/dev/null
}

if ((rebuild)) || [[ ! -x "$base/bin/bash" ]]; then
  echo "fresh_debian_check: debootstrap minbase bookworm from $mirror into $base" >&2
  rm -rf "$base"
  debootstrap --variant=minbase --include=git,ca-certificates bookworm "$base" "$mirror" \
    >"$base.debootstrap.log" 2>&1 || { tail -20 "$base.debootstrap.log" >&2; exit 1; }
fi

mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[i]}" 2>/dev/null || true; done
  ((keep)) || rm -rf "$root"
}
trap cleanup EXIT
rm -rf "$root"
cp -a "$base" "$root"

# The same apt source as this machine (with its security suite), its resolver, and its extra
# trusted CA certificates, without which npm cannot reach the registry from inside.
cp /etc/resolv.conf "$root/etc/resolv.conf"
if compgen -G "/etc/apt/sources.list.d/*.sources" >/dev/null; then
  rm -f "$root/etc/apt/sources.list"
  cp /etc/apt/sources.list.d/*.sources "$root/etc/apt/sources.list.d/"
fi
if compgen -G "/usr/local/share/ca-certificates/*" >/dev/null; then
  cp -r /usr/local/share/ca-certificates/. "$root/usr/local/share/ca-certificates/"
  chroot "$root" update-ca-certificates >/dev/null
fi
for m in proc sys dev dev/pts; do
  mkdir -p "$root/$m"
  mount --bind "/$m" "$root/$m"
  mounted+=("$root/$m")
done
# slurmd (22.05) sets up its cgroup plugin even with proctrack/linuxproc and fails on an empty
# /sys/fs/cgroup, so the local Slurm test (scripts/slurm_local.sh) needs the cgroup tree too:
# recursively (cgroup v1 is one mount per controller), and rslave so that unmounting it here
# never propagates to the machine's own.
if mountpoint -q /sys/fs/cgroup; then
  mount --rbind /sys/fs/cgroup "$root/sys/fs/cgroup"
  mount --make-rslave "$root/sys/fs/cgroup"
  mounted+=("$root/sys/fs/cgroup")
fi

mkdir -p "$root/work"
git clone -q --no-local "$repo" "$root/work/ahc-hils"
git -C "$root/work/ahc-hils" checkout -q "$(git -C "$repo" rev-parse HEAD)"
if ((shared)); then
  [[ -d "$repo/../shared" ]] || { echo "fresh_debian_check: --shared: no $repo/../shared" >&2; exit 1; }
  cp -r "$repo/../shared" "$root/work/shared"
fi

echo "fresh_debian_check: $(git -C "$repo" rev-parse --short HEAD) in $root (log: $log)" >&2
set +e
chroot "$root" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb CI=true \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt \
  /bin/bash -c 'cd /work/ahc-hils && echo "== bash scripts/main.sh" && bash scripts/main.sh &&
                echo "== bash scripts/test.sh" && bash scripts/test.sh' >"$log" 2>&1
rc=$?
set -e
grep -E '^(== |ctest: |skipped|  skipped)|^(The following tests)|\(Failed\)|\*\*\*Failed|reduction' \
  "$log" | tail -40 >&2 || true
echo "fresh_debian_check: exit $rc (full transcript: $log)" >&2
exit "$rc"
