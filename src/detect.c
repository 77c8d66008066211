/*
 * detect.c - detection: the pair-wise gradients of each pixel's primary
 * samples, and the decisions (which pixels get refined) of a rectangle.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

#include <stdint.h>
#include <string.h>

/* Slot s of this row reads the samples slot t of the row before read (an H
 * line shared by two rows, a FLIPTRI centre line): returns t, whose
 * encodings are in rb already, or -1. */
static int kept_slot(const fa_rowbuf *rb, const fa_store *st, int x0, int k, int s)
{
	int t, n = rb->n;
	if (rb->prev_k != k || rb->prev_st != st || rb->prev_x0 != x0 || rb->prev_n != n)
		return -1;
	for (t = 0; t < k; t++)
		if (!memcmp(rb->idx + (size_t)s * n, rb->idx_prev + (size_t)t * n, (size_t)n * sizeof(size_t)))
			return t;
	return -1;
}

/* Encode one slot's samples; neighbours that share a sample (runs of one
 * index) take its encoding once. */
static void encode_slot(const flipaa_frame *fr, const fa_store *st, const size_t *idx, int n, uint16_t *e,
                        uint8_t *sbad)
{
	size_t last = SIZE_MAX;
	const float *ta = fa_store_tarray(st);
	uint16_t v[4] = { 0, 0, 0, 0 };
	uint16_t *e0 = e, *e1 = e + n, *e2 = e1 + n, *e3 = e2 + n;
	uint8_t b = 0;
	int p;
	if (!ta && fa_store_all_finite(st)) {
		/* the common case: no transmit array, nothing non-finite; its
		 * own loop, since in one loop the compiler evaluates the
		 * non-finite test for every sample (15 instructions a pixel
		 * more, stages-ir, flat).  Every transmit is 0 here, so is its
		 * encoding (fa_encode_stored).  A colour equal to the last one
		 * encoded keeps its encoding: backgrounds and flat areas repeat
		 * one colour exactly.  The encoding in locals, not in an array
		 * the compiler would load again for every pixel. */
		const fa_encoder *en = &fr->enc;
		uint32_t kr = 0, kg = 0, kb = 0;
		uint16_t v0 = 0, v1 = 0, v2 = 0;
		int known = 0;
		for (p = 0; p < n; p++) {
			const size_t i = idx[p];
			if (i != last) {
				const fa_stored *c = &st->s[i];
				const uint32_t cr = fa_bits_of(c->c[0]), cg = fa_bits_of(c->c[1]), cb = fa_bits_of(c->c[2]);
				last = i;
				if (!known || cr != kr || cg != kg || cb != kb) {
					v0 = fa_encode(en, c->c[0]);
					v1 = fa_encode(en, c->c[1]);
					v2 = fa_encode(en, c->c[2]);
					kr = cr;
					kg = cg;
					kb = cb;
					known = 1;
				}
			}
			e0[p] = v0;
			e1[p] = v1;
			e2[p] = v2;
		}
		memset(e3, 0, (size_t)n * sizeof *e3);
		memset(sbad, 0, (size_t)n);
		return;
	}
	for (p = 0; p < n; p++) {
		if (idx[p] != last) {
			const float t = fa_t_at(ta, idx[p]);
			last = idx[p];
			b = (uint8_t)fa_stored_bad(&st->s[last], t);
			if (b)
				memset(v, 0, sizeof v);
			else
				fa_encode_stored(fr, &st->s[last], t, v);
		}
		e0[p] = v[0];
		e1[p] = v[1];
		e2[p] = v[2];
		e3[p] = v[3];
		sbad[p] = b;
	}
}

void fa_row_gradients(const flipaa_frame *fr, const fa_store *st, int x0, int j, fa_rowbuf *rb)
{
	fa_grad_job job;
	int p, k, s, n = rb->n;
	size_t *swap = rb->idx;
	rb->idx = rb->idx_prev;
	rb->idx_prev = swap;
	k = fa_row_indices(fr->cfg.primary, st, x0, j, n, rb->idx);
	for (s = 0; s < k; s++) {
		uint16_t *e = rb->e + (size_t)s * 4 * n;
		uint8_t *sbad = rb->sbad + (size_t)s * n;
		int t = kept_slot(rb, st, x0, k, s);
		if (t == s)
			continue;   /* already in place */
		/* slots are filled in order, so only a later slot t still holds
		 * the row before's encodings */
		if (t > s) {
			memcpy(e, rb->e + (size_t)t * 4 * n, (size_t)4 * n * sizeof *e);
			memcpy(sbad, rb->sbad + (size_t)t * n, (size_t)n);
		} else {
			encode_slot(fr, st, rb->idx + (size_t)s * n, n, e, sbad);
		}
	}
	if (fa_store_all_finite(st)) {
		memset(rb->bad, 0, (size_t)n);
	} else {
		for (p = 0; p < n; p++) {
			uint8_t bad = 0;
			for (s = 0; s < k; s++)
				bad |= rb->sbad[(size_t)s * n + p];
			rb->bad[p] = bad;
		}
	}
	rb->prev_st = st;
	rb->prev_x0 = x0;
	rb->prev_n = n;
	rb->prev_k = k;
	job.n = n;
	job.k = k;
	job.stride = n;
	/* every transmit 0: their rows need not be read */
	job.nch = fa_store_tarray(st) ? 4 : 3;
	job.e = rb->e;
	job.gmax = rb->gmax;
	job.gsum = rb->gsum;
	fr->k->gradients(&job);
	if (rb->sig)
		fa_row_signals(fr, st, x0, j, rb);
}

/* The largest pair-wise colour gradient of one pixel of the frame store
 * (its samples are finite: its bucket is not FA_BUCKET_BAD). */
static uint64_t colour_gmax(const flipaa_frame *fr, int i, int j)
{
	fa_ref refs[4];
	uint16_t e[4][4];
	int k = fa_pixel_refs(fr->cfg.primary, i, j, refs), a, b;
	uint32_t gmax = 0;
	for (a = 0; a < k; a++) {
		const size_t at = fa_store_index(&fr->store, &refs[a]);
		fa_encode_stored(fr, &fr->store.s[at], fa_store_t(&fr->store, at), e[a]);
	}
	for (a = 0; a < k; a++)
		for (b = a + 1; b < k; b++) {
			uint32_t g = fa_gradient(e[a], e[b]);
			if (g > gmax)
				gmax = g;
		}
	return gmax;
}

/* The largest gradient of one pixel of the frame store as the presample
 * reduction bucketed it: with FLIPAA_FLAG_TEXTURE_GRADIENT the
 * texture-aware one (fa_row_gradients replaced the kernel's there). */
static uint64_t pixel_gmax(const flipaa_frame *fr, int i, int j)
{
	uint32_t gmax, gsum;
	if (!(fr->cfg.flags & FLIPAA_FLAG_TEXTURE_GRADIENT))
		return colour_gmax(fr, i, j);
	fa_pixel_signals(fr, &fr->store, i, j, &gmax, &gsum);
	return gmax;
}

/* FLIPAA_FLAG_BLOCK2X2: FA_DECIDE_BLOCK on every pixel of each aligned 2x2
 * block (whole inside `decide`, or cut by the image or window border) in
 * which some pixel has FA_DECIDE_SELF. */
static void decide_blocks(const flipaa_rect *decide, uint8_t *decision)
{
	const int dw = decide->x1 - decide->x0;
	int by;
	for (by = decide->y0; by < decide->y1; by = (by | 1) + 1) {
		/* the block's rows inside `decide` (one where it is cut), and
		 * its columns: bx and bx + 1, or bx alone at a cut */
		uint8_t *r0 = decision + (size_t)(by - decide->y0) * dw;
		uint8_t *r1 = !(by & 1) && by + 1 < decide->y1 ? r0 + dw : r0;
		int x = 0;
		while (x < dw) {
			int x2;
			/* four whole blocks none of whose pixels refine itself:
			 * nothing to mark (most of a frame) */
			if (!((decide->x0 + x) & 1) && x + 8 <= dw) {
				const uint64_t self = 0x0101010101010101u * FA_DECIDE_SELF;
				uint64_t a, b;
				memcpy(&a, r0 + x, 8);
				memcpy(&b, r1 + x, 8);
				if (!((a | b) & self)) {
					x += 8;
					continue;
				}
			}
			x2 = ((decide->x0 + x) & 1) || x + 1 == dw ? x : x + 1;
			if ((r0[x] | r0[x2] | r1[x] | r1[x2]) & FA_DECIDE_SELF) {
				r0[x] |= FA_DECIDE_BLOCK;
				r0[x2] |= FA_DECIDE_BLOCK;
				r1[x] |= FA_DECIDE_BLOCK;
				r1[x2] |= FA_DECIDE_BLOCK;
			}
			x = x2 + 1;
		}
	}
}

void fa_decide_frame(flipaa_frame *fr)
{
	const flipaa_rect *win = &fr->win;
	int ww = win->x1 - win->x0, j, p;
	/* in locals: the byte stores below may alias the frame, so the
	 * compiler would load these again for every pixel */
	const uint64_t refine_above = fr->refine_above;
	const int exact_at_tb = refine_above < 4u * FA_ENC_ONE;
	uint8_t *const decision = fr->decision;
	/* the threshold's bucket: at most 4 * FA_ENC_ONE, so a larger
	 * threshold refines no finite pixel (no bucket is above it) */
	const unsigned tb = fa_grad_bucket(exact_at_tb ? (uint32_t)refine_above : 4u * FA_ENC_ONE);
	const int signals = fa_signals_on(&fr->cfg), texture = (fr->cfg.flags & FLIPAA_FLAG_TEXTURE_GRADIENT) != 0;
	/* a pixel's colour decision is a function of its bucket alone, but at
	 * the threshold's own bucket (exact_at_tb), whose gradient is computed
	 * again: a table of the 256 buckets, 8 instructions a pixel instead of
	 * 22 (stages-ir, flat).  Bucket 0 is a largest gradient of 0 exactly
	 * (FA_DECIDE_FLAT). */
	uint8_t by_bucket[256];
	const unsigned exact_b = exact_at_tb ? tb : 256u;
	unsigned b;
	for (b = 0; b < 256; b++)
		by_bucket[b] = (uint8_t)(((b == FA_BUCKET_BAD || b > tb) ? FA_DECIDE_SELF : 0) |
		                         (!texture && b == 0 ? FA_DECIDE_FLAT : 0));
	/* without signals in loops of their own: with their test in the same
	 * loop the pixel cost 3 instructions more (stages-ir, flat) */
	for (j = win->y0; !signals && j < win->y1; j++) {
		uint8_t *d = decision + (size_t)(j - win->y0) * ww;
		for (p = 0; p < ww; p++) {
			b = d[p];
			if (b == exact_b)
				d[p] = (uint8_t)((pixel_gmax(fr, win->x0 + p, j) > refine_above ? FA_DECIDE_SELF : 0) |
				                 by_bucket[b]);
			else
				d[p] = by_bucket[b];
		}
	}
	for (j = win->y0; signals && j < win->y1; j++) {
		uint8_t *d = decision + (size_t)(j - win->y0) * ww;
		for (p = 0; p < ww; p++) {
			uint8_t v, sig;
			b = d[p];
			v = by_bucket[b];
			if (b == exact_b && pixel_gmax(fr, win->x0 + p, j) > refine_above)
				v |= FA_DECIDE_SELF;
			/* as fa_decide: the object signal, and whether the colour
			 * gradient alone would have refined (counted) */
			sig = fa_pixel_signals(fr, &fr->store, win->x0 + p, j, NULL, NULL);
			if (texture && !(v & FA_DECIDE_SELF) && colour_gmax(fr, win->x0 + p, j) > refine_above)
				sig |= FA_SIG_COLOUR;
			d[p] = (uint8_t)(fa_signals_decide((uint8_t)(v & FA_DECIDE_SELF), sig) | (v & FA_DECIDE_FLAT));
		}
	}
	if (fr->cfg.flags & FLIPAA_FLAG_BLOCK2X2) {
		decide_blocks(win, fr->decision);
		if (fr->cfg.flags & FLIPAA_FLAG_NOISE)
			fa_noise_blocks(fr, &fr->store, win, fr->decision);
	}
}

void fa_decide(const flipaa_frame *fr, const fa_store *st, const flipaa_rect *decide,
               const flipaa_rect *mean_of, fa_scratch *sc, uint64_t *gsum, uint64_t *gcount)
{
	const flipaa_config *cfg = &fr->cfg;
	int dw = decide->x1 - decide->x0, pairs = fa_primary_pairs(cfg->primary), j, p;
	const int texture = (cfg->flags & FLIPAA_FLAG_TEXTURE_GRADIENT) != 0;
	fa_rowbuf *rb = &sc->rb;
	for (j = decide->y0; j < decide->y1; j++) {
		rb->n = dw;
		fa_row_gradients(fr, st, decide->x0, j, rb);
		for (p = 0; p < dw; p++) {
			int x = decide->x0 + p;
			uint8_t d = (rb->bad[p] || (uint64_t)rb->gmax[p] > fr->refine_above) ? FA_DECIDE_SELF : 0;
			if (rb->sig)
				d = fa_signals_decide(d, rb->sig[p]);
			if (!texture && !rb->bad[p] && rb->gmax[p] == 0)
				d |= FA_DECIDE_FLAT;
			sc->decision[(size_t)(j - decide->y0) * dw + p] = d;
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
