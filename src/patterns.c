/*
 * patterns.c - sample positions, sharing and ownership.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * Every pattern is defined for a pixel with even i and even j and mirrored
 * (x -> 1-x for odd i, y -> 1-y for odd j) by the pixel's global parity.
 * The primary patterns only use points on pixel edges and corners, so the
 * mirrored copies meet: neighbours share those samples.
 *
 * FLIPTRI (Akenine-Moeller 2003), even/even pixel: top-edge midpoint
 * (0.5, 0), left-edge midpoint (0, 0.5), corner (1, 1).  For a 2x2 block
 * the four corner points coincide at the block centre; edge points sit on
 * the block's boundary:
 *
 *          +--T--+--T--+        T, B: H samples (edge rows y = 2k)
 *          |     |     |        L, R: V samples (edge cols x = 2k)
 *          L     C     R        C   : one shared centre
 *          |     |     |
 *          +-----+-----+        per 2x2 block: 1 C + 8 boundary samples
 *          |     |     |        shared by two blocks each
 *          L     C     R        = 5 per 4 pixels = 1.25 per pixel
 *          |     |     |
 *          +--B--+--B--+
 *
 * FLIPQUAD (Akenine-Moeller & Stroem 2003), even/even pixel: T = (a, 0),
 * R = (1, a), B = (1-a, 1), L = (0, 1-a).  Every pixel edge carries exactly
 * one sample, shared by the two pixels of the edge: 2 samples per pixel.
 *
 * Ownership (frame mode): a sample belongs to one pixel of the window, the
 * pixel below (H) / right of (V) / lower right of (C) the sample, clamped
 * into the window.  The tile holding that pixel traces it.
 */
#include "flipaa_impl.h"

#include <string.h>

static int clampi(int v, int lo, int hi)
{
	return v < lo ? lo : (v > hi ? hi : v);
}

int fa_row_indices(flipaa_primary primary, const fa_store *st, int x0, int j, int n, size_t *idx)
{
	fa_ref a[4], b[4];
	size_t at[4], step[2][4];
	int k = fa_pixel_refs(primary, x0, j, a), s, p, q;
	/* Every pattern is mirrored by the pixel's parity, so the step from
	 * pixel x to x + 1 in each slot's index depends only on x's parity:
	 * two steps found once give the row (unsigned arithmetic, as indices
	 * are). */
	for (s = 0; s < k; s++)
		at[s] = fa_store_index(st, &a[s]);
	for (q = 0; q < 2; q++) {
		fa_pixel_refs(primary, x0 + q, j, a);
		fa_pixel_refs(primary, x0 + q + 1, j, b);
		for (s = 0; s < k; s++)
			step[(x0 + q) & 1][s] = fa_store_index(st, &b[s]) - fa_store_index(st, &a[s]);
	}
	for (s = 0; s < k; s++) {
		size_t i = at[s], *out = idx + (size_t)s * n;
		const size_t even = step[0][s], odd = step[1][s];
		p = 0;
		if (n > 0 && (x0 & 1)) {
			out[p++] = i;
			i += odd;
		}
		/* from an even pixel on, two at a time */
		for (; p + 1 < n; p += 2) {
			out[p] = i;
			out[p + 1] = i + even;
			i += even + odd;
		}
		if (p < n)
			out[p] = i;
	}
	return k;
}

void fa_store_ranges(flipaa_primary primary, const flipaa_rect *pix, const flipaa_rect *halo, fa_store *st)
{
	int x0 = pix->x0, y0 = pix->y0, x1 = pix->x1, y1 = pix->y1;
	fa_class_range *h = &st->cls[FA_CLASS_H], *v = &st->cls[FA_CLASS_V], *c = &st->cls[FA_CLASS_C];
	if (primary == FLIPAA_PRIMARY_FLIPTRI) {
		h->line0 = (y0 + 1) >> 1; h->nlines = (y1 >> 1) - h->line0 + 1;
		h->pos0 = x0;             h->npos = x1 - x0;
		v->line0 = (x0 + 1) >> 1; v->nlines = (x1 >> 1) - v->line0 + 1;
		v->pos0 = y0;             v->npos = y1 - y0;
		c->line0 = y0 >> 1;       c->nlines = ((y1 - 1) >> 1) - c->line0 + 1;
		c->pos0 = x0 >> 1;        c->npos = ((x1 - 1) >> 1) - c->pos0 + 1;
	} else if (primary == FLIPAA_PRIMARY_CORNERS) {
		h->line0 = y0; h->nlines = y1 - y0 + 1; h->pos0 = x0; h->npos = x1 - x0 + 1;
		v->line0 = 0;  v->nlines = 0;           v->pos0 = 0;  v->npos = 0;
		c->line0 = 0;  c->nlines = 0;           c->pos0 = 0;  c->npos = 0;
	} else {
		h->line0 = y0; h->nlines = y1 - y0 + 1; h->pos0 = x0; h->npos = x1 - x0;
		v->line0 = x0; v->nlines = x1 - x0 + 1; v->pos0 = y0; v->npos = y1 - y0;
		c->line0 = 0;  c->nlines = 0;           c->pos0 = 0;  c->npos = 0;
	}
	if (halo) {
		/* one position more on each side, inside the image */
		int hp0 = clampi(x0 - 1, halo->x0, x0), hp1 = clampi(x1 + 1, x1, halo->x1);
		int vp0 = clampi(y0 - 1, halo->y0, y0), vp1 = clampi(y1 + 1, y1, halo->y1);
		h->pos0 = hp0; h->npos = hp1 - hp0;
		v->pos0 = vp0; v->npos = vp1 - vp0;
	}
	h->line_step = (size_t)h->npos; h->pos_step = 1;
	v->line_step = 1;               v->pos_step = (size_t)v->nlines;
	c->line_step = (size_t)c->npos; c->pos_step = 1;
	h->base = 0;
	v->base = h->base + (size_t)h->nlines * (size_t)h->npos;
	c->base = v->base + (size_t)v->nlines * (size_t)v->npos;
	st->count = c->base + (size_t)c->nlines * (size_t)c->npos;
}

void fa_sample_owner(flipaa_primary primary, const flipaa_rect *win, const fa_ref *r, int *ox, int *oy)
{
	int m = primary == FLIPAA_PRIMARY_FLIPTRI ? 2 : 1;
	switch (r->cls) {
	case FA_CLASS_H:
		/* clamped in both: a halo sample lies one position outside */
		*ox = clampi(r->pos, win->x0, win->x1 - 1);
		*oy = clampi(m * r->line, win->y0, win->y1 - 1);
		break;
	case FA_CLASS_V:
		*ox = clampi(m * r->line, win->x0, win->x1 - 1);
		*oy = clampi(r->pos, win->y0, win->y1 - 1);
		break;
	default:
		*ox = clampi(2 * r->pos, win->x0, win->x1 - 1);
		*oy = clampi(2 * r->line, win->y0, win->y1 - 1);
		break;
	}
}

/* The refinement patterns' points, [i & 1][j & 1] mirrored (x -> 1 - x for
 * odd i, y -> 1 - y for odd j): constants, so a refined pixel reads its
 * points instead of computing them (every value is exact in binary, so
 * folding them here gives the numbers the arithmetic gave).
 *
 * RGSS-4: the standard 4x rotated grid, x in {3, 7, 1, 5} / 8 and y in
 * {1, 3, 5, 7} / 8. */
#define FA_MIRROR(odd, c) ((odd) ? 1.0 - (c) : (c))
#define FA_RGSS_U(odd) { FA_MIRROR(odd, 0.375), FA_MIRROR(odd, 0.875), FA_MIRROR(odd, 0.125), FA_MIRROR(odd, 0.625) }
#define FA_RGSS_V(odd) { FA_MIRROR(odd, 0.125), FA_MIRROR(odd, 0.375), FA_MIRROR(odd, 0.625), FA_MIRROR(odd, 0.875) }
static const double rgss_u[2][4] = { FA_RGSS_U(0), FA_RGSS_U(1) };
static const double rgss_v[2][4] = { FA_RGSS_V(0), FA_RGSS_V(1) };

/* N-rooks-16: the standard 16x positions, in sixteenths (x and y are each a
 * permutation of 0..15).  We add half a cell (1/32) to both axes: as listed
 * the points average to 15/32, not 1/2, which would shift every refined
 * pixel by 1/32 px, and two of them lie on the pixel edge where FLIPTRI
 * already has samples ((0, 8/16) is FLIPTRI's left-edge point).
 *     x: 9, 7, 5, 12, 3, 10, 13, 11, 6, 8, 4, 2, 0, 15, 14, 1
 *     y: 9, 5, 10, 7, 6, 13, 11, 3, 14, 1, 2, 12, 8, 4, 15, 0 */
#define FA_NR(odd, c) FA_MIRROR(odd, ((c) + 0.5) / 16.0)
#define FA_NROOKS_U(o) { FA_NR(o, 9), FA_NR(o, 7), FA_NR(o, 5), FA_NR(o, 12), FA_NR(o, 3), FA_NR(o, 10), \
                         FA_NR(o, 13), FA_NR(o, 11), FA_NR(o, 6), FA_NR(o, 8), FA_NR(o, 4), FA_NR(o, 2), \
                         FA_NR(o, 0), FA_NR(o, 15), FA_NR(o, 14), FA_NR(o, 1) }
#define FA_NROOKS_V(o) { FA_NR(o, 9), FA_NR(o, 5), FA_NR(o, 10), FA_NR(o, 7), FA_NR(o, 6), FA_NR(o, 13), \
                         FA_NR(o, 11), FA_NR(o, 3), FA_NR(o, 14), FA_NR(o, 1), FA_NR(o, 2), FA_NR(o, 12), \
                         FA_NR(o, 8), FA_NR(o, 4), FA_NR(o, 15), FA_NR(o, 0) }
static const double nrooks_u[2][16] = { FA_NROOKS_U(0), FA_NROOKS_U(1) };
static const double nrooks_v[2][16] = { FA_NROOKS_V(0), FA_NROOKS_V(1) };

int fa_refine_points(flipaa_refine refine, int i, int j, const double **u, const double **v, double *stratum)
{
	if (refine == FLIPAA_REFINE_RGSS4) {
		*u = rgss_u[i & 1];
		*v = rgss_v[j & 1];
		*stratum = 0.25;
		return 4;
	}
	if (refine == FLIPAA_REFINE_NROOKS16) {
		*u = nrooks_u[i & 1];
		*v = nrooks_v[j & 1];
		*stratum = 1.0 / 16.0;
		return 16;
	}
	*u = *v = NULL;
	*stratum = 0.0;
	return 0;
}

/* Whether a stretch of positive length of the segment from (u0, v0) by
 * (du, dv) lies in the closed box [x0, x1] x [y0, y1] (Liang-Barsky
 * clipping): a segment that only touches a box at one point does not count,
 * one running along a box side does. */
static int segment_meets_box(double u0, double v0, double du, double dv,
                             double x0, double x1, double y0, double y1)
{
	double p[4] = { -du, du, -dv, dv };
	double q[4] = { u0 - x0, x1 - u0, v0 - y0, y1 - v0 };
	double t0 = 0.0, t1 = 1.0;
	int e;
	for (e = 0; e < 4; e++) {
		if (p[e] == 0.0) {
			if (q[e] < 0.0)
				return 0;      /* parallel to this side and outside it */
		} else {
			double t = q[e] / p[e];
			if (p[e] < 0.0) {
				if (t > t0) t0 = t;
			} else {
				if (t < t1) t1 = t;
			}
		}
	}
	return t0 < t1;
}

static int quadrant_of(double u, double v)
{
	return (u >= 0.5 ? 1 : 0) + (v >= 0.5 ? 2 : 0);
}

/* Of the points (u[s], v[s]), s < n, the first nearest to (x, y). */
static int nearest_slot(const double *u, const double *v, int n, double x, double y)
{
	double best = 1e9;
	int s, at = 0;
	for (s = 0; s < n; s++) {
		double d = (u[s] - x) * (u[s] - x) + (v[s] - y) * (v[s] - y);
		if (d < best) {
			best = d;
			at = s;
		}
	}
	return at;
}

void fa_quadrant_layout(const flipaa_config *cfg, int i_odd, int j_odd, fa_qlayout *out)
{
	double u[FA_QSLOTS], v[FA_QSLOTS], stratum;
	const double *ru, *rv;
	int k = 0, n1, n2, a, b, s;
	memset(out, 0, sizeof *out);
	k = flipaa_primary_points(cfg->primary, i_odd, j_odd, u, v);
	n1 = fa_refine_points(cfg->refine, i_odd, j_odd, &ru, &rv, &stratum);
	for (s = 0; s < n1; s++) {
		u[k + s] = ru[s];
		v[k + s] = rv[s];
		out->quad1[s] = (uint8_t)quadrant_of(ru[s], rv[s]);
	}
	n2 = fa_refine_points(cfg->escalate, i_odd, j_odd, &ru, &rv, &stratum);
	for (s = 0; s < n2; s++)
		out->quad2[s] = (uint8_t)quadrant_of(ru[s], rv[s]);
	/* the quadrants each short segment runs through: where two samples
	 * differ, an edge crosses the segment between them */
	for (a = 0; a < k + n1; a++) {
		for (b = a + 1; b < k + n1; b++) {
			double du = u[b] - u[a], dv = v[b] - v[a];
			unsigned m = 0;
			int q;
			if (du * du + dv * dv > FA_QPAIR_DIST * FA_QPAIR_DIST)
				continue;
			for (q = 0; q < 4; q++) {
				double x0 = (q & 1) ? 0.5 : 0.0, y0 = (q & 2) ? 0.5 : 0.0;
				if (segment_meets_box(u[a], v[a], du, dv, x0, x0 + 0.5, y0, y0 + 0.5))
					m |= 1u << q;
			}
			out->pair[out->npairs].a = (uint8_t)a;
			out->pair[out->npairs].b = (uint8_t)b;
			out->pair[out->npairs].mask = (uint8_t)m;
			out->npairs++;
		}
	}
	if (fa_halo_on(cfg)) {
		/* FLIPTRI's slot 0 is the H sample, slot 1 the V one; the halo
		 * lies one pixel along their lines (fa_pixel) */
		const double hu[4] = { u[0] - 1.0, u[0] + 1.0, u[1], u[1] };
		const double hv[4] = { v[0], v[0], v[1] - 1.0, v[1] + 1.0 };
		int h;
		for (h = 0; h < 4; h++) {
			out->halo_slot[h] = (uint8_t)nearest_slot(u, v, k + n1, hu[h], hv[h]);
			out->halo_prim[h] = (uint8_t)nearest_slot(u, v, k, hu[h], hv[h]);
			/* clamped into the pixel, it is the corner where its line
			 * (the pixel's border line) enters: the quadrant beside it */
			out->halo_corner[h] = (uint8_t)quadrant_of(hu[h] < 0.0 ? 0.0 : (hu[h] > 1.0 ? 1.0 : hu[h]),
			                                           hv[h] < 0.0 ? 0.0 : (hv[h] > 1.0 ? 1.0 : hv[h]));
		}
	}
}

int flipaa_primary_points(flipaa_primary primary, int i, int j, double u[4], double v[4])
{
	fa_ref refs[4];
	int n, s;
	if (!fa_primary_known(primary))
		return 0;
	if (i < 0 || j < 0 || i >= FLIPAA_MAX_DIM || j >= FLIPAA_MAX_DIM)
		return 0;
	n = fa_pixel_refs(primary, i, j, refs);
	for (s = 0; s < n; s++) {
		double x, y;
		fa_sample_position(primary, &refs[s], &x, &y);
		u[s] = x - i + 0.5;
		v[s] = y - j + 0.5;
	}
	return n;
}

int flipaa_refine_points(flipaa_refine refine, int i, int j, double u[16], double v[16])
{
	const double *pu, *pv;
	double stratum;
	int n, s;
	if (i < 0 || j < 0 || i >= FLIPAA_MAX_DIM || j >= FLIPAA_MAX_DIM)
		return 0;
	n = fa_refine_points(refine, i, j, &pu, &pv, &stratum);
	for (s = 0; s < n; s++) {
		u[s] = pu[s];
		v[s] = pv[s];
	}
	return n;
}

uint64_t flipaa_unique_primary_samples(flipaa_primary primary, const flipaa_rect *window)
{
	fa_store st;
	if (!window || window->x1 <= window->x0 || window->y1 <= window->y0)
		return 0;
	if (window->x0 < 0 || window->y0 < 0 || window->x1 > FLIPAA_MAX_DIM || window->y1 > FLIPAA_MAX_DIM)
		return 0;
	if (!fa_primary_known(primary))
		return 0;
	fa_store_ranges(primary, window, NULL, &st);
	return st.count;
}
