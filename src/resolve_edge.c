/*
 * resolve_edge.c - edge-directed reconstruction of a refined pixel
 * (FLIPAA_FLAG_EDGE).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * After Iourcha, Yang and Pomianowski, "A directionally adaptive edge
 * anti-aliasing filter" (HPG 2009): where a pixel's samples fit one
 * straight edge, estimate the edge and resolve the pixel from its coverage
 * rather than from the share of samples on each side, which a box filter of
 * n samples quantises to about 1/n.  The paper takes the edge's direction
 * from the gradients of a 3x3 pixel neighbourhood and integrates along it;
 * here the pixel's own samples (its primary samples on its border, its
 * refinement samples inside) give both, so the result depends on the pixel
 * alone and the image stays independent of tiling:
 *
 *   1. two levels: project every sample's encoded colour onto the
 *      difference of the two most different samples (as noise.c does);
 *      a sample in the middle half means noise, a ramp or a third colour,
 *      and the box filter stays; so does a colour outside [0, 1], which
 *      the encoding clamps (HDR white on bwstripe: -2.4 dB in POV-Ray), and
 *      a side seen only by samples on the pixel's border (an edge on the
 *      border itself: slow_ramp's horizon);
 *   2. the edge's normal: the least-squares linear fit of the side labels
 *      (+1 / -1) over the sample positions (Fisher's discriminant);
 *   3. the edge's place: halfway between the two sides' closest samples
 *      along that normal, provided the sides are separated along it (else
 *      the samples do not fit one straight edge: box filter);
 *   4. the pixel = coverage x side A's mean colour + (1 - coverage) x side
 *      B's, the coverage being the area of the pixel square on A's side of
 *      the line.
 */
#include "flipaa_impl.h"

#include <string.h>

/* Fewest samples the edge model is fitted to: the 7 of a pixel that did not
 * escalate (3 primary, 4 RGSS) fit one edge by chance on moire, where the
 * model then lost 0.44 dB (playback, checker_horizon); escalated pixels
 * have 11 or more. */
#define FA_EDGE_MIN_SAMPLES 8

#if !defined(__SSE2__)
/* r, g and b in [0, 1] (fit_candidates' test without SSE2) */
static int in_unit(const float c[FA_CH])
{
	return c[0] >= 0.0f && c[0] <= 1.0f && c[1] >= 0.0f && c[1] <= 1.0f && c[2] >= 0.0f && c[2] <= 1.0f;
}
#endif

/* Area of the part of the unit square where nu * u + nv * v > c. */
static double halfplane_area(double nu, double nv, double c)
{
	static const double cu[4] = { 0, 1, 1, 0 }, cv[4] = { 0, 0, 1, 1 };
	double pu[8], pv[8], area = 0.0;
	int n = 0, k;
	for (k = 0; k < 4; k++) {
		int l = (k + 1) & 3;
		double dk = nu * cu[k] + nv * cv[k] - c, dl = nu * cu[l] + nv * cv[l] - c;
		if (dk > 0) {
			pu[n] = cu[k];
			pv[n] = cv[k];
			n++;
		}
		if ((dk > 0) != (dl > 0)) {
			double t = dk / (dk - dl);
			pu[n] = cu[k] + t * (cu[l] - cu[k]);
			pv[n] = cv[k] + t * (cv[l] - cv[k]);
			n++;
		}
	}
	for (k = 0; k < n; k++) {
		int l = (k + 1) % n;
		area += pu[k] * pv[l] - pu[l] * pv[k];
	}
	return area > 0 ? 0.5 * area : -0.5 * area;
}

/* The L1 distance of two points is the largest of s . (x - y) over the 16
 * sign vectors s, and the signs of s and -s give the same pair, so the
 * largest distance of a set is the widest spread of one of the 8
 * projections with a + on channel 0: 8 n sums and compares instead of
 * n (n - 1) / 2 distances (a pixel that escalated has up to FA_EDGE_MAX
 * samples; the search of every pair cost about 4000 instructions a pixel
 * on Checkered_plane).  A pair at that distance has one end at the top and
 * the other at the bottom of some projection of the widest spread, so the
 * first such pair in (a, b) order is, over those projections, the least of
 * (min(top, bottom), max(top, bottom)) with top and bottom the first index
 * at each end. */
#if defined(__SSE2__)
/* A projection's new top or bottom in a lane takes the sample's index. */
static inline void track(__m128i pr, __m128i at, __m128i *hi, __m128i *ih, __m128i *lo, __m128i *il)
{
	__m128i up = _mm_cmpgt_epi32(pr, *hi), down = _mm_cmplt_epi32(pr, *lo);
	*hi = _mm_or_si128(_mm_and_si128(up, pr), _mm_andnot_si128(up, *hi));
	*ih = _mm_or_si128(_mm_and_si128(up, at), _mm_andnot_si128(up, *ih));
	*lo = _mm_or_si128(_mm_and_si128(down, pr), _mm_andnot_si128(down, *lo));
	*il = _mm_or_si128(_mm_and_si128(down, at), _mm_andnot_si128(down, *il));
}
#endif

/* fa_farthest_pair, told whether some e[3] is not 0 (t) */
static uint32_t farthest_pair(const fa_sample *const *s, int n, unsigned t, int *a, int *b)
{
	int32_t hi[8], lo[8];
	int ihi[8], ilo[8], p, k, nk, best_a = -1, best_b = -1;
	uint32_t best = 0;
#if defined(__SSE2__)
	{
		/* the 8 in two registers: (x + z, x - z, x + w, x - w) and the same
		 * with y; without transmit (every e[3] 0, so w = z) the 4 distinct
		 * ones in one, (x + z, x - z, y + z, y - z) */
		__m128i hi0 = _mm_setzero_si128(), hi1 = hi0, lo0 = hi0, lo1 = hi0, ih0 = hi0, ih1 = hi0, il0 = hi0, il1 = hi0;
		/* lane signs of e[1] and e[2] in (x + z, x - z, y + z, y - z) */
		const __m128i m1 = _mm_set_epi32(-1, -1, 0, 0), m2 = _mm_set_epi32(-1, 0, -1, 0);
		for (p = 0; p < n; p++) {
			const uint16_t *e = s[p]->e;
			const __m128i at = _mm_set1_epi32(p);
			__m128i pr0, pr1 = hi1;
			if (t) {
				const int32_t x = (int32_t)e[0] + e[1], y = (int32_t)e[0] - e[1];
				const int32_t z = (int32_t)e[2] + e[3], w = (int32_t)e[2] - e[3];
				const __m128i zw = _mm_set_epi32(-w, w, -z, z);
				pr0 = _mm_add_epi32(_mm_set1_epi32(x), zw);
				pr1 = _mm_add_epi32(_mm_set1_epi32(y), zw);
			} else {
				/* e[3] is 0: e[0] + (+-e[1]) + (+-e[2]) from the four
				 * channels widened in one register, not set lane by lane */
				const __m128i v = _mm_unpacklo_epi16(_mm_loadl_epi64((const __m128i *)(const void *)e),
				                                     _mm_setzero_si128());
				const __m128i b1 = _mm_shuffle_epi32(v, 0x55), b2 = _mm_shuffle_epi32(v, 0xaa);
				pr0 = _mm_add_epi32(_mm_shuffle_epi32(v, 0x00),
				                    _mm_add_epi32(_mm_sub_epi32(_mm_xor_si128(b1, m1), m1),
				                                  _mm_sub_epi32(_mm_xor_si128(b2, m2), m2)));
			}
			if (p == 0) {
				hi0 = lo0 = pr0;
				hi1 = lo1 = pr1;
				continue;
			}
			track(pr0, at, &hi0, &ih0, &lo0, &il0);
			if (t)
				track(pr1, at, &hi1, &ih1, &lo1, &il1);
		}
		/* without transmit lanes 0-3 are k = 0, 1, 4, 5, and k = 2, 3, 6, 7
		 * repeat them: the choice below, the best (gradient, a, b), is
		 * the same over the four */
		nk = t ? 8 : 4;
		_mm_storeu_si128((__m128i *)(void *)hi, hi0); _mm_storeu_si128((__m128i *)(void *)(hi + 4), hi1);
		_mm_storeu_si128((__m128i *)(void *)lo, lo0); _mm_storeu_si128((__m128i *)(void *)(lo + 4), lo1);
		_mm_storeu_si128((__m128i *)(void *)ihi, ih0); _mm_storeu_si128((__m128i *)(void *)(ihi + 4), ih1);
		_mm_storeu_si128((__m128i *)(void *)ilo, il0); _mm_storeu_si128((__m128i *)(void *)(ilo + 4), il1);
	}
#else
	(void)t;
	nk = 8;
	for (p = 0; p < n; p++) {
		const uint16_t *e = s[p]->e;
		const int32_t x = (int32_t)e[0] + e[1], y = (int32_t)e[0] - e[1];
		const int32_t z = (int32_t)e[2] + e[3], w = (int32_t)e[2] - e[3];
		const int32_t pr[8] = { x + z, x - z, x + w, x - w, y + z, y - z, y + w, y - w };
		for (k = 0; k < 8; k++) {
			if (p == 0 || pr[k] > hi[k]) {
				hi[k] = pr[k];
				ihi[k] = p;
			}
			if (p == 0 || pr[k] < lo[k]) {
				lo[k] = pr[k];
				ilo[k] = p;
			}
		}
	}
#endif
	for (k = 0; k < nk; k++) {
		const uint32_t g = (uint32_t)(hi[k] - lo[k]);
		const int pa = fa_imin(ihi[k], ilo[k]), pb = fa_imax(ihi[k], ilo[k]);
		if (g == 0 || g < best)
			continue;
		if (g > best || pa < best_a || (pa == best_a && pb < best_b)) {
			best = g;
			best_a = pa;
			best_b = pb;
		}
	}
	if (best > 0) {
		*a = best_a;
		*b = best_b;
	}
	return best;
}

uint32_t fa_farthest_pair(const fa_sample *const *s, int n, int *a, int *b)
{
	unsigned t = 0;
	int p;
	if (n <= 0)
		return 0;
	for (p = 0; p < n; p++)
		t |= s[p]->e[3];
	return farthest_pair(s, n, t, a, b);
}

/* What the model asks of every sample, in one pass over them: each is
 * finite with r, g, b in [0, 1] (the levels are seen in the encoding, which
 * clamps to [0, 1]: beyond it, HDR or negative colours, a side's colours
 * may differ however much, and its mean is no colour of the side), and two
 * encodings differ (all alike: no pair to split them, as farthest_pair
 * would find; on the 16-pixel checker nearly half the escalated pixels,
 * halo-refined beside an edge on their border).  *t gets the OR of the
 * e[3], farthest_pair's choice of projections. */
static int fit_candidates(const fa_edge_set *es, unsigned *t)
{
	const int n = es->n;
	uint64_t e0, differ = 0;
	unsigned tr = 0, bad = 0;
	int p, unit;
	memcpy(&e0, es->s[0]->e, sizeof e0);
#if defined(__SSE2__)
	{
		/* c >= 0 and c <= 1 per lane (false for NaN) in one AND of all
		 * samples; lane 3 (transmit) is left out of the test */
		const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
		__m128 ok = _mm_castsi128_ps(_mm_set1_epi32(-1));
		for (p = 0; p < n; p++) {
			const fa_sample *s = es->s[p];
			const __m128 c = _mm_loadu_ps(s->c);
			uint64_t e;
			memcpy(&e, s->e, sizeof e);
			ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpge_ps(c, zero), _mm_cmple_ps(c, one)));
			bad |= s->bad;
			differ |= e ^ e0;
			tr |= s->e[3];
		}
		unit = (_mm_movemask_ps(ok) & 7) == 7;
	}
#else
	unit = 1;
	for (p = 0; p < n; p++) {
		const fa_sample *s = es->s[p];
		uint64_t e;
		memcpy(&e, s->e, sizeof e);
		unit &= in_unit(s->c);
		bad |= s->bad;
		differ |= e ^ e0;
		tr |= s->e[3];
	}
#endif
	*t = tr;
	return unit && !bad && differ != 0;
}

int fa_edge_resolve(const fa_edge_set *es, float out[FA_CH])
{
	const int n = es->n;
	int64_t v[4], d = 0, tb = 0;
	int a = -1, b = -1, p, ch, na = 0;
	double side[FA_EDGE_MAX], suu = 0, suv = 0, svv = 0, su = 0, sv = 0, sy = 0, suy = 0, svy = 0;
	double m[3][3], r[3], det, nu, nv, lo_a = 0, hi_b = 0, cov;
	double ca[FA_CH] = { 0, 0, 0, 0 }, cb[FA_CH] = { 0, 0, 0, 0 };
	int have_a = 0, have_b = 0, inner[2] = { 0, 0 };
	unsigned transmits;   /* the OR of the samples' e[3] (fit_candidates) */
	if (n < FA_EDGE_MIN_SAMPLES)
		return 0;
	if (!fit_candidates(es, &transmits))
		return 0;
	if (farthest_pair(es->s, n, transmits, &a, &b) == 0)
		return 0;
	/* 1. two levels: t = (e_p - e_b) . v, as e_p . v - e_b . v (exact in 64
	 * bits: four products below 2^32 each) */
	for (ch = 0; ch < 4; ch++) {
		v[ch] = (int64_t)es->s[a]->e[ch] - (int64_t)es->s[b]->e[ch];
		d += v[ch] * v[ch];
		tb += (int64_t)es->s[b]->e[ch] * v[ch];
	}
	for (p = 0; p < n; p++) {
		const uint16_t *e = es->s[p]->e;
		const int64_t t = ((int64_t)e[0] * v[0] + (int64_t)e[1] * v[1] + (int64_t)e[2] * v[2] +
		                   (int64_t)e[3] * v[3]) - tb;
		if (4 * t > d && 4 * t < 3 * d)
			return 0;
		side[p] = 2 * t > d ? 1.0 : -1.0;
		na += side[p] > 0;
		if (es->u[p] > 0.0 && es->u[p] < 1.0 && es->v[p] > 0.0 && es->v[p] < 1.0)
			inner[side[p] > 0] = 1;
	}
	/* a side seen only on the pixel's border may be a neighbour's colour
	 * with the edge on the border itself, where no line can be placed */
	if (!inner[0] || !inner[1])
		return 0;
	/* 2. the normal: least squares of side ~ nu * u + nv * v + w */
	for (p = 0; p < n; p++) {
		double u = es->u[p] - 0.5, w = es->v[p] - 0.5, y = side[p];
		suu += u * u; suv += u * w; svv += w * w; su += u; sv += w;
		sy += y; suy += u * y; svy += w * y;
	}
	m[0][0] = suu; m[0][1] = suv; m[0][2] = su;
	m[1][0] = suv; m[1][1] = svv; m[1][2] = sv;
	m[2][0] = su;  m[2][1] = sv;  m[2][2] = (double)n;
	r[0] = suy; r[1] = svy; r[2] = sy;
	det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
	      m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
	      m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
	if (!(det > 1e-12 || det < -1e-12))
		return 0;
	nu = (r[0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
	      m[0][1] * (r[1] * m[2][2] - m[1][2] * r[2]) +
	      m[0][2] * (r[1] * m[2][1] - m[1][1] * r[2])) / det;
	nv = (m[0][0] * (r[1] * m[2][2] - m[1][2] * r[2]) -
	      r[0] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
	      m[0][2] * (m[1][0] * r[2] - r[1] * m[2][0])) / det;
	if (!(nu * nu + nv * nv > 1e-12))
		return 0;
	/* 3. the sides must be separated along the normal */
	for (p = 0; p < n; p++) {
		double t = nu * es->u[p] + nv * es->v[p];
		if (side[p] > 0) {
			if (!have_a || t < lo_a)
				lo_a = t;
			have_a = 1;
			for (ch = 0; ch < FA_CH; ch++)
				ca[ch] += es->s[p]->c[ch];
		} else {
			if (!have_b || t > hi_b)
				hi_b = t;
			have_b = 1;
			for (ch = 0; ch < FA_CH; ch++)
				cb[ch] += es->s[p]->c[ch];
		}
	}
	if (!have_a || !have_b || !(lo_a > hi_b))
		return 0;
	/* 4. coverage of side A */
	cov = halfplane_area(nu, nv, 0.5 * (lo_a + hi_b));
	for (ch = 0; ch < FA_CH; ch++)
		out[ch] = (float)(cov * ca[ch] / na + (1.0 - cov) * cb[ch] / (n - na));
	return 1;
}
