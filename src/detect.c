/*
 * detect.c - detection: the pair-wise gradients of each pixel's primary
 * samples, and the decisions (which pixels get refined) of a rectangle.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

void fa_row_gradients(const flipaa_frame *fr, const fa_store *st, int x0, int j, fa_rowbuf *rb)
{
	fa_grad_job job;
	int p, k = 0, s, ch, n = rb->n;
	for (p = 0; p < n; p++) {
		fa_ref refs[4];
		uint8_t bad = 0;
		k = fa_pixel_refs(fr->cfg.primary, x0 + p, j, refs);
		for (s = 0; s < k; s++) {
			const fa_sample *smp = &st->s[fa_store_index(st, &refs[s])];
			for (ch = 0; ch < 4; ch++)
				rb->e[(s * 4 + ch) * n + p] = smp->e[ch];
			bad |= smp->bad;
		}
		rb->bad[p] = bad;
	}
	job.n = n;
	job.k = k;
	job.stride = n;
	job.e = rb->e;
	job.gmax = rb->gmax;
	job.gsum = rb->gsum;
	fr->k->gradients(&job);
}

/* FLIPAA_FLAG_BLOCK2X2: FA_DECIDE_BLOCK on every pixel of each aligned 2x2
 * block (whole inside `decide`, or cut by the image or window border) in
 * which some pixel has FA_DECIDE_SELF. */
static void decide_blocks(const flipaa_rect *decide, uint8_t *decision)
{
	int dw = decide->x1 - decide->x0, by, bx;
	for (by = decide->y0; by < decide->y1; by = (by | 1) + 1) {
		for (bx = decide->x0; bx < decide->x1; bx = (bx | 1) + 1) {
			int y2 = fa_imin(by | 1, decide->y1 - 1), x2 = fa_imin(bx | 1, decide->x1 - 1), yy, xx;
			uint8_t any = 0;
			for (yy = by; yy <= y2; yy++)
				for (xx = bx; xx <= x2; xx++)
					any |= decision[(size_t)(yy - decide->y0) * dw + (xx - decide->x0)] & FA_DECIDE_SELF;
			if (any)
				for (yy = by; yy <= y2; yy++)
					for (xx = bx; xx <= x2; xx++)
						decision[(size_t)(yy - decide->y0) * dw + (xx - decide->x0)] |= FA_DECIDE_BLOCK;
		}
	}
}

void fa_decide(const flipaa_frame *fr, const fa_store *st, const flipaa_rect *decide,
               const flipaa_rect *mean_of, fa_scratch *sc, uint64_t *gsum, uint64_t *gcount)
{
	const flipaa_config *cfg = &fr->cfg;
	int dw = decide->x1 - decide->x0, pairs = fa_primary_pairs(cfg->primary), j, p;
	fa_rowbuf *rb = &sc->rb;
	for (j = decide->y0; j < decide->y1; j++) {
		rb->n = dw;
		fa_row_gradients(fr, st, decide->x0, j, rb);
		for (p = 0; p < dw; p++) {
			int x = decide->x0 + p;
			sc->decision[(size_t)(j - decide->y0) * dw + p] =
				(rb->bad[p] || (uint64_t)rb->gmax[p] > fr->refine_above) ? FA_DECIDE_SELF : 0;
			if (mean_of && !rb->bad[p] && x >= mean_of->x0 && x < mean_of->x1 &&
			    j >= mean_of->y0 && j < mean_of->y1) {
				*gsum += rb->gsum[p];
				*gcount += (uint64_t)pairs;
			}
		}
	}
	if (cfg->flags & FLIPAA_FLAG_BLOCK2X2) {
		decide_blocks(decide, sc->decision);
		if (cfg->flags & FLIPAA_FLAG_NOISE)
			fa_noise_blocks(fr, st, decide, sc->decision);
	}
}
