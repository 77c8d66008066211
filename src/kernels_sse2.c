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

/* Pixels p .. p + 7: their largest and summed pair gradients over the
 * first three channels, and the transmit's where `four` (a constant after
 * inlining, so each form has its own loop) */
static inline void gradients8(const fa_grad_job *job, int p, int four)
{
	const int k = job->k, st = job->stride;
	const __m128i zero = _mm_setzero_si128();
	__m128i gmax_lo = zero, gmax_hi = zero, gsum_lo = zero, gsum_hi = zero;
	int a, b;
	for (a = 0; a < k; a++) {
		for (b = a + 1; b < k; b++) {
			const uint16_t *ea = job->e + (size_t)(a * 4) * st + p;
			const uint16_t *eb = job->e + (size_t)(b * 4) * st + p;
			__m128i a0 = _mm_loadu_si128((const __m128i *)(const void *)ea);
			__m128i a1 = _mm_loadu_si128((const __m128i *)(const void *)(ea + st));
			__m128i a2 = _mm_loadu_si128((const __m128i *)(const void *)(ea + 2 * st));
			__m128i b0 = _mm_loadu_si128((const __m128i *)(const void *)eb);
			__m128i b1 = _mm_loadu_si128((const __m128i *)(const void *)(eb + st));
			__m128i b2 = _mm_loadu_si128((const __m128i *)(const void *)(eb + 2 * st));
			__m128i d0 = absdiff_epu16(a0, b0), d1 = absdiff_epu16(a1, b1), d2 = absdiff_epu16(a2, b2);
			__m128i glo = _mm_add_epi32(_mm_add_epi32(_mm_unpacklo_epi16(d0, zero), _mm_unpacklo_epi16(d1, zero)),
			                            _mm_unpacklo_epi16(d2, zero));
			__m128i ghi = _mm_add_epi32(_mm_add_epi32(_mm_unpackhi_epi16(d0, zero), _mm_unpackhi_epi16(d1, zero)),
			                            _mm_unpackhi_epi16(d2, zero));
			if (four) {
				__m128i a3 = _mm_loadu_si128((const __m128i *)(const void *)(ea + 3 * st));
				__m128i b3 = _mm_loadu_si128((const __m128i *)(const void *)(eb + 3 * st));
				__m128i d3 = absdiff_epu16(a3, b3);
				glo = _mm_add_epi32(glo, _mm_unpacklo_epi16(d3, zero));
				ghi = _mm_add_epi32(ghi, _mm_unpackhi_epi16(d3, zero));
			}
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

void FA_SSE_SUFFIX(fa_gradients)(const fa_grad_job *job)
{
	const int n = job->n;
	int p = 0;
	if (job->nch == 3)
		for (; p + 8 <= n; p += 8)
			gradients8(job, p, 0);
	else
		for (; p + 8 <= n; p += 8)
			gradients8(job, p, 1);
	if (p < n) {
		fa_grad_job tail = *job;
		tail.n = n - p;
		tail.e = job->e + p;
		tail.gmax = job->gmax + p;
		tail.gsum = job->gsum + p;
		fa_gradients_scalar(&tail);
	}
}

/* The resolve of pixel p from the sum of its primaries' records (see
 * fa_resolve_job), lane 3 transmit. */
static inline void resolve_pixel(const fa_resolve_job *job, int p, __m128 sum)
{
	const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
	const __m128 rgb = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1));
	__m128 cnt, ok, v;
	sum = _mm_mul_ps(_mm_set1_ps(job->pw[p]), sum);
	sum = _mm_add_ps(sum, _mm_loadu_ps(job->rsum + (size_t)p * FA_CH));
	/* count 0 divides by 1 and is then masked to 0 */
	cnt = _mm_set1_ps(job->count[p]);
	ok = _mm_cmpgt_ps(cnt, zero);
	v = _mm_and_ps(ok, _mm_div_ps(sum, _mm_or_ps(_mm_and_ps(ok, cnt), _mm_andnot_ps(ok, one))));
	_mm_storeu_ps(job->out + (size_t)p * 5, _mm_and_ps(v, rgb));
	_mm_store_ss(job->out + (size_t)p * 5 + 4, _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 3, 3, 3)));
}

/* resolve_pixel for lane L of four pixels' pw, count > 0 and divisors: the
 * same operations, the broadcasts by shuffle from one load of four pixels
 * (stages-ir render_tile, flat: 81.4 -> 75.0 instructions a pixel) */
#define FA_LANE(v, L) _mm_shuffle_ps((v), (v), _MM_SHUFFLE(L, L, L, L))
#define FA_RESOLVE_LANE(job, p, L, sum, pw4, ok4, den4) \
	do { \
		const __m128 rgb_ = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1)); \
		__m128 s_ = _mm_add_ps(_mm_mul_ps(FA_LANE(pw4, L), (sum)), \
		                       _mm_loadu_ps((job)->rsum + (size_t)((p) + (L)) * FA_CH)); \
		__m128 v_ = _mm_and_ps(FA_LANE(ok4, L), _mm_div_ps(s_, FA_LANE(den4, L))); \
		_mm_storeu_ps((job)->out + (size_t)((p) + (L)) * 5, _mm_and_ps(v_, rgb_)); \
		_mm_store_ss((job)->out + (size_t)((p) + (L)) * 5 + 4, FA_LANE(v_, 3)); \
	} while (0)

void FA_SSE_SUFFIX(fa_resolve)(const fa_resolve_job *job)
{
	/* a pixel's four channels in one register: the records are loaded
	 * whole (rec 3: with the next record's first float, masked off after
	 * the sum as the scalar's 0 transmits), so any n runs here */
	const int n = job->n, k = job->k, rec = job->rec;
	const float *c = job->c;
	const __m128 rgb = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1));
	int p, s;
	if (job->idx && rec == 3 && k == 3) {
		/* FLIPTRI from the store, the common case */
		const size_t *i0 = job->idx, *i1 = i0 + n, *i2 = i1 + n;
		const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
		for (p = 0; p + 4 <= n; p += 4) {
			const __m128 pw4 = _mm_loadu_ps(job->pw + p), cnt4 = _mm_loadu_ps(job->count + p);
			const __m128 ok4 = _mm_cmpgt_ps(cnt4, zero);
			const __m128 den4 = _mm_or_ps(_mm_and_ps(ok4, cnt4), _mm_andnot_ps(ok4, one));
			__m128 s0 = _mm_add_ps(_mm_add_ps(_mm_loadu_ps(c + 3 * i0[p]), _mm_loadu_ps(c + 3 * i1[p])),
			                       _mm_loadu_ps(c + 3 * i2[p]));
			__m128 s1 = _mm_add_ps(_mm_add_ps(_mm_loadu_ps(c + 3 * i0[p + 1]), _mm_loadu_ps(c + 3 * i1[p + 1])),
			                       _mm_loadu_ps(c + 3 * i2[p + 1]));
			__m128 s2 = _mm_add_ps(_mm_add_ps(_mm_loadu_ps(c + 3 * i0[p + 2]), _mm_loadu_ps(c + 3 * i1[p + 2])),
			                       _mm_loadu_ps(c + 3 * i2[p + 2]));
			__m128 s3 = _mm_add_ps(_mm_add_ps(_mm_loadu_ps(c + 3 * i0[p + 3]), _mm_loadu_ps(c + 3 * i1[p + 3])),
			                       _mm_loadu_ps(c + 3 * i2[p + 3]));
			FA_RESOLVE_LANE(job, p, 0, _mm_and_ps(s0, rgb), pw4, ok4, den4);
			FA_RESOLVE_LANE(job, p, 1, _mm_and_ps(s1, rgb), pw4, ok4, den4);
			FA_RESOLVE_LANE(job, p, 2, _mm_and_ps(s2, rgb), pw4, ok4, den4);
			FA_RESOLVE_LANE(job, p, 3, _mm_and_ps(s3, rgb), pw4, ok4, den4);
		}
		for (; p < n; p++) {
			__m128 sum = _mm_add_ps(_mm_add_ps(_mm_loadu_ps(c + 3 * i0[p]), _mm_loadu_ps(c + 3 * i1[p])),
			                        _mm_loadu_ps(c + 3 * i2[p]));
			resolve_pixel(job, p, _mm_and_ps(sum, rgb));
		}
		return;
	}
	for (p = 0; p < n; p++) {
		__m128 sum = _mm_setzero_ps();
		for (s = 0; s < k; s++) {
			const size_t i = job->idx ? job->idx[(size_t)s * n + p] : (size_t)s * n + p;
			const __m128 x = _mm_loadu_ps(c + (size_t)rec * i);
			sum = s == 0 ? x : _mm_add_ps(sum, x);
		}
		resolve_pixel(job, p, rec == 4 ? sum : _mm_and_ps(sum, rgb));
	}
}
