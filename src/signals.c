/*
 * signals.c - detection from what the primary rays hit first, beside their
 * colours (FLIPAA_FLAGS_SIGNALS): object identity as an edge signal, and
 * the paper's texture-aware gradient.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * The trace callback reports per primary ray an object id and the
 * intensity of the pigment at the hit (flipaa_trace_args.object/texture);
 * they are kept in an array beside the frame store (fa_store.aux), so a
 * frame without these flags pays neither bytes nor time.  Detection reads
 * them after the gradient kernel has run on the colours, in each place
 * that decides: per tile (fa_decide, through fa_row_gradients), and in
 * frame mode the presample reduction (its buckets and mean take the
 * texture-aware gradients through fa_row_gradients too) and
 * fa_decide_frame (the threshold bucket's gradient computed again the
 * same way, the object signal applied by the same rule):
 *
 *   object edges      a pixel two of whose primary samples have different
 *                     ids (or one hits nothing) gets FA_SIG_OBJECT and is
 *                     refined whatever its gradient: an edge between two
 *                     objects of the same colour is still an edge for the
 *                     box filter's reference.
 *   texture gradient  the paper (its Figure 6) computes the gradient on the
 *                     local average texture intensity, so that texture
 *                     variation does not refine while shadow and reflection
 *                     boundaries do.  POV-Ray has no texture filtering, so
 *                     "local average" is taken at the scale detection looks
 *                     at: for a pair of samples on the same object with
 *                     pigment intensities pa, pb, each colour is scaled by
 *                     m / p (m = (pa + pb) / 2) before the pair's gradient,
 *                     as if both had the pair's average pigment.  Under the
 *                     same light a pigment change alone then vanishes
 *                     (c = p L gives m L on both sides), while a change in
 *                     light (shadow), in a highlight or in what a mirror
 *                     shows stays.  A pair on different objects, or with a
 *                     missing or non-positive intensity, keeps the colour
 *                     gradient.  Scaling a linear colour by s scales its
 *                     gamma-encoded value by s^(1/gamma), so the encoded
 *                     store values are scaled (then clamped to 1, as the
 *                     encoding clamps); transmit is not scaled.
 */
#include "flipaa_impl.h"

#include <math.h>

void fa_fill_aux(fa_aux *a, const fa_hit *hit, int l)
{
	a->object = hit->object[l];
	a->texture = isfinite(hit->texture[l]) ? hit->texture[l] : 0.0f;
}

/* One encoded channel scaled by k (k > 0), clamped like the encoding. */
static uint32_t scaled(uint16_t e, float k)
{
	float v = (float)e * k;
	return v >= (float)FA_ENC_ONE ? FA_ENC_ONE : (uint32_t)(v + 0.5f);
}

/* The texture-aware gradient of a pair on the same object (see above). */
static uint32_t texture_gradient(const flipaa_frame *fr, const uint16_t *ea, const fa_aux *xa,
                                 const uint16_t *eb, const fa_aux *xb)
{
	float m = 0.5f * (xa->texture + xb->texture);
	float ka = powf(m / xa->texture, fr->enc.inv_gamma), kb = powf(m / xb->texture, fr->enc.inv_gamma);
	uint32_t g = 0;
	int ch;
	for (ch = 0; ch < 3; ch++) {
		uint32_t va = scaled(ea[ch], ka), vb = scaled(eb[ch], kb);
		g += va > vb ? va - vb : vb - va;
	}
	g += (uint32_t)(ea[3] > eb[3] ? ea[3] - eb[3] : eb[3] - ea[3]);
	return g;
}

/* Smallest pigment intensity divided by: below it the scale is unbounded
 * (a black pigment) and the pair keeps its colour gradient. */
#define FA_TEXTURE_MIN (1.0f / 1024.0f)

uint8_t fa_pixel_signals(const flipaa_frame *fr, const fa_store *st, int i, int j, uint32_t *gmax,
                         uint32_t *gsum)
{
	int objects = (fr->cfg.flags & FLIPAA_FLAG_OBJECT_EDGES) != 0;
	int texture = gmax && (fr->cfg.flags & FLIPAA_FLAG_TEXTURE_GRADIENT);
	fa_ref refs[4];
	uint16_t e[4][4];
	const fa_aux *x[4];
	int k = fa_pixel_refs(fr->cfg.primary, i, j, refs), a, b;
	uint32_t gm = 0, gs = 0;
	uint8_t sig = 0;
	for (a = 0; a < k; a++) {
		size_t idx = fa_store_index(st, &refs[a]);
		x[a] = &st->aux[idx];
		if (!texture)
			continue;
		/* encoded as the gradient kernel sees it (0 when non-finite) */
		if (fa_store_bad(st, idx))
			e[a][0] = e[a][1] = e[a][2] = e[a][3] = 0;
		else
			fa_encode_stored(fr, &st->s[idx], fa_store_t(st, idx), e[a]);
	}
	for (a = 0; a < k; a++) {
		for (b = a + 1; b < k; b++) {
			int same = x[a]->object == x[b]->object;
			uint32_t g;
			if (!same && objects)
				sig |= FA_SIG_OBJECT;
			if (!texture)
				continue;
			if (same && x[a]->object != 0 &&
			    x[a]->texture >= FA_TEXTURE_MIN && x[b]->texture >= FA_TEXTURE_MIN)
				g = texture_gradient(fr, e[a], x[a], e[b], x[b]);
			else
				g = fa_gradient(e[a], e[b]);
			gs += g;
			if (g > gm)
				gm = g;
		}
	}
	if (texture) {
		*gmax = gm;
		*gsum = gs;
	}
	return sig;
}

void fa_row_signals(const flipaa_frame *fr, const fa_store *st, int x0, int j, fa_rowbuf *rb)
{
	int texture = (fr->cfg.flags & FLIPAA_FLAG_TEXTURE_GRADIENT) != 0;
	int p, n = rb->n;
	for (p = 0; p < n; p++) {
		uint32_t gmax, gsum;
		uint8_t sig = fa_pixel_signals(fr, st, x0 + p, j, texture ? &gmax : NULL, &gsum);
		if (texture) {
			if ((uint64_t)rb->gmax[p] > fr->refine_above)
				sig |= FA_SIG_COLOUR;
			rb->gmax[p] = gmax;
			rb->gsum[p] = gsum;
		}
		rb->sig[p] = sig;
	}
}

uint8_t fa_signals_decide(uint8_t d, uint8_t sig)
{
	if ((sig & FA_SIG_OBJECT) && !d)
		d = FA_DECIDE_SELF | FA_DECIDE_OBJECT;
	if ((sig & FA_SIG_COLOUR) && !(d & FA_DECIDE_SELF))
		d |= FA_DECIDE_QUIET;
	return d;
}
