# Shared by the scripts: where things live and how to talk. Sourced, never run.
# shellcheck shell=bash

WE_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WE_SYSTEMC_VERSION=2.3.4
WE_SYSTEMC_SHA256=83ef55e30cf18b02f9405c9252c86f3b34e0b96be051c0def9fc8e57a0653dfb
WE_CXX_STANDARD=17
WE_CACHE=${WARPENGINE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/warpengine-sim}
WE_JOBS=${WARPENGINE_JOBS:-$(nproc 2>/dev/null || echo 2)}

say() { printf '%s: %s\n' "${WE_SCRIPT:-warpengine}" "$*" >&2; }
die() { printf '%s: error: %s\n' "${WE_SCRIPT:-warpengine}" "$*" >&2; exit 1; }

# The compiler the build will use, as CMake will see it.
we_cxx() { printf '%s' "${CXX:-c++}"; }

# SystemC's coroutines for a preset: pthreads for the sanitizer preset (ASan follows real threads'
# stacks; QuickThreads' stack switches make it report false positives), QuickThreads otherwise.
# CMakePresets.json sets the same WE_SYSTEMC_COROUTINES; keep the two in step.
we_preset_coroutines() {
  case "${1:-default}" in asan) printf pthreads ;; *) printf qt ;; esac
}

# The cache key of a SystemC build: version, compiler id and version, C++ standard, and
# "-pthreads" for a build with POSIX-thread coroutines (argument: qt, the default, or pthreads).
# cmake/SystemCCache.cmake computes the same key; keep the two in step.
we_systemc_key() {
  local cxx id ver suffix=
  case "${1:-qt}" in qt) ;; pthreads) suffix=-pthreads ;; *) die "coroutines '$1': expected qt or pthreads" ;; esac
  cxx=$(we_cxx)
  command -v "$cxx" >/dev/null 2>&1 || die "no C++ compiler '$cxx' (set CXX, or install g++)"
  if "$cxx" --version 2>/dev/null | head -1 | grep -qi clang; then id=clang; else id=gnu; fi
  ver=$("$cxx" -dumpfullversion -dumpversion 2>/dev/null | head -1)
  printf 'systemc-%s-%s-%s-cxx%s%s' "$WE_SYSTEMC_VERSION" "$id" "$ver" "$WE_CXX_STANDARD" "$suffix"
}

# Where SystemC is: the user's prefix if given, else our cache (argument: the coroutines, as above).
we_systemc_prefix() {
  if [ -n "${WARPENGINE_SYSTEMC_PREFIX:-}" ]; then printf '%s' "$WARPENGINE_SYSTEMC_PREFIX"
  else printf '%s/%s' "$WE_CACHE" "$(we_systemc_key "${1:-qt}")"; fi
}

# Configure (once) and build a preset's tree (build/<preset>): every target, or only the ones given
# after the preset.
we_build() {
  local preset=${1:-default}
  [ $# -gt 0 ] && shift
  local dir="$WE_ROOT/build/$preset" only=()
  [ $# -gt 0 ] && only=(--target "$@")
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    say "configuring ($preset) in $dir"
    mkdir -p "$WE_ROOT/build"
    (cd "$WE_ROOT" && cmake --preset "$preset") >"$WE_ROOT/build/$preset.configure.log" 2>&1 \
      || { tail -20 "$WE_ROOT/build/$preset.configure.log" >&2; die "cmake configure failed (log: build/$preset.configure.log)"; }
  fi
  say "building ($preset, $WE_JOBS jobs)"
  cmake --build "$dir" -j "$WE_JOBS" "${only[@]}" >"$WE_ROOT/build/$preset.build.log" 2>&1 \
    || { grep -E 'error|Error' -A5 "$WE_ROOT/build/$preset.build.log" | head -40 >&2; die "build failed ($preset; log: build/$preset.build.log)"; }
}

# The simulator executable of a preset's tree.
we_sim() { printf '%s/build/%s/testbench/warpengine-sim' "$WE_ROOT" "${1:-default}"; }
