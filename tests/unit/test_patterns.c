/*
 * test_patterns.c - golden sample positions, sharing and unique counts.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "testutil.h"
#include "flipaa_impl.h"

/* Is (u, v) among the n points? (exact: all golden values are dyadic) */
static int has_point(int n, const double *u, const double *v, double pu, double pv)
{
	int s;
	for (s = 0; s < n; s++)
		if (u[s] == pu && v[s] == pv)
			return 1;
	return 0;
}

static void golden_positions(void)
{
	double u[16], v[16];
	const double a = FLIPAA_FLIPQUAD_A;
	/* FLIPTRI even/even: top-edge midpoint, left-edge midpoint, corner */
	CHECK(flipaa_primary_points(FLIPAA_PRIMARY_FLIPTRI, 0, 0, u, v) == 3);
	CHECK(has_point(3, u, v, 0.5, 0.0) && has_point(3, u, v, 0.0, 0.5) && has_point(3, u, v, 1.0, 1.0));
	/* odd i mirrors x, odd j mirrors y; global parity, so (5, 2) is odd/even */
	CHECK(flipaa_primary_points(FLIPAA_PRIMARY_FLIPTRI, 5, 2, u, v) == 3);
	CHECK(has_point(3, u, v, 0.5, 0.0) && has_point(3, u, v, 1.0, 0.5) && has_point(3, u, v, 0.0, 1.0));
	CHECK(flipaa_primary_points(FLIPAA_PRIMARY_FLIPTRI, 2, 7, u, v) == 3);
	CHECK(has_point(3, u, v, 0.5, 1.0) && has_point(3, u, v, 0.0, 0.5) && has_point(3, u, v, 1.0, 0.0));
	CHECK(flipaa_primary_points(FLIPAA_PRIMARY_FLIPTRI, 3, 3, u, v) == 3);
	CHECK(has_point(3, u, v, 0.5, 1.0) && has_point(3, u, v, 1.0, 0.5) && has_point(3, u, v, 0.0, 0.0));
	/* FLIPQUAD even/even: T = (a,0), R = (1,a), B = (1-a,1), L = (0,1-a) */
	CHECK(a == 0.25);
	CHECK(flipaa_primary_points(FLIPAA_PRIMARY_FLIPQUAD, 0, 0, u, v) == 4);
	CHECK(has_point(4, u, v, a, 0.0) && has_point(4, u, v, 1.0, a) &&
	      has_point(4, u, v, 1.0 - a, 1.0) && has_point(4, u, v, 0.0, 1.0 - a));
	CHECK(flipaa_primary_points(FLIPAA_PRIMARY_FLIPQUAD, 1, 1, u, v) == 4);
	CHECK(has_point(4, u, v, 1.0 - a, 1.0) && has_point(4, u, v, 0.0, 1.0 - a) &&
	      has_point(4, u, v, a, 0.0) && has_point(4, u, v, 1.0, a));
	/* CORNERS: the four corners at every parity, slot s of an even/even
	 * pixel mirrored (the slot of a row's lower corners is the next
	 * row's upper ones: detect.c keeps their encodings) */
	{
		static const int ij[4][2] = { { 0, 0 }, { 5, 2 }, { 2, 7 }, { 3, 3 } };
		int c, s;
		for (c = 0; c < 4; c++) {
			const int oi = ij[c][0] & 1, oj = ij[c][1] & 1;
			CHECK(flipaa_primary_points(FLIPAA_PRIMARY_CORNERS, ij[c][0], ij[c][1], u, v) == 4);
			for (s = 0; s < 4; s++)
				CHECK(u[s] == (double)((s & 1) ^ oi) && v[s] == (double)((s >> 1) ^ oj));
		}
	}
	/* RGSS-4, even/even and mirrored */
	CHECK(flipaa_refine_points(FLIPAA_REFINE_RGSS4, 0, 0, u, v) == 4);
	CHECK(has_point(4, u, v, 0.375, 0.125) && has_point(4, u, v, 0.875, 0.375) &&
	      has_point(4, u, v, 0.125, 0.625) && has_point(4, u, v, 0.625, 0.875));
	CHECK(flipaa_refine_points(FLIPAA_REFINE_RGSS4, 1, 0, u, v) == 4);
	CHECK(has_point(4, u, v, 0.625, 0.125) && has_point(4, u, v, 0.125, 0.375));
	/* N-rooks-16: the standard positions plus half a cell (see patterns.c) */
	CHECK(flipaa_refine_points(FLIPAA_REFINE_NROOKS16, 0, 0, u, v) == 16);
	CHECK(has_point(16, u, v, 0.5625 + 1.0 / 32, 0.5625 + 1.0 / 32));
	CHECK(has_point(16, u, v, 0.0 + 1.0 / 32, 0.5 + 1.0 / 32));
	CHECK(has_point(16, u, v, 0.0625 + 1.0 / 32, 0.0 + 1.0 / 32));
	{
		/* x and y are each a permutation of the 16 cells, mean exactly 1/2 */
		int s, seenx[16] = { 0 }, seeny[16] = { 0 };
		double mu = 0, mv = 0;
		for (s = 0; s < 16; s++) {
			seenx[(int)(u[s] * 16)]++;
			seeny[(int)(v[s] * 16)]++;
			mu += u[s];
			mv += v[s];
		}
		for (s = 0; s < 16; s++)
			CHECK(seenx[s] == 1 && seeny[s] == 1);
		CHECK(mu / 16 == 0.5 && mv / 16 == 0.5);
	}
	CHECK(flipaa_primary_points((flipaa_primary)7, 0, 0, u, v) == 0);
	CHECK(flipaa_refine_points(FLIPAA_REFINE_NONE, 0, 0, u, v) == 0);
}

static int cmp_i64(const void *a, const void *b)
{
	int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
	return x < y ? -1 : x > y;
}

/* Brute force: the number of distinct trace positions the window's pixels
 * use (positions are multiples of 1/4, so they are exact keys). */
static uint64_t distinct_positions(flipaa_primary prim, const flipaa_rect *w)
{
	size_t n = 0, cap = (size_t)(w->x1 - w->x0) * (size_t)(w->y1 - w->y0) * 4, q;
	int64_t *keys = malloc(cap * sizeof *keys);
	uint64_t distinct = 0;
	int i, j, s;
	for (j = w->y0; j < w->y1; j++)
		for (i = w->x0; i < w->x1; i++) {
			double u[4], v[4];
			int k = flipaa_primary_points(prim, i, j, u, v);
			for (s = 0; s < k; s++) {
				int64_t kx = (int64_t)llround((i - 0.5 + u[s]) * 4.0) + 8;
				int64_t ky = (int64_t)llround((j - 0.5 + v[s]) * 4.0) + 8;
				keys[n++] = kx * 1000003 + ky;
			}
		}
	qsort(keys, n, sizeof *keys, cmp_i64);
	for (q = 0; q < n; q++)
		if (q == 0 || keys[q] != keys[q - 1])
			distinct++;
	free(keys);
	return distinct;
}

static void unique_counts(void)
{
	int prim, w, h, x0, y0;
	for (prim = 0; prim <= FLIPAA_PRIMARY_CORNERS; prim++)
		for (h = 1; h <= 9; h++)
			for (w = 1; w <= 9; w++)
				for (y0 = 0; y0 < 2; y0++)
					for (x0 = 0; x0 < 2; x0++) {
						flipaa_rect r = { 3 + x0, 5 + y0, 3 + x0 + w, 5 + y0 + h };
						uint64_t got = flipaa_unique_primary_samples((flipaa_primary)prim, &r);
						uint64_t want = distinct_positions((flipaa_primary)prim, &r);
						if (got != want) {
							fprintf(stderr, "prim %d %dx%d at (%d,%d): %llu unique, brute force %llu\n",
							        prim, w, h, r.x0, r.y0, (unsigned long long)got, (unsigned long long)want);
							tu_failures++;
						}
					}
	{
		/* 1024x768: exactly 1.25 (2.0) per pixel plus one extra boundary
		 * line along the right and bottom edge */
		flipaa_rect r = { 0, 0, 1024, 768 };
		uint64_t tri = flipaa_unique_primary_samples(FLIPAA_PRIMARY_FLIPTRI, &r);
		uint64_t quad = flipaa_unique_primary_samples(FLIPAA_PRIMARY_FLIPQUAD, &r);
		uint64_t corners = flipaa_unique_primary_samples(FLIPAA_PRIMARY_CORNERS, &r);
		CHECK(tri == distinct_positions(FLIPAA_PRIMARY_FLIPTRI, &r));
		CHECK(quad == distinct_positions(FLIPAA_PRIMARY_FLIPQUAD, &r));
		CHECK(corners == distinct_positions(FLIPAA_PRIMARY_CORNERS, &r));
		CHECK(tri == 1024ull * 768 * 5 / 4 + 1024 + 768);
		CHECK(quad == 1024ull * 768 * 2 + 1024 + 768);
		CHECK(corners == 1025ull * 769);
		printf("1024x768: FLIPTRI %llu unique samples (%.4f/px), FLIPQUAD %llu (%.4f/px), CORNERS %llu (%.4f/px)\n",
		       (unsigned long long)tri, tri / (1024.0 * 768), (unsigned long long)quad, quad / (1024.0 * 768),
		       (unsigned long long)corners, corners / (1024.0 * 768));
	}
	{
		/* the interior of a large image: a 2x2 block adds exactly 5 (8) */
		flipaa_rect a = { 0, 0, 512, 512 }, b = { 0, 0, 514, 514 };
		uint64_t ta = flipaa_unique_primary_samples(FLIPAA_PRIMARY_FLIPTRI, &a);
		uint64_t tb = flipaa_unique_primary_samples(FLIPAA_PRIMARY_FLIPTRI, &b);
		CHECK(tb - ta == (514ull * 514 - 512ull * 512) * 5 / 4 + 4);
	}
}

/* Per-quadrant escalation traces the escalation samples of a quadrant as
 * one packet: RGSS-4 must put one and N-rooks-16 four samples strictly
 * inside each quadrant, for every parity. */
static void quadrant_shares(void)
{
	int par, s;
	for (par = 0; par < 4; par++) {
		double u[16], v[16];
		int n4[4] = { 0, 0, 0, 0 }, n16[4] = { 0, 0, 0, 0 };
		CHECK(flipaa_refine_points(FLIPAA_REFINE_RGSS4, par & 1, par >> 1, u, v) == 4);
		for (s = 0; s < 4; s++) {
			CHECK(u[s] != 0.5 && v[s] != 0.5);
			n4[(u[s] > 0.5) + 2 * (v[s] > 0.5)]++;
		}
		CHECK(flipaa_refine_points(FLIPAA_REFINE_NROOKS16, par & 1, par >> 1, u, v) == 16);
		for (s = 0; s < 16; s++) {
			CHECK(u[s] != 0.5 && v[s] != 0.5);
			n16[(u[s] > 0.5) + 2 * (v[s] > 0.5)]++;
		}
		for (s = 0; s < 4; s++)
			CHECK(n4[s] == 1 && n16[s] == 4);
	}
}

/* The patterns' points are quarters (FLIPAA_FLIPQUAD_A 0.25), so a
 * primary's position in its pixel is exact however far the pixel is from
 * the origin: the edge-directed resolve takes it from the pixel's parity
 * (flipaa_frame.prim_u) instead of x - (i - 0.5), and must get the same
 * number. */
static void parity_positions(void)
{
	static const int at[] = { 0, 1, 2, 3, 1022, 1023, 4093, 4094, 65535, 65536, 1048575, 1048576 };
	const int n = (int)(sizeof at / sizeof at[0]);
	int prim, a, b, s;
	for (prim = FLIPAA_PRIMARY_FLIPTRI; prim <= FLIPAA_PRIMARY_CORNERS; prim++)
		for (a = 0; a < n; a++)
			for (b = 0; b < n; b++) {
				const int i = at[a], j = at[b];
				fa_ref refs[4];
				double pu[4], pv[4];
				int k = fa_pixel_refs((flipaa_primary)prim, i, j, refs);
				CHECK(flipaa_primary_points((flipaa_primary)prim, i & 1, j & 1, pu, pv) == k);
				for (s = 0; s < k; s++) {
					double x, y;
					fa_sample_position((flipaa_primary)prim, &refs[s], &x, &y);
					CHECK(x - (i - 0.5) == pu[s] && y - (j - 0.5) == pv[s]);
				}
			}
}

/* The store's layout (patterns.c, fa_store_ranges): within a window every
 * primary sample has one index in [0, count), distinct samples distinct
 * ones, and fa_row_indices gives a row the indices fa_store_index gives its
 * pixels one by one, for any part of any row.  With a halo (FLIPTRI,
 * FLIPAA_FLAG_HALO) the same holds for the pixels' halo samples inside the
 * image, and the store holds nothing else. */
static void store_layout(void)
{
	int prim, w, h, x0, y0, halo;
	for (halo = 0; halo < 2; halo++)
	for (prim = 0; prim <= (halo ? FLIPAA_PRIMARY_FLIPTRI : FLIPAA_PRIMARY_CORNERS); prim++)
		for (h = 1; h <= 7; h++)
			for (w = 1; w <= 7; w++)
				for (y0 = 0; y0 < 2; y0++)
					for (x0 = 0; x0 < 2; x0++) {
						flipaa_rect r = { 3 + x0, 5 + y0, 3 + x0 + w, 5 + y0 + h };
						/* an image that ends at the window on the left and top
						 * for x0 = y0 = 0, one pixel beyond it otherwise */
						flipaa_rect image = { 3, 5, r.x1 + x0, r.y1 + y0 };
						fa_store st;
						fa_ref *seen, refs[8];
						unsigned char *hit;
						size_t idx[4 * 7], i;
						int i0, i1, j, p, s, k;
						fa_store_ranges((flipaa_primary)prim, &r, halo ? &image : NULL, &st);
						hit = calloc(st.count, 1);
						seen = calloc(st.count, sizeof *seen);
						if (!hit || !seen)
							exit(99);
						for (j = r.y0; j < r.y1; j++)
							for (p = r.x0; p < r.x1; p++) {
								k = fa_pixel_refs((flipaa_primary)prim, p, j, refs);
								if (halo) {
									/* left, right (H line), up, down (V line) */
									refs[3] = refs[0]; refs[3].pos = p - 1;
									refs[4] = refs[0]; refs[4].pos = p + 1;
									refs[5] = refs[1]; refs[5].pos = j - 1;
									refs[6] = refs[1]; refs[6].pos = j + 1;
									for (s = 3; s < 7; s++) {
										int v = refs[s].cls == FA_CLASS_H ? refs[s].pos >= image.x0 && refs[s].pos < image.x1
										                                  : refs[s].pos >= image.y0 && refs[s].pos < image.y1;
										if (v)
											refs[k++] = refs[s];
									}
								}
								for (s = 0; s < k; s++) {
									i = fa_store_index(&st, &refs[s]);
									CHECK(i < st.count);
									if (i >= st.count)
										continue;
									/* the same index: the same sample */
									CHECK(!hit[i] || (seen[i].cls == refs[s].cls &&
									      seen[i].line == refs[s].line && seen[i].pos == refs[s].pos));
									hit[i] = 1;
									seen[i] = refs[s];
								}
							}
						for (i = 0; i < st.count; i++)
							CHECK(hit[i]);
						free(hit);
						free(seen);
						for (j = r.y0; j < r.y1; j++)
							for (i0 = r.x0; i0 < r.x1; i0++)
								for (i1 = i0 + 1; i1 <= r.x1; i1++) {
									int n = i1 - i0;
									k = fa_row_indices((flipaa_primary)prim, &st, i0, j, n, idx);
									for (p = 0; p < n; p++) {
										CHECK(fa_pixel_refs((flipaa_primary)prim, i0 + p, j, refs) == k);
										for (s = 0; s < k; s++)
											CHECK(idx[(size_t)s * n + p] == fa_store_index(&st, &refs[s]));
									}
								}
					}
}

int main(void)
{
	store_layout();
	parity_positions();
	quadrant_shares();
	golden_positions();
	unique_counts();
	TU_DONE();
}
