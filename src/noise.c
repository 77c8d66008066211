/*
 * noise.c - the noise test (FLIPAA_FLAG_NOISE): do a group of samples look
 * like one edge or like noise?
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * Supersampling averages noise (a jittered area light, crand, a texture
 * finer than the samples) down only as 1/sqrt(n), but an edge much faster:
 * rays are better spent on edges.  An edge crossing a small neighbourhood
 * leaves two levels: every sample has one side's colour or the other's, and
 * so does a thin line or a spot.  Noise, and smooth ramps, spread the samples
 * over the range between the two most different ones.  The test projects
 * each sample's encoded colour onto the difference of that pair (a and b,
 * the largest gradient) and counts the samples whose projection lies
 * strictly inside the middle half, between 1/4 and 3/4 of the way from b to
 * a; FA_NOISE_MIDDLE or more of them make the group noise-like.  A ramp
 * needs no more rays either: the mean of samples placed symmetrically about
 * the centre is its box integral already.
 *
 * Where it acts (each a small hook): detection (detect.c) tests the nine
 * samples of a 2x2 block that FLIPAA_FLAG_BLOCK2X2 would refine whole;
 * escalation (refine.c) the seven of a refined pixel (three primary, four
 * RGSS); the tree (refine_tree.c) the nine corners of four sibling cells.
 * The test is a function of the samples' encoded colours alone (exact
 * integers), and each group lies within one block or one pixel, so the
 * decisions it changes stay independent of tiling, threads and ISA.
 */
#include "flipaa_impl.h"

/* Samples in the middle half that make a group noise-like: one can be an
 * edge's own transition (a soft edge, a sample on an antialiased texture),
 * two are already unlikely for one clean edge. */
#define FA_NOISE_MIDDLE 2

int fa_noise_like(const fa_sample *const *s, int n)
{
	int64_t v[4], d = 0;
	uint32_t best = 0;
	int a = -1, b = -1, p, q, ch, middle = 0;
	for (p = 0; p < n; p++) {
		if (s[p]->bad)
			return 0;
		for (q = p + 1; q < n; q++) {
			uint32_t g = fa_gradient(s[p]->e, s[q]->e);
			if (g > best) {
				best = g;
				a = p;
				b = q;
			}
		}
	}
	if (a < 0)
		return 0; /* all equal: neither */
	for (ch = 0; ch < 4; ch++) {
		v[ch] = (int64_t)s[a]->e[ch] - (int64_t)s[b]->e[ch];
		d += v[ch] * v[ch];
	}
	for (p = 0; p < n; p++) {
		int64_t t = 0;
		for (ch = 0; ch < 4; ch++)
			t += ((int64_t)s[p]->e[ch] - (int64_t)s[b]->e[ch]) * v[ch];
		/* d / 4 < t < 3 d / 4 */
		if (4 * t > d && 4 * t < 3 * d)
			middle++;
	}
	return middle >= FA_NOISE_MIDDLE;
}

void fa_noise_blocks(const flipaa_frame *fr, const fa_store *st, const flipaa_rect *decide,
                     uint8_t *decision)
{
	int dw = decide->x1 - decide->x0, by, bx;
	for (by = decide->y0; by < decide->y1; by = (by | 1) + 1) {
		for (bx = decide->x0; bx < decide->x1; bx = (bx | 1) + 1) {
			int y2 = fa_imin(by | 1, decide->y1 - 1), x2 = fa_imin(bx | 1, decide->x1 - 1), yy, xx;
			size_t seen[16];
			fa_sample buf[16];
			const fa_sample *smp[16];
			int n = 0, s, t, k;
			uint8_t any = 0;
			for (yy = by; yy <= y2; yy++)
				for (xx = bx; xx <= x2; xx++)
					any |= decision[(size_t)(yy - decide->y0) * dw + (xx - decide->x0)] & FA_DECIDE_SELF;
			if (!any)
				continue;
			/* the block's samples, each once (the centre is every pixel's) */
			for (yy = by; yy <= y2; yy++)
				for (xx = bx; xx <= x2; xx++) {
					fa_ref refs[4];
					k = fa_pixel_refs(fr->cfg.primary, xx, yy, refs);
					for (s = 0; s < k; s++) {
						const size_t q = fa_store_index(st, &refs[s]);
						for (t = 0; t < n && seen[t] != q; t++)
							;
						if (t == n) {
							seen[n] = q;
							fa_expand_sample(fr, &buf[n], st, q);
							smp[n] = &buf[n];
							n++;
						}
					}
				}
			if (!fa_noise_like(smp, n))
				continue;
			/* only the pixels that exceed themselves stay refined */
			for (yy = by; yy <= y2; yy++)
				for (xx = bx; xx <= x2; xx++)
					decision[(size_t)(yy - decide->y0) * dw + (xx - decide->x0)] &=
						(uint8_t)~FA_DECIDE_BLOCK;
		}
	}
}
