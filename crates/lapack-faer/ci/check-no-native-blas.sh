#!/usr/bin/env bash
# Checks that the workspace uses no native BLAS/LAPACK: no provider crate in the dependency
# graph, no such shared library in the clarabel SDP test binary, and the eight symbols defined
# by s2c-lapack-faer inside it. Run from the workspace root: bash crates/lapack-faer/ci/check-no-native-blas.sh
set -euo pipefail
# 1. No native BLAS/LAPACK provider crate anywhere in the normal dependency graph.
tree=$(cargo tree -e normal --workspace --prefix none)
if grep -E '^(openblas-src|netlib-src|intel-mkl-src|accelerate-src|blis-src|r-src) ' <<<"$tree"; then
  echo "native BLAS/LAPACK provider crate in the dependency graph" >&2; exit 1
fi
# 2. The clarabel SDP test binary links no BLAS/LAPACK/Fortran shared library.
bin=$(cargo test -p s2c-lapack-faer --test clarabel_sdp --no-run --message-format=json 2>/dev/null \
      | grep -o '"executable":"[^"]*"' | cut -d'"' -f4 | tail -n1)
test -x "$bin"
libs=$(ldd "$bin")
if grep -Ei 'blas|lapack|gfortran|mkl' <<<"$libs"; then
  echo "native BLAS/LAPACK linked into $bin" >&2; exit 1
fi
# 3. Our symbols are defined in it (not left for the dynamic loader).
syms=$(nm "$bin")
for s in dgemm_ dsyrk_ dsyr2k_ dpotrf_ dpotrs_ dsyevr_ dgesdd_ dgesvd_; do
  grep -q " T $s\$" <<<"$syms" || { echo "$s not defined in $bin" >&2; exit 1; }
done
echo "no native BLAS/LAPACK: ok"
