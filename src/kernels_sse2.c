/*
 * kernels_sse2.c - SSE2 twins of kernels_scalar.c (bit-identical results).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * Compiled with -msse2 only.  Gradients work on 8 pixels at a time in
 * 16-bit lanes (|a-b| of unsigned values is exact with saturating
 * subtraction) and are widened to 32 bits before they are summed.  The
 * resolve adds in the scalar order.
 */
#include "flipaa_impl.h"

#include <emmintrin.h>

#ifndef FA_SSE_SUFFIX
#define FA_SSE_SUFFIX(name) name##_sse2
#endif

static inline __m128i absdiff_epu16(__m128i a, __m128i b)
{
	return _mm_or_si128(_mm_subs_epu16(a, b), _mm_subs_epu16(b, a));
}

static inline __m128i max_epu32(__m128i a, __m128i b)
{
#ifdef FA_HAVE_SSE41
	return _mm_max_epu32(a, b);
#else
	const __m128i bias = _mm_set1_epi32((int)0x80000000u);
	__m128i gt = _mm_cmpgt_epi32(_mm_xor_si128(a, bias), _mm_xor_si128(b, bias));
	return _mm_or_si128(_mm_and_si128(gt, a), _mm_andnot_si128(gt, b));
#endif
}

void FA_SSE_SUFFIX(fa_gradients)(const fa_grad_job *job)
{
	const int n = job->n, k = job->k, st = job->stride;
	const __m128i zero = _mm_setzero_si128();
	int p = 0;
	for (; p + 8 <= n; p += 8) {
		__m128i gmax_lo = zero, gmax_hi = zero, gsum_lo = zero, gsum_hi = zero;
		int a, b;
		for (a = 0; a < k; a++) {
			for (b = a + 1; b < k; b++) {
				const uint16_t *ea = job->e + (size_t)(a * 4) * st + p;
				const uint16_t *eb = job->e + (size_t)(b * 4) * st + p;
				__m128i a0 = _mm_loadu_si128((const __m128i *)(const void *)ea);
				__m128i a1 = _mm_loadu_si128((const __m128i *)(const void *)(ea + st));
				__m128i a2 = _mm_loadu_si128((const __m128i *)(const void *)(ea + 2 * st));
				__m128i a3 = _mm_loadu_si128((const __m128i *)(const void *)(ea + 3 * st));
				__m128i b0 = _mm_loadu_si128((const __m128i *)(const void *)eb);
				__m128i b1 = _mm_loadu_si128((const __m128i *)(const void *)(eb + st));
				__m128i b2 = _mm_loadu_si128((const __m128i *)(const void *)(eb + 2 * st));
				__m128i b3 = _mm_loadu_si128((const __m128i *)(const void *)(eb + 3 * st));
				__m128i d0 = absdiff_epu16(a0, b0), d1 = absdiff_epu16(a1, b1);
				__m128i d2 = absdiff_epu16(a2, b2), d3 = absdiff_epu16(a3, b3);
				__m128i glo = _mm_add_epi32(_mm_add_epi32(_mm_unpacklo_epi16(d0, zero), _mm_unpacklo_epi16(d1, zero)),
				                            _mm_add_epi32(_mm_unpacklo_epi16(d2, zero), _mm_unpacklo_epi16(d3, zero)));
				__m128i ghi = _mm_add_epi32(_mm_add_epi32(_mm_unpackhi_epi16(d0, zero), _mm_unpackhi_epi16(d1, zero)),
				                            _mm_add_epi32(_mm_unpackhi_epi16(d2, zero), _mm_unpackhi_epi16(d3, zero)));
				gsum_lo = _mm_add_epi32(gsum_lo, glo);
				gsum_hi = _mm_add_epi32(gsum_hi, ghi);
				gmax_lo = max_epu32(gmax_lo, glo);
				gmax_hi = max_epu32(gmax_hi, ghi);
			}
		}
		_mm_storeu_si128((__m128i *)(void *)(job->gmax + p), gmax_lo);
		_mm_storeu_si128((__m128i *)(void *)(job->gmax + p + 4), gmax_hi);
		_mm_storeu_si128((__m128i *)(void *)(job->gsum + p), gsum_lo);
		_mm_storeu_si128((__m128i *)(void *)(job->gsum + p + 4), gsum_hi);
	}
	if (p < n) {
		fa_grad_job tail = *job;
		tail.n = n - p;
		tail.e = job->e + p;
		tail.gmax = job->gmax + p;
		tail.gsum = job->gsum + p;
		fa_gradients_scalar(&tail);
	}
}

void FA_SSE_SUFFIX(fa_resolve)(const fa_resolve_job *job)
{
	const int n = job->n, k = job->k, st = job->stride;
	const __m128 zero = _mm_setzero_ps();
	int p = 0;
	for (; p + 4 <= n; p += 4) {
		__m128 cnt = _mm_loadu_ps(job->count + p);
		__m128 ok = _mm_cmpgt_ps(cnt, zero);
		__m128 pw = _mm_loadu_ps(job->pw + p);
		float res[FA_CH][4];
		int ch, s, l;
		for (ch = 0; ch < FA_CH; ch++) {
			__m128 sum = _mm_loadu_ps(job->c + (size_t)ch * st + p);
			for (s = 1; s < k; s++)
				sum = _mm_add_ps(sum, _mm_loadu_ps(job->c + (size_t)(s * FA_CH + ch) * st + p));
			sum = _mm_mul_ps(pw, sum);
			sum = _mm_add_ps(sum, _mm_loadu_ps(job->rsum + (size_t)ch * st + p));
			/* lanes with count 0 divide by 1 and are then masked to 0 */
			_mm_storeu_ps(res[ch], _mm_and_ps(ok, _mm_div_ps(sum, _mm_or_ps(_mm_and_ps(ok, cnt),
			                                                   _mm_andnot_ps(ok, _mm_set1_ps(1.0f))))));
		}
		for (l = 0; l < 4; l++) {
			float *o = job->out + (size_t)(p + l) * FA_CH;
			for (ch = 0; ch < FA_CH; ch++)
				o[ch] = res[ch][l];
		}
	}
	if (p < n) {
		fa_resolve_job tail = *job;
		tail.n = n - p;
		tail.c = job->c + p;
		tail.rsum = job->rsum + p;
		tail.count = job->count + p;
		tail.pw = job->pw + p;
		tail.out = job->out + (size_t)p * FA_CH;
		fa_resolve_scalar(&tail);
	}
}
