# Sourced by scripts/check-sanitize.sh and scripts/fuzz.sh: the one configuration of the
# ASan + UBSan + libFuzzer-coverage folder both build in (the same flags, so neither makes the
# other rebuild), and Clang as the compiler of every hardening build.
export CC=clang-14 CXX=clang++-14
JOBS="${JOBS:-2}"
ASAN_DIR="${ASAN_DIR:-build-asan}"
SUPP="$PWD/scripts/sanitizers"

# UBSan without the four checks that stop Clang inlining and vectorising Eigen's small vectors
# (the renderer runs over 4x slower with them; docs/hardening.md): object-size and null, which
# ASan catches itself, and alignment and pointer-overflow.
UBSAN_SKIP="alignment,null,object-size,pointer-overflow"

configure_asan() {
  cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" -DSONAR_SANITIZE=address,undefined \
    -DSONAR_SANITIZE_SKIP="$UBSAN_SKIP" -DSONAR_BUILD_FUZZERS=ON >/dev/null
}
