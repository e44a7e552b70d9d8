# Shared by scripts/demo and scripts/test: install what is missing, configure, build.
# Sourced, not run.

# Debian packages the build and the tests need. Keep this list the single source.
OMNIPITCH_PACKAGES=(
  cmake g++ make ninja-build pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  catch2 libbenchmark-dev
  libopencv-dev libceres-dev zlib1g-dev libpng-dev libjpeg-dev
  libosmesa6-dev libegl-dev libegl-mesa0 libglm-dev libtinygltf-dev
  pocl-opencl-icd
)
# The sanitizer build and the fuzzers (./scripts/test --sanitize, scripts/fuzz): clang and
# its runtime (libFuzzer, ASan, UBSan).
OMNIPITCH_SANITIZER_PACKAGES=(clang-14 libclang-rt-14-dev)
# The one-node Slurm cluster of scripts/slurm-local.
OMNIPITCH_SLURM_PACKAGES=(slurm-wlm munge)

# The sanitizers' run-time options for the sanitizer build's tests and the fuzzers.
# intercept_tls_get_addr=0: clang 14's runtime (like every one up to LLVM 16) takes a
# dynamic TLS block that happens to start 16 bytes past a page for a glibc 2.19 block and
# reads a size and start from the two words before it; LeakSanitizer's tracer then scans
# that garbage range at exit and dies ("Tracer caught signal 11") after every assertion
# passed. Mesa's drivers hold dynamic TLS, so it struck tests that render, one in a few
# hundred at random (CI, twice). Without the interceptor no dynamic TLS block is scanned;
# the leak check of the heap and of every thread's stack and static TLS stays.
sanitizer_env() {
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS="suppressions=$PWD/.ci/lsan.supp:print_suppressions=0"
}

log() { printf '== %s\n' "$*" >&2; }

# Installs the packages of OMNIPITCH_PACKAGES that are not installed yet; nothing when all are.
ensure_packages() {
  local missing=() p
  for p in "${OMNIPITCH_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "missing packages (${missing[*]}) and no root to install them" >&2; exit 1; }
    sudo=(sudo)
  fi
  log "installing ${missing[*]}"
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# build_tree DIR CMAKE_ARGS...: configures DIR when it is new or its options changed,
# then builds it incrementally with two jobs. Ninja, not make: make builds a target only
# once the targets it links are built, so with one unity batch per library (most of them)
# one core waited while the other compiled; Ninja compiles a target's files as soon as the
# headers they include exist (the sanitizer build 5 min 52 s with make, 5 min 20 s here).
build_tree() {
  local dir=$1; shift
  set -- -G Ninja "$@"
  local stamp="$dir/.omnipitch-configure-args"
  local args="$*"
  if [ ! -f "$dir/CMakeCache.txt" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$args" ]; then
    log "configuring $dir ($args)"
    # --fresh: a new cache, as a cache keeps the compiler and options it was made with.
    cmake --fresh -S . -B "$dir" "$@" >/dev/null
    printf '%s' "$args" >"$stamp"
  fi
  log "building $dir"
  cmake --build "$dir" -j2
}
