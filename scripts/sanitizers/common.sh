# Sourced by scripts/check-sanitize.sh and scripts/fuzz.sh: the one configuration of the
# ASan + UBSan + libFuzzer-coverage folder both build in (the same flags, so neither makes the
# other rebuild), and Clang as the compiler of every hardening build.
export CC=clang-14 CXX=clang++-14
JOBS="${JOBS:-2}"
ASAN_DIR="${ASAN_DIR:-build-asan}"
SUPP="$PWD/scripts/sanitizers"

configure_asan() {
  cmake -S . -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSONAR_SANITIZE=address,undefined \
    -DSONAR_BUILD_FUZZERS=ON >/dev/null
}
