#!/usr/bin/env bash
# shellcheck disable=SC2317  # cleanup and print_phases run from the EXIT trap
# The README's two commands on a fresh Debian 12 machine (issue 10), which this machine's own
# state cannot fake:
#   1. a minimal Debian 12 root: `debootstrap --variant=minbase bookworm` from the mirror in this
#      machine's apt sources (`apt-get indextargets`), plus bookworm-updates and bookworm-security;
#      this machine's apt configuration, resolv.conf and extra CA certificates are copied in;
#   2. a clean `git clone` of this repository's HEAD copied into it (tar: the checkout is untouched);
#   3. inside `unshare --mount --pid --fork` (proc, sysfs, /dev, a tmpfs on /tmp) and
#      `chroot … env -i`, exactly the README's commands: `scripts/test.sh` in full, then
#      `scripts/run.sh` in the background until GET /api/v1/health answers 200 and a
#      POST /api/v1/runs with {} is completed;
#   4. it prints how long each phase took. Every mount lives in the unshare's mount namespace and
#      vanishes when it exits; the trap kills it on every exit path and then removes the root.
# Caches (outside the repository, in $EELAB_FRESH_CACHE, default ${XDG_CACHE_HOME:-/var/cache}/eelab-fresh):
# a tar of a freshly made minbase root (remade after EELAB_FRESH_BASE_DAYS=7 days), the downloaded
# .deb files (bind-mounted on the root's /var/cache/apt/archives) and npm's download cache. Every
# package still installs from nothing in the root, each time.
# Needs root (debootstrap, chroot, mounts). The root shares this machine's network: the server
# binds 127.0.0.1:8080 here too. If that port is taken the script stops before building anything;
# EELAB_FRESH_PORT=N makes it run `scripts/run.sh --port N` instead.
# Other settings: EELAB_FRESH_WORK (where the root is made, default /var/tmp),
# EELAB_FRESH_TEST_TIMEOUT (s, default 4200), EELAB_FRESH_KEEP=1 (keep the root for a look).
set -euo pipefail
# All of it is one { … } block, which bash reads in full before it runs any of it: a checkout that
# changes under a running test (this file edited, a branch switched) cannot change what it does.
{
repo="$(cd "$(dirname "$0")/.." && pwd)"
cache="${EELAB_FRESH_CACHE:-${XDG_CACHE_HOME:-/var/cache}/eelab-fresh}"
port="${EELAB_FRESH_PORT:-8080}"
run_args=()
[ -n "${EELAB_FRESH_PORT:-}" ] && run_args=(--port "$EELAB_FRESH_PORT")
test_timeout="${EELAB_FRESH_TEST_TIMEOUT:-4200}"
start_timeout="${EELAB_FRESH_START_TIMEOUT:-900}"
run_timeout="${EELAB_FRESH_RUN_TIMEOUT:-300}"
suite=bookworm

say() { printf 'fresh-machine: %s\n' "$*"; }
die() { printf 'fresh-machine: FAILED: %s\n' "$*" >&2; exit 1; }

# --- phase timings ---------------------------------------------------------------------------
phase_names=() phase_secs=() phase_name="" phase_t0=0 t_start=$SECONDS
phase() {  # phase NAME: ends the running phase, starts NAME
  if [ -n "$phase_name" ]; then phase_names+=("$phase_name"); phase_secs+=($((SECONDS - phase_t0))); fi
  phase_name="$1" phase_t0=$SECONDS
  [ -n "$1" ] && say "== $1"
  return 0
}
print_phases() {
  phase ""
  say "phase timings:"
  local i
  for i in "${!phase_names[@]}"; do printf '  %-52s %6d s\n' "${phase_names[$i]}" "${phase_secs[$i]}"; done
  printf '  %-52s %6d s\n' "total" $((SECONDS - t_start))
}

# --- cleanup on every exit path ----------------------------------------------------------------
work="" ns_pid=""
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "$ns_pid" ] && kill -0 "$ns_pid" 2>/dev/null; then
    kill -KILL "$ns_pid" 2>/dev/null || true  # --kill-child: the namespace's init gets SIGKILL too
    wait "$ns_pid" 2>/dev/null || true
  fi
  if [ -n "$work" ] && [ -d "$work" ]; then
    if grep -qF " $work/" /proc/self/mountinfo; then
      say "WARNING: still mounted under $work, not removing it:" >&2
      grep -F " $work/" /proc/self/mountinfo >&2 || true
      rc=1
    elif [ "${EELAB_FRESH_KEEP:-0}" = 1 ]; then
      say "kept the root: $work/root"
    else
      rm -rf --one-file-system "$work"
    fi
  fi
  print_phases
  if [ "$rc" -eq 0 ]; then say "PASSED"; else say "FAILED (exit $rc)" >&2; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Prefixes each line with the seconds since the command started.
stamp() { local t0=$SECONDS line; while IFS= read -r line; do printf '  [%5ds] %s\n' $((SECONDS - t0)) "$line"; done; }

port_busy() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

# enter ROOT COMMAND: runs COMMAND (bash -c) in the root, in a new mount and PID namespace, with a
# clean environment; in the background, its PID in ns_pid.
enter() {
  local root="$1" cmd="$2"
  # shellcheck disable=SC2016
  unshare --mount --pid --fork --propagation private --kill-child -- bash -c '
    set -e
    root=$1 cache=$2
    mount -t proc proc "$root/proc"
    # Read-write, as on a real machine: tests/faults/ turns its own loop-mounted ext4 read-only
    # through /sys/fs/ext4/<loop>/trigger_fs_error (nothing else in the root writes to /sys).
    mount -t sysfs sysfs "$root/sys"
    mount --rbind /dev "$root/dev"
    mount -t tmpfs -o mode=1777 tmpfs "$root/tmp"
    mount --bind "$cache/debs" "$root/var/cache/apt/archives"
    mount --bind "$cache/npm" "$root/root/.npm"
    exec chroot "$root" /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      HOME=/root USER=root LOGNAME=root SHELL=/bin/bash LANG=C.UTF-8 TERM=dumb /bin/bash -c "$3"
  ' enter "$root" "$cache" "$cmd" > >(stamp) 2>&1 &
  ns_pid=$!
}

# --- 1. this machine's tools and apt sources ----------------------------------------------------
phase "host tools and mirror"
[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, chroot, mount namespaces)"
[ -f /etc/debian_version ] || die "needs a Debian host (debootstrap and the apt sources)"
host_missing=()
for t in debootstrap:debootstrap unshare:util-linux chroot:coreutils git:git curl:curl jq:jq; do
  command -v "${t%%:*}" >/dev/null || host_missing+=("${t#*:}")
done
if [ ${#host_missing[@]} -gt 0 ]; then
  say "installing on this machine: ${host_missing[*]}"
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${host_missing[@]}" >/dev/null
fi
# shellcheck disable=SC2016  # apt's own $(…) placeholders
targets="$(apt-get indextargets --format '$(REPO_URI) $(RELEASE) $(COMPONENT)' | sort -u)"
mirror="$(awk -v s="$suite" '$2 == s && $3 == "main" { print $1; exit }' <<<"$targets")"
security="$(awk -v s="$suite-security" '$2 == s && $3 == "main" { print $1; exit }' <<<"$targets")"
[ -n "$mirror" ] || die "no '$suite main' in this machine's apt sources (apt-get indextargets): no mirror to build the root from"
[ -n "$security" ] || die "no '$suite-security main' in this machine's apt sources (apt-get indextargets)"
say "mirror $mirror, security $security"
if port_busy "$port"; then
  die "127.0.0.1:$port is already in use on this machine, and the root shares its network; stop what listens there or set EELAB_FRESH_PORT=N (scripts/run.sh --port N)"
fi
commit="$(git -C "$repo" rev-parse HEAD)"
say "testing commit $commit of $repo"
if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
  say "note: uncommitted changes in $repo are not part of the test (a clean clone of HEAD is)"
fi

mkdir -p "$cache/debs/partial" "$cache/npm"
work="$(mktemp -d "${EELAB_FRESH_WORK:-/var/tmp}/eelab-fresh.XXXXXX")"
root="$work/root"
mkdir "$root"

# --- 2. the minbase root (or the cached tar of one) ---------------------------------------------
key="$(printf '%s %s minbase %s' "$mirror" "$suite" "$(dpkg-query -W -f='${Version}' debootstrap)" | sha256sum | cut -c1-16)"
base_tar="$cache/minbase-$suite-$key.tar"
if [ -f "$base_tar" ] && [ -n "$(find "$base_tar" -mtime -"${EELAB_FRESH_BASE_DAYS:-7}")" ]; then
  phase "base root (cached minbase tar)"
  tar --numeric-owner -xpf "$base_tar" -C "$root"
else
  phase "base root (debootstrap --variant=minbase $suite)"
  if ! unshare --mount --propagation private -- \
       debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$work/debootstrap.log" 2>&1; then
    tail -n 30 "$work/debootstrap.log" >&2
    die "debootstrap could not make a $suite root from $mirror (log above)"
  fi
  grep -qF " $root/" /proc/self/mountinfo && die "debootstrap left mounts under $root"
  tar --numeric-owner -cpf "$base_tar.tmp.$$" -C "$root" . && mv "$base_tar.tmp.$$" "$base_tar"
  say "cached the minbase root in $base_tar ($(du -sh "$base_tar" | cut -f1))"
fi
say "root: $(chroot "$root" dpkg-query -W -f='.\n' | wc -l) packages installed"

# --- 3. the machine's apt configuration in the root ---------------------------------------------
phase "configure the root"
signed=""
[ -f "$root/usr/share/keyrings/debian-archive-keyring.gpg" ] && signed="[signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] "
cat >"$root/etc/apt/sources.list" <<EOF
deb $signed$mirror $suite main
deb $signed$mirror $suite-updates main
deb $signed$security $suite-security main
EOF
cp -a /etc/apt/apt.conf.d/. "$root/etc/apt/apt.conf.d/"
rm -f "$root/etc/resolv.conf" && cp -L /etc/resolv.conf "$root/etc/resolv.conf"
mkdir -p "$root/usr/local/share/ca-certificates"
for crt in /usr/local/share/ca-certificates/*.crt; do [ -f "$crt" ] && cp "$crt" "$root/usr/local/share/ca-certificates/"; done
printf '#!/bin/sh\n# fresh-machine-test: no services start in the root\nexit 101\n' >"$root/usr/sbin/policy-rc.d"
chmod 755 "$root/usr/sbin/policy-rc.d"
# A throwaway root: dpkg need not fsync every file it unpacks (Debian's Docker images do the same);
# what is installed does not change.
printf 'force-unsafe-io\n' >"$root/etc/dpkg/dpkg.cfg.d/fresh-machine-test-unsafe-io"
[ -s "$root/etc/hosts" ] || printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost ip6-loopback\n' >"$root/etc/hosts"
mkdir -p "$root/root/.npm"

# --- 4. a clean clone of the repository --------------------------------------------------------
phase "clean git clone copied in"
git clone -q --no-checkout "$repo" "$work/clone"
git -C "$work/clone" checkout -q -B "$(git -C "$repo" rev-parse --abbrev-ref HEAD | sed 's/^HEAD$/fresh-test/')" "$commit"
mkdir "$root/root/eelab"
tar -C "$work/clone" -cf - . | tar -C "$root/root/eelab" -xf -
say "$(git -C "$work/clone" ls-files | wc -l) files at $(git -C "$work/clone" rev-parse --short=12 HEAD)"

# --- 5. README's test command ------------------------------------------------------------------
phase "scripts/test.sh (install, build, every test)"
enter "$root" 'cd /root/eelab && exec timeout --kill-after=30 '"$test_timeout"' scripts/test.sh'
rc=0; wait "$ns_pid" || rc=$?
ns_pid=""
[ "$rc" -eq 0 ] || die "scripts/test.sh exited with $rc in the fresh root"

# --- 6. README's run command ---------------------------------------------------------------------
phase "scripts/run.sh until /api/v1/health is 200"
port_busy "$port" && die "127.0.0.1:$port was taken while the tests ran; set EELAB_FRESH_PORT=N"
enter "$root" "cd /root/eelab && exec scripts/run.sh ${run_args[*]}"
base="http://127.0.0.1:$port"
deadline=$((SECONDS + start_timeout))
until [ "$(curl -s -o /dev/null -w '%{http_code}' --max-time 2 "$base/api/v1/health" || true)" = 200 ]; do
  kill -0 "$ns_pid" 2>/dev/null || die "scripts/run.sh exited before $base/api/v1/health answered 200"
  [ $SECONDS -lt $deadline ] || die "$base/api/v1/health did not answer 200 within $start_timeout s"
  sleep 1
done
say "GET /api/v1/health: 200 $(curl -s --max-time 5 "$base/api/v1/health")"

phase "POST /api/v1/runs {} until completed"
resp="$(curl -s --max-time 10 -w '\n%{http_code}' -X POST -H 'Content-Type: application/json' -d '{}' "$base/api/v1/runs")"
code="${resp##*$'\n'}" body="${resp%$'\n'*}"
[ "$code" = 201 ] || die "POST /api/v1/runs {} answered $code: $body"
id="$(jq -r '.id // empty' <<<"$body" 2>/dev/null || true)"
[ -n "$id" ] || die "no id in the answer to POST /api/v1/runs: $body"
say "POST /api/v1/runs {}: 201, run $id"
deadline=$((SECONDS + run_timeout))
while :; do
  run="$(curl -s --max-time 5 "$base/api/v1/runs/$id")"
  status="$(jq -r '.status // empty' <<<"$run" 2>/dev/null || true)"
  case "$status" in
    completed) break ;;
    queued | running | "") ;;
    *) die "run $id ended as '$status': $(head -c 400 <<<"$run")" ;;
  esac
  kill -0 "$ns_pid" 2>/dev/null || die "the server exited while run $id was $status"
  [ $SECONDS -lt $deadline ] || die "run $id still '$status' after $run_timeout s"
  sleep 1
done
say "GET /api/v1/runs/$id: completed, $(jq -c '{robot, time_s: .result.time_s, distance_m: .result.distance_m, energy_j: .result.energy_j, cot: .result.cot}' <<<"$run")"

phase "stop the server"
# The namespace's init (the server: run.sh execs it) is the unshare's child in another PID
# namespace; its other child is the process substitution that stamps the output.
init="" my_ns="$(readlink /proc/self/ns/pid)"
for c in $(cat "/proc/$ns_pid/task/$ns_pid/children" 2>/dev/null || true); do
  [ "$(readlink "/proc/$c/ns/pid" 2>/dev/null || echo "$my_ns")" != "$my_ns" ] && init="$c"
done
if [ -n "$init" ]; then kill -TERM "$init" 2>/dev/null || true; fi
for _ in $(seq 1 150); do kill -0 "$ns_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$ns_pid" 2>/dev/null; then
  say "the server did not stop within 15 s of SIGTERM; killing the namespace"
else
  rc=0; wait "$ns_pid" || rc=$?
  say "the server stopped on SIGTERM (exit $rc)"
fi
exit 0
}
