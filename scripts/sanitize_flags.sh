# The sanitized build's CMake flags, for scripts/test.sh --sanitize and
# scripts/fuzz.sh (sourced; both build in build-asan/ so CI builds it once):
# clang with ASan + UBSan and libFuzzer's coverage instrumentation; -O1 and
# line tables keep the build short and the stacks readable.
sanitize_flags=(-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only" -DROBOEMU_FUZZ=ON
  -DROBOEMU_BUILD_BENCH=OFF)
