#pragma once
// LU factorisation with partial pivoting of a small dense column-major n×n matrix, in place, and
// the solve with its factors; for double (the bdf Newton matrix, sim/cvodes_dense_lu.hpp) and
// std::complex<double> (radau's complex Newton matrix, sim/radau_integrator.hpp).
// The algorithm and operation order are those of SUNDIALS' denseGETRF / denseGETRS: column
// oriented, right-looking, the first largest pivot magnitude (|a| for real, |re| + |im| for
// complex, as LAPACK's izamax), rows swapped across the whole matrix. The inner loops run over
// contiguous memory, which the compiler vectorises. Nothing is allocated.

#include <cmath>
#include <complex>
#include <utility>

namespace eelab {

inline double lu_pivot_magnitude(double a) { return std::abs(a); }
inline double lu_pivot_magnitude(const std::complex<double>& a) { return std::abs(a.real()) + std::abs(a.imag()); }

// Factors a in place (unit lower triangle below the diagonal, upper triangle on and above it);
// piv[k] is the row swapped with row k. Returns 0, or k + 1 for a zero pivot in column k.
template <class T, class I>
I dense_lu_factor(T* a, I n, I* piv) {
  for (I k = 0; k < n; ++k) {
    T* ck = a + k * n;
    I p = k;
    double best = lu_pivot_magnitude(ck[k]);
    for (I i = k + 1; i < n; ++i)
      if (lu_pivot_magnitude(ck[i]) > best) best = lu_pivot_magnitude(ck[i]), p = i;
    piv[k] = p;
    if (ck[p] == T(0)) return k + 1;
    if (p != k)
      for (I j = 0; j < n; ++j) std::swap(a[j * n + k], a[j * n + p]);
    const T inv = T(1) / ck[k];
    for (I i = k + 1; i < n; ++i) ck[i] *= inv;
    for (I j = k + 1; j < n; ++j) {
      T* cj = a + j * n;
      const T f = cj[k];
      if (f != T(0))
        for (I i = k + 1; i < n; ++i) cj[i] -= f * ck[i];
    }
  }
  return 0;
}

// x ← A⁻¹ x with the factors of dense_lu_factor.
template <class T, class I>
void dense_lu_solve(const T* a, I n, const I* piv, T* x) {
  for (I k = 0; k < n; ++k)
    if (piv[k] != k) std::swap(x[k], x[piv[k]]);
  for (I k = 0; k + 1 < n; ++k) {  // unit lower triangle, column oriented
    const T* ck = a + k * n;
    const T xk = x[k];
    for (I i = k + 1; i < n; ++i) x[i] -= ck[i] * xk;
  }
  for (I k = n - 1; k > 0; --k) {  // upper triangle, column oriented
    const T* ck = a + k * n;
    x[k] /= ck[k];
    const T xk = x[k];
    for (I i = 0; i < k; ++i) x[i] -= ck[i] * xk;
  }
  x[0] /= a[0];
}

}  // namespace eelab
