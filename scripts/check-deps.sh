#!/usr/bin/env bash
# The guard of issue 10: every Debian package a configured and built tree used must be one that
# scripts/install-deps.sh installs, directly or as a dependency, or a fresh Debian 12 machine
# cannot build it. Run after a build (CI: after scripts/build.sh), on any machine:
#   scripts/check-deps.sh [BUILD_DIR]          (default ${BUILD_DIR:-build})
# What it looks at:
#   - CMakeCache.txt: every file path (compiler, tools, libraries) and, for each <Pkg>_DIR, the
#     CMake config files find_package() read there;
#   - the compiler's dependency files (*.o.d, from -MD; or `ninja -t deps`): every header;
#   - `ldd` of the eelab binary and of its PostgreSQL module (eelab-postgres.so, loaded for a
#     postgresql:// store; required when the build has EELAB_POSTGRES=ON): their shared libraries
#     (checked against EELAB_DEPS=runtime, the runtime image's list);
#   - the tools the scripts run: git (CMake), sqlite3 and chromium (tests), wrk (load scripts), node, npm.
# Each path goes through `dpkg -S` (its realpath when dpkg does not know the path itself: the
# alternatives, /usr-merge). It fails, naming the package and the paths, when a package is not in
# the closure of install-deps.sh's list over the installed packages' Depends and Pre-Depends
# (plus the Essential and Priority: required packages every Debian has), or when a path belongs
# to no package at all (installed by hand: a fresh machine does not have it).
set -euo pipefail
cd "$(dirname "$0")/.."
src="$PWD"
build="${1:-${BUILD_DIR:-build}}"
build="$(cd "$build" 2>/dev/null && pwd)" || { echo "check-deps: no build directory ${1:-${BUILD_DIR:-build}} (configure and build first)" >&2; exit 2; }
cache="$build/CMakeCache.txt"
[ -f "$cache" ] || { echo "check-deps: $cache is missing (configure first)" >&2; exit 2; }
command -v dpkg-query >/dev/null || { echo "check-deps: needs dpkg (a Debian machine)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# --- the paths the build used, each with where it came from ("path<TAB>origin") -----------------
outside() { case "$1" in /*) case "$1" in "$src"/* | "$build"/*) return 1 ;; esac; return 0 ;; *) return 1 ;; esac; }
: >"$tmp/used"
# CMakeCache.txt: KEY:TYPE=VALUE with absolute paths (lists split on ';').
while IFS= read -r line; do
  key="${line%%:*}" value="${line#*=}"
  IFS=';' read -ra vals <<<"$value"
  for v in "${vals[@]}"; do
    outside "$v" || continue
    if [ -f "$v" ]; then
      printf '%s\tCMakeCache.txt %s\n' "$v" "$key" >>"$tmp/used"
    elif [ -d "$v" ] && [[ "$key" == *_DIR ]]; then  # a find_package() config directory
      for f in "$v"/*[Cc]onfig.cmake; do  # Foo-config.cmake, FooConfig.cmake
        [ -f "$f" ] && printf '%s\tCMakeCache.txt %s\n' "$f" "$key" >>"$tmp/used"
      done
    fi
  done
done < <(grep -E '^[A-Za-z0-9_.+-]+:[A-Z]+=/' "$cache")
n_cache=$(wc -l <"$tmp/used")

# The compiler's dependency files.
if [ -f "$build/build.ninja" ]; then
  (cd "$build" && ninja -t deps) | awk '/^ +\// { print $1 }'
else
  find "$build" -name '*.o.d' -exec cat {} + | tr ' ' '\n' | sed -n 's/:$//; /^\//p'
fi | sort -u | while IFS= read -r f; do
  if outside "$f"; then printf '%s\theader\n' "$f"; fi  # (not `&&`: a last path inside would end the loop with 1)
done >"$tmp/headers"
n_headers=$(wc -l <"$tmp/headers")
[ "$n_headers" -gt 0 ] || { echo "check-deps: no compiler dependency files (*.o.d) in $build: build first" >&2; exit 2; }
cat "$tmp/headers" >>"$tmp/used"

# Tools the scripts and tests run.
for t in git sqlite3 chromium wrk node npm; do
  p="$(command -v "$t" 2>/dev/null || true)"
  if [ -z "$p" ]; then
    echo "check-deps: note: $t is not on PATH here (scripts/install-deps.sh installs it)" >&2
  elif grep -qs "eelab-node" "$p"; then
    :  # /usr/local/bin/node written by install-deps.sh (Node.js from the npm registry)
  else
    printf '%s\ttool %s\n' "$p" "$t" >>"$tmp/used"
  fi
done

# The shared libraries of eelab, of its programs eelab-serve and eelab-optimize and of its
# PostgreSQL module (the runtime list).
: >"$tmp/libs"
runtime_files=()
if [ -x "$build/eelab" ]; then
  runtime_files+=("$build/eelab")
  for program in eelab-serve eelab-optimize; do
    if [ ! -x "$build/$program" ]; then
      echo "check-deps: $build/$program is missing (build the eelab target)" >&2
      exit 2
    fi
    runtime_files+=("$build/$program")
  done
  if [ -f "$build/eelab-postgres.so" ]; then
    runtime_files+=("$build/eelab-postgres.so")
  elif grep -q '^EELAB_POSTGRES:BOOL=ON$' "$cache"; then
    echo "check-deps: $build/eelab-postgres.so is missing although EELAB_POSTGRES=ON (build the eelab target)" >&2
    exit 2
  fi
fi
for bin in "${runtime_files[@]}"; do
  ldd "$bin" | awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\// { print $1 }' | sort -u |
    while IFS= read -r f; do printf '%s\tldd %s\n' "$f" "${bin##*/}"; done >>"$tmp/libs"
done
sort -t$'\t' -u -k1,1 -o "$tmp/libs" "$tmp/libs"  # a library both need: once

# --- path -> package (dpkg -S; realpath and the /usr-merge twin for paths dpkg does not list) ---
dpkg_owner() {  # stdin: paths; stdout: path<TAB>"pkg1:arch, pkg2" for the paths dpkg knows
  xargs -r -d '\n' dpkg-query -S 2>/dev/null |
    awk '!/^diversion / { i = index($0, ": /"); print substr($0, i + 2) "\t" substr($0, 1, i - 1) }' || true
}
owners() {  # $1: path<TAB>origin lines; stdout: pkg<TAB>path<TAB>origin (pkg "-" when none)
  local in="$1"
  cut -f1 "$in" | sort -u | dpkg_owner >"$tmp/owned"
  # Paths dpkg does not list itself: their realpath (alternatives, symbolic links), the /usr-merge twin.
  awk -F'\t' 'NR == FNR { k[$1] = 1; next } !($1 in k) { print $1 }' "$tmp/owned" "$in" | sort -u |
    while IFS= read -r path; do
      for alt in "$(readlink -f "$path")" "${path#/usr}" "/usr$path"; do
        [ "$alt" = "$path" ] && continue
        o="$(printf '%s\n' "$alt" | dpkg_owner | head -n 1 | cut -f2)"
        if [ -n "$o" ]; then printf '%s\t%s\n' "$path" "$o" >>"$tmp/owned"; break; fi
      done
    done
  awk -F'\t' 'NR == FNR { own[$1] = $2; next }
    !($1 in own) { print "-\t" $1 "\t" $2; next }
    { n = split(own[$1], ps, /, */); for (i = 1; i <= n; i++) { p = ps[i]; sub(/:.*/, "", p); print p "\t" $1 "\t" $2 } }' \
    "$tmp/owned" "$in"
}

# --- the closure of a package list over the installed packages' dependencies --------------------
dpkg-query -W -f='${Package}\t${db:Status-Abbrev}\t${Essential}\t${Priority}\t${Provides}\t${Pre-Depends}, ${Depends}\n' >"$tmp/db"
closure() {  # args: root packages; stdout: every package they bring in (installed ones), sorted
  printf '%s\n' "$@" | awk -F'\t' '
    FNR == NR { roots[$1] = 1; next }
    $2 !~ /^ii/ { next }
    {
      inst[$1] = 1; deps[$1] = $6
      if ($3 == "yes" || $4 == "required") roots[$1] = 1
      n = split($5, pv, /, */)
      for (i = 1; i <= n; i++) { v = pv[i]; sub(/ .*/, "", v); sub(/:.*/, "", v); if (v != "") prov[v] = prov[v] " " $1 }
    }
    END {
      for (r in roots) if (r in inst) { q[++t] = r; seen[r] = 1 }
      for (h = 1; h <= t; h++) {
        ng = split(deps[q[h]], groups, /, */)
        for (g = 1; g <= ng; g++) {
          na = split(groups[g], alts, / *\| */)
          for (a = 1; a <= na; a++) {
            d = alts[a]; sub(/^ +/, "", d); sub(/[ (].*/, "", d); sub(/:.*/, "", d)
            if (d == "") continue
            cand = (d in inst) ? d : ""
            if (d in prov) cand = cand prov[d]
            nc = split(cand, cs, / +/)
            for (c = 1; c <= nc; c++) if (cs[c] != "" && !(cs[c] in seen)) { seen[cs[c]] = 1; q[++t] = cs[c] }
          }
        }
      }
      for (p in seen) print p
    }' - "$tmp/db" | sort -u
}

mapfile -t build_list < <(EELAB_DEPS=build scripts/install-deps.sh --list)
mapfile -t runtime_list < <(EELAB_DEPS=runtime scripts/install-deps.sh --list)
closure "${build_list[@]}" >"$tmp/allowed-build"
closure "${runtime_list[@]}" >"$tmp/allowed-runtime"

report() {  # report TITLE USED-FILE ALLOWED-FILE LIST-NAME; returns 1 when something is missing
  local title="$1" used="$2" allowed="$3" what="$4"
  owners "$used" >"$tmp/map"
  local npk
  npk=$(cut -f1 "$tmp/map" | grep -vx -- - | sort -u | wc -l)
  echo "check-deps: $title: $(cut -f1 "$used" | sort -u | wc -l) paths from $npk packages:"
  awk -F'\t' '$1 != "-" { n[$1]++; if (!($1 in ex)) ex[$1] = $2 " (" $3 ")" }
    END { for (p in n) printf "  %-28s %5d  e.g. %s\n", p, n[p], ex[p] }' "$tmp/map" | sort
  local bad=0
  awk -F'\t' 'NR == FNR { ok[$1] = 1; next } $1 != "-" && !($1 in ok)' "$allowed" "$tmp/map" >"$tmp/missing"
  awk -F'\t' '$1 == "-"' "$tmp/map" >"$tmp/unowned"
  if [ -s "$tmp/missing" ]; then
    bad=1
    echo "check-deps: MISSING from scripts/install-deps.sh ($what): these packages were used but are neither installed by it nor pulled in as a dependency:" >&2
    awk -F'\t' '{ n[$1]++; if (n[$1] <= 3) ex[$1] = ex[$1] "\n      " $2 "  (" $3 ")" }
      END { for (p in n) printf "  %s (%d paths)%s\n", p, n[p], ex[p] }' "$tmp/missing" >&2
    echo "  -> add $(cut -f1 "$tmp/missing" | sort -u | tr '\n' ' ')to $what in scripts/install-deps.sh" >&2
  fi
  if [ -s "$tmp/unowned" ]; then
    bad=1
    echo "check-deps: NOT FROM ANY DEBIAN PACKAGE (installed by hand? a fresh machine lacks them):" >&2
    awk -F'\t' 'NR <= 20 { printf "  %s  (%s)\n", $2, $3 }' "$tmp/unowned" >&2
  fi
  return $bad
}

rc=0
report "build ($n_cache from CMakeCache.txt, $n_headers headers, tools)" "$tmp/used" "$tmp/allowed-build" "the build list" || rc=1
if [ -s "$tmp/libs" ]; then
  report "runtime (ldd of ${runtime_files[*]})" "$tmp/libs" "$tmp/allowed-runtime" "runtime_pkgs (EELAB_DEPS=runtime)" || rc=1
else
  echo "check-deps: note: no $build/eelab, the runtime list was not checked" >&2
fi
if [ $rc -eq 0 ]; then
  echo "check-deps: OK: every package used is installed by scripts/install-deps.sh ($(wc -l <"$tmp/allowed-build") packages with dependencies; runtime $(wc -l <"$tmp/allowed-runtime"))"
else
  echo "check-deps: FAILED" >&2
fi
exit $rc
