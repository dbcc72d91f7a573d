#pragma once

// tissueResponse for two quadrature points of one layer in one pass of SSE2 (two lanes),
// for the Newton iterations' residual. Packed IEEE division and square root round exactly as
// the scalar ones, and every lane does tissueResponse's operations in its order, so each
// result equals tissueResponse's bit for bit (tests/core/tissue/tissue_test.cpp checks it).
// Why: per point the response needs three divisions and a square root, and the divider, not
// the arithmetic, bounds the residual; a packed division costs the divider what a scalar one
// does. Exponents other than α = ±1, 2 (pow), and targets without SSE2, take the scalar path.

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tissue/tissue.h"

namespace needlelab {

/// The response of one layer (μ in N/mm², α, t_ref, λ_min) at compressions c[0], c[1]: the
/// force q and the tangent −dq/dc of each, as tissueResponse gives them.
inline void tissueResponsePair(double mu_n_per_mm2, double alpha, double t_ref_mm, double lambda_min,
                               const double c_mm[2], double force_n_per_mm[2], double tangent[2]) {
#if defined(__SSE2__)
  if (alpha == 1.0 || alpha == -1.0 || alpha == 2.0) {
    const __m128d one = _mm_set1_pd(1.0);
    const __m128d c = _mm_loadu_pd(c_mm);
    const __m128d abs_c = _mm_andnot_pd(_mm_set1_pd(-0.0), c);
    const __m128d abs_c_t = _mm_div_pd(abs_c, _mm_set1_pd(t_ref_mm));  // |c|/t
    const __m128d lambda_raw = _mm_sub_pd(one, abs_c_t);
    const __m128d lmin = _mm_set1_pd(lambda_min);
    const __m128d clamped = _mm_cmplt_pd(lambda_raw, lmin);
    const __m128d lambda = _mm_or_pd(_mm_and_pd(clamped, lmin), _mm_andnot_pd(clamped, lambda_raw));
    // detail::ogdenPowers for the three exponents.
    __m128d p1;
    __m128d p2;
    if (alpha == 1.0) {
      p1 = one;
      p2 = _mm_div_pd(one, _mm_mul_pd(lambda, _mm_sqrt_pd(lambda)));
    } else if (alpha == -1.0) {
      p1 = _mm_div_pd(one, _mm_mul_pd(lambda, lambda));
      p2 = _mm_div_pd(one, _mm_sqrt_pd(lambda));
    } else {
      p1 = lambda;
      p2 = _mm_div_pd(one, _mm_mul_pd(lambda, lambda));
    }
    const __m128d half = _mm_set1_pd(0.5);
    const __m128d two_mu = _mm_set1_pd(2.0 * mu_n_per_mm2);
    // k = 2μ·(p1 + ½·p2)
    const __m128d k = _mm_mul_pd(two_mu, _mm_add_pd(p1, _mm_mul_pd(half, p2)));
    // q = −k·c
    _mm_storeu_pd(force_n_per_mm, _mm_mul_pd(_mm_xor_pd(k, _mm_set1_pd(-0.0)), c));
    // dk/dλ = 2μ·((α − 1)·p1 + ½·(−½α − 1)·p2)/λ, then k − |c|/t·dk/dλ where not clamped.
    const __m128d a1 = _mm_set1_pd(alpha - 1.0);
    const __m128d a2 = _mm_set1_pd(0.5 * (-0.5 * alpha - 1.0));
    const __m128d dk = _mm_div_pd(_mm_mul_pd(two_mu, _mm_add_pd(_mm_mul_pd(a1, p1), _mm_mul_pd(a2, p2))), lambda);
    const __m128d free_tangent = _mm_sub_pd(k, _mm_mul_pd(abs_c_t, dk));
    _mm_storeu_pd(tangent, _mm_or_pd(_mm_and_pd(clamped, k), _mm_andnot_pd(clamped, free_tangent)));
    return;
  }
#endif
  for (int i = 0; i < 2; ++i) {
    const TissueResponse t = tissueResponse(mu_n_per_mm2, alpha, t_ref_mm, lambda_min, c_mm[i]);
    force_n_per_mm[i] = t.force_n_per_mm;
    tangent[i] = t.tangent;
  }
}

}  // namespace needlelab
