/*
 * refine.c - refinement strategies: which extra samples a refined pixel
 * gets and how they are weighed.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * A strategy is a fa_refine_fn (flipaa_impl.h), chosen once per frame by
 * fa_select_refiner from the configuration and called by the tile for every
 * pixel whose decision says "refine".  It traces its samples through the
 * tracer (which counts them by kind) and returns their weighted sum and
 * total weight; the tile adds the primary samples and divides.  To add a
 * strategy: write its fa_refine_fn here, give it a fa_refiner, and let
 * fa_select_refiner return it for the configuration that asks for it.
 *
 * The hierarchical strategy (FLIPAA_REFINE_TREE) has a file of its own,
 * refine_tree.c, and per-call state (the points a tile call has traced).
 * The two here trace the first level (cfg.refine) in full and differ in
 * the second level (cfg.escalate):
 *   whole      the whole escalation pattern when the range of all the
 *              pixel's finite samples exceeds the escalation threshold;
 *              every sample weighs 1.
 *   quadrants  (FLIPAA_FLAG_QUADRANTS) only the escalation samples of the
 *              quadrants that a differing pair of nearby samples crosses;
 *              a stratified box filter (each quadrant's mean weighs the
 *              same).
 * A third, hybrid (FLIPAA_FLAG_NOISE_TREE), chooses per pixel between
 * quadrants and the tree.
 */
#include "flipaa_impl.h"

#include <string.h>

/* How far a jitter of 1 moves a refinement point: up to FA_JITTER_SPAN / 2
 * of its stratum either way.  The RGSS and N-rooks points are stratified
 * already, and jittering them across the whole stratum cost PSNR for no
 * rays: in POV-Ray at 320x240 (+A0.3, 20 scenes) half the stratum gave
 * fast a median of +0.22 dB over the whole (+0.15 for high) and a quarter
 * +0.21; against half, no jitter at all gains a median of only +0.03 dB
 * (fast) and -0.01 (high) (HACKING, "Jitter").  Half keeps some of what
 * jitter is for: it breaks up the regular pattern's aliasing. */
#define FA_JITTER_SPAN 0.5

/* How far the jitter moves a point of a pattern whose strata are `stratum`
 * px wide (set_refine_lane): 0 without jitter.  Taken once per level, as
 * set_refine_lane's stores to the packet would reload the configuration. */
static inline double jitter_span(const flipaa_frame *fr, double stratum)
{
	return fr->cfg.jitter > 0.0 ? fr->cfg.jitter * FA_JITTER_SPAN * stratum : 0.0;
}

/* Put refinement point s (u[s], v[s]) of pixel (i, j) at this level into
 * lane l of p, jittered by span (jitter_span) times the sample's own hash
 * (so the position does not depend on which other samples share the
 * packet).  Without jitter nothing is added: i - 0.5 + u[s] is never -0,
 * so adding 0 would change no bit. */
static inline void set_refine_lane(fa_packet *p, int l, int i, int j, int level, int s, const double *u,
                                   const double *v, double span)
{
	p->valid[l] = -1;
	p->x[l] = i - 0.5 + u[s];
	p->y[l] = j - 0.5 + v[s];
	if (span > 0.0) {
		p->x[l] = p->x[l] + span * (fa_jitter_hash(i, j, level, s, 0) - 0.5);
		p->y[l] = p->y[l] + span * (fa_jitter_hash(i, j, level, s, 1) - 0.5);
	}
}

/* FLIPAA_FLAG_EDGE: collect a refined pixel's samples with their positions
 * in it (resolve_edge.c) */
static void edge_primaries(const flipaa_frame *fr, const fa_pixel *px, fa_edge_set *es)
{
	/* the positions by parity (exact: flipaa_frame.prim_u) */
	const int par = (px->i & 1) | ((px->j & 1) << 1);
	/* all four slots whatever k (those past k are written again or never
	 * read): a copy of fixed size, where a loop to k became calls to
	 * memcpy */
	memcpy(es->u, fr->prim_u[par], sizeof fr->prim_u[par]);
	memcpy(es->v, fr->prim_v[par], sizeof fr->prim_v[par]);
	memcpy(es->s, px->prim, sizeof px->prim);
	es->n = px->k;
}

static void edge_add(fa_edge_set *es, int i, int j, const fa_packet *p, int l, const fa_sample *smp)
{
	if (es->n >= FA_EDGE_MAX)
		return;
	es->u[es->n] = p->x[l] - (i - 0.5);
	es->v[es->n] = p->y[l] - (j - 0.5);
	es->s[es->n] = smp;
	es->n++;
}

/* Where the samples fit one edge, its coverage replaces the box filter:
 * the colour weighs as many samples as the pixel has (the sample map's
 * count), the primaries included */
static void edge_result(const fa_edge_set *es, fa_refined *out)
{
	float c[FA_CH];
	int ch;
	if (!fa_edge_resolve(es, c))
		return;
	for (ch = 0; ch < FA_CH; ch++)
		out->sum[ch] = c[ch] * (float)es->n;
	out->weight = (float)es->n;
	out->samples = es->n;
	out->own_primaries = 1;
}

/* FLIPAA_FLAG_HALO: the quadrants beside a neighbour's sample half a pixel
 * outside that differs from the pixel's sample nearest to it (all[] holds
 * the pixel's primaries, then its first-level samples).  Where seen is not
 * NULL, *seen gets bit h for each halo sample that is within the threshold
 * of that nearest sample: the corner test (halo_corners) need not look for
 * one again. */
static unsigned halo_quadrants(const flipaa_frame *fr, const fa_qlayout *lay, const fa_pixel *px,
                               const fa_sample *const *all, unsigned *seen)
{
	unsigned esc = 0, near = 0;
	uint32_t g[4];
	int h;
	if (!fr->halo)
		return 0;
	/* the four gradients two at a time (fa_gradient2; a halo sample
	 * outside the image has encoding 0, gather_refined) */
	fa_gradient2(all[lay->halo_slot[0]]->e, px->halo[0].e, all[lay->halo_slot[1]]->e, px->halo[1].e,
	             &g[0], &g[1]);
	fa_gradient2(all[lay->halo_slot[2]]->e, px->halo[2].e, all[lay->halo_slot[3]]->e, px->halo[3].e,
	             &g[2], &g[3]);
	for (h = 0; h < 4; h++) {
		const fa_sample *a = all[lay->halo_slot[h]], *b = &px->halo[h];
		if (!px->halo_ok[h] || a->bad || b->bad)
			continue;
		if ((uint64_t)g[h] > fr->escalate_above)
			esc |= 1u << lay->halo_corner[h];
		else
			near |= 1u << h;
	}
	if (seen)
		*seen |= near;
	return esc;
}

/* FLIPAA_FLAG_HALO's corner samples.  A halo sample that no sample of the
 * pixel comes within the escalation threshold of saw something that reaches
 * into the pixel, if at all, thinner than the pixel's samples can see: a
 * sliver of light or shadow, a tiny emitter just over the border (HDR: one
 * such sample can make the pixel white).  A halo sample lies on a border
 * line of the pixel, so what it saw enters where that line does: at a
 * corner (halo_corner), where one more sample looks, in a cell of
 * FA_CORNER_CELL px (jittered within it).  Stock +AM2 sees these from the
 * samples it keeps on the pixel's corners.  all[] holds every sample the
 * pixel traced so far. */
#define FA_CORNER_CELL 0.125
static const double corner_u[4] = { 0.5 * FA_CORNER_CELL, 1.0 - 0.5 * FA_CORNER_CELL,
                                    0.5 * FA_CORNER_CELL, 1.0 - 0.5 * FA_CORNER_CELL };
static const double corner_v[4] = { 0.5 * FA_CORNER_CELL, 0.5 * FA_CORNER_CELL,
                                    1.0 - 0.5 * FA_CORNER_CELL, 1.0 - 0.5 * FA_CORNER_CELL };

/* Whether one of the samples all[0..n-1] comes within the escalation
 * threshold of b. */
static int seen_by(const flipaa_frame *fr, const fa_sample *const *all, int n, const fa_sample *b)
{
	const uint64_t above = fr->escalate_above;
	int s;
	/* two at a time (fa_gradient2): the answer is the same whichever of
	 * them is the one */
	for (s = 0; s + 1 < n; s += 2) {
		uint32_t g0, g1;
		fa_gradient2(all[s]->e, b->e, all[s + 1]->e, b->e, &g0, &g1);
		if ((!all[s]->bad && g0 <= above) || (!all[s + 1]->bad && g1 <= above))
			return 1;
	}
	return s < n && !all[s]->bad && (uint64_t)fa_gradient(all[s]->e, b->e) <= above;
}

/* The corners of the halo samples that none of all[0..n-1] is within the
 * threshold of; seen: those known to be (halo_quadrants). */
static unsigned halo_corners(const flipaa_frame *fr, const fa_qlayout *lay, const fa_pixel *px,
                             const fa_sample *const *all, int n, unsigned seen)
{
	unsigned corners = 0;
	int h;
	if (!fr->halo)
		return 0;
	for (h = 0; h < 4; h++)
		if (!((seen >> h) & 1u) && px->halo_ok[h] && !px->halo[h].bad && !seen_by(fr, all, n, &px->halo[h]))
			corners |= 1u << lay->halo_corner[h];
	return corners;
}

/* The corner samples of a refined pixel whose samples so far are
 * all[0..nall-1] (seen: halo_corners'): *corners gets the corners
 * halo_corners names, smp[c] the sample traced in each corner c of them
 * (one packet), added to es. */
static flipaa_status look_in_corners(const flipaa_frame *fr, const fa_tracer *tr, const fa_pixel *px,
                                     const fa_qlayout *lay, const fa_sample *const *all, int nall,
                                     unsigned seen, unsigned *corners, fa_sample smp[4], fa_edge_set *es)
{
	fa_packet p;
	const double span = jitter_span(fr, FA_CORNER_CELL);
	int at[4], c, l, n = 0;
	*corners = halo_corners(fr, lay, px, all, nall, seen);
	if (!*corners)
		return FLIPAA_OK;
	for (c = 0; c < 4; c++)
		if ((*corners >> c) & 1u)
			at[n++] = c;
	for (l = 0; l < 4; l++) {
		if (l < n) {
			set_refine_lane(&p, l, px->i, px->j, 3, at[l], corner_u, corner_v, span);
		} else {
			p.valid[l] = 0;
			p.x[l] = p.y[l] = 0.0;
		}
	}
	if (fa_trace_packet(tr, &p, FLIPAA_RAYS_ESCALATE))
		return FLIPAA_ERROR_ABORTED;
	for (l = 0; l < n; l++) {
		fa_fill_sample(fr, &smp[at[l]], &p, l);
		if (es)
			edge_add(es, px->i, px->j, &p, l, &smp[at[l]]);
		if (smp[at[l]].bad)
			tr->stats->nonfinite_samples++;
	}
	return FLIPAA_OK;
}

static unsigned rays_kind(int level)
{
	return level == 1 ? FLIPAA_RAYS_REFINE : FLIPAA_RAYS_ESCALATE;
}

/* ------------------------------------------------------------------------- */
/* whole: every sample of both levels, equal weights                         */
/* ------------------------------------------------------------------------- */

/* The running state of a whole-pixel refinement. */
typedef struct fa_whole {
	int samples;            /* finite refinement samples so far */
	int have_range;         /* lo/hi hold some finite sample */
	uint16_t lo[4], hi[4];  /* per-channel range of the finite samples, primaries included */
} fa_whole;

/* Widen the range of w to the finite sample s. */
static void whole_range_add(fa_whole *w, const fa_sample *s)
{
	int ch;
	for (ch = 0; ch < 4; ch++) {
		if (!w->have_range || s->e[ch] < w->lo[ch]) w->lo[ch] = s->e[ch];
		if (!w->have_range || s->e[ch] > w->hi[ch]) w->hi[ch] = s->e[ch];
	}
	w->have_range = 1;
}

/* Trace one level of pixel (i, j) with `pattern`: adds each packet's sum to
 * sum[] and the finite samples to the count and range of w; keep (may be
 * NULL, not when es is not: the edge set points at the records) gets every
 * traced sample at keep[*nkeep ..]. */
static flipaa_status whole_level(const flipaa_frame *fr, const fa_tracer *tr, int i, int j,
                                 flipaa_refine pattern, int level, float sum[FA_CH], fa_whole *w,
                                 fa_sample *keep, int *nkeep, fa_edge_set *es)
{
	const double *u, *v;
	double stratum;
	int n = fa_refine_points(pattern, i, j, &u, &v, &stratum), base, l, ch;
	const double span = jitter_span(fr, stratum);
	for (base = 0; base < n; base += 4) {
		fa_packet p;
		fa_sample local[4], *const smp = keep ? keep + *nkeep : local;
		fa_sample *const dst[4] = { &smp[0], &smp[1], &smp[2], &smp[3] };
		float lane[4][FA_CH];
		for (l = 0; l < 4; l++)
			set_refine_lane(&p, l, i, j, level, base + l, u, v, span);
		if (fa_trace_packet(tr, &p, rays_kind(level)))
			return FLIPAA_ERROR_ABORTED;
		fa_fill_packet(fr, &p, 4, dst);
		if (keep)
			*nkeep += 4;
		for (l = 0; l < 4; l++) {
			if (es)
				edge_add(es, i, j, &p, l, &smp[l]);
			for (ch = 0; ch < FA_CH; ch++)
				lane[l][ch] = smp[l].bad ? 0.0f : smp[l].c[ch];
			if (smp[l].bad) {
				tr->stats->nonfinite_samples++;
				continue;
			}
			w->samples++;
			whole_range_add(w, &smp[l]);
		}
		/* pair-wise within the packet, then into the level's sum */
		for (ch = 0; ch < FA_CH; ch++)
			sum[ch] = sum[ch] + ((lane[0][ch] + lane[1][ch]) + (lane[2][ch] + lane[3][ch]));
	}
	return FLIPAA_OK;
}

/* FLIPAA_FLAG_NOISE: the pixel's primary and first-level samples do not
 * fit one edge (noise.c), so a second level would only average noise */
static int noise_like_pixel(const fa_pixel *px, const fa_sample *first, int nfirst)
{
	const fa_sample *all[FA_QSLOTS];
	int s, n = 0;
	for (s = 0; s < px->k; s++)
		all[n++] = px->prim[s];
	for (s = 0; s < nfirst; s++)
		all[n++] = &first[s];
	return fa_noise_like(all, n);
}

/* FLIPAA_FLAG_HALO for whole-pixel escalation: any halo sample */
static int halo_whole(const flipaa_frame *fr, const fa_pixel *px, const fa_sample *first, int nfirst)
{
	const fa_sample *all[FA_QSLOTS];
	int s, n = 0;
	if (!fr->halo)
		return 0;
	for (s = 0; s < px->k; s++)
		all[n++] = px->prim[s];
	for (s = 0; s < nfirst; s++)
		all[n++] = &first[s];
	return halo_quadrants(fr, &fr->quad[(px->i & 1) | ((px->j & 1) << 1)], px, all, NULL) != 0;
}

static flipaa_status refine_whole(const flipaa_frame *fr, const fa_tracer *tr, void *call,
                                  const fa_pixel *px, fa_refined *out)
{
	const flipaa_config *cfg = &fr->cfg;
	float first[FA_CH] = { 0, 0, 0, 0 }, second[FA_CH] = { 0, 0, 0, 0 };
	fa_whole w;
	/* the traced samples, where something reads them after their packet:
	 * the noise test, the halo, the edge set (which points at them) */
	fa_sample kept[16 + 16], corner[4];
	fa_edge_set edge, *es = NULL;
	flipaa_status st;
	int ch, s, nkept = 0, unweighed = 0;
	(void)call; /* stateless */
	/* the range starts at the finite primaries' (only this strategy reads
	 * it, so the tile does not gather it for the others) */
	w.samples = 0;
	w.have_range = 0;
	memset(w.lo, 0, sizeof w.lo);
	memset(w.hi, 0, sizeof w.hi);
	for (s = 0; s < px->k; s++)
		if (!px->prim[s]->bad)
			whole_range_add(&w, px->prim[s]);
	out->escalated = 0;
	if (cfg->flags & FLIPAA_FLAG_EDGE) {
		es = &edge;
		edge_primaries(fr, px, es);
	}
	st = whole_level(fr, tr, px->i, px->j, cfg->refine, 1, first, &w,
	                 ((cfg->flags & FLIPAA_FLAG_NOISE) || fr->halo || es) ? kept : NULL, &nkept, es);
	if (st != FLIPAA_OK)
		return st;
	/* escalate when the range of the samples so far (the gradient between
	 * their per-channel lows and highs) exceeds the escalation threshold,
	 * or (FLIPAA_FLAG_HALO) a neighbour's sample beside the pixel differs;
	 * not for that alone in a pixel that only its halo refined (its block
	 * left it alone): what lies beyond its border reaches it, if at all,
	 * at a corner, which the corner samples see without the 16 rays of the
	 * whole pixel (HACKING, "The halo") */
	if (cfg->escalate != FLIPAA_REFINE_NONE && w.have_range &&
	    ((uint64_t)fa_gradient(w.lo, w.hi) > fr->escalate_above ||
	     (!px->by_halo && halo_whole(fr, px, kept, nkept))) &&
	    !((cfg->flags & FLIPAA_FLAG_NOISE) && nkept > 0 && noise_like_pixel(px, kept, nkept))) {
		st = whole_level(fr, tr, px->i, px->j, cfg->escalate, 2, second, &w,
		                 (fr->halo || es) ? kept : NULL, &nkept, es);
		if (st != FLIPAA_OK)
			return st;
		out->escalated = 1;
	}
	if (fr->halo) {
		const fa_sample *all[4 + 16 + 16];
		unsigned corners;
		int n = 0, c;
		for (s = 0; s < px->k; s++)
			all[n++] = px->prim[s];
		for (s = 0; s < nkept; s++)
			all[n++] = &kept[s];
		st = look_in_corners(fr, tr, px, &fr->quad[(px->i & 1) | ((px->j & 1) << 1)], all, n, 0,
		                     &corners, corner, es);
		if (st != FLIPAA_OK)
			return st;
		/* with equal weights a corner sample that agrees with one
		 * of the others only pulls the pixel towards its corner
		 * (granite_bumps, +ATfixed +A0.03: -0.43 dB in playback);
		 * it weighs where it saw what none of them did (the sample
		 * map counts it either way: it was traced) */
		for (c = 0; c < 4; c++) {
			if (!((corners >> c) & 1u) || corner[c].bad)
				continue;
			if (seen_by(fr, all, n, &corner[c])) {
				unweighed++;
				continue;
			}
			for (ch = 0; ch < FA_CH; ch++)
				second[ch] = second[ch] + corner[c].c[ch];
			w.samples++;
		}
	}
	for (ch = 0; ch < FA_CH; ch++)
		out->sum[ch] = first[ch] + second[ch];
	out->weight = (float)w.samples;
	out->samples = w.samples + unweighed;
	if (es)
		edge_result(es, out);
	return FLIPAA_OK;
}

/* ------------------------------------------------------------------------- */
/* quadrants: escalate only where an edge runs, stratified box filter        */
/* ------------------------------------------------------------------------- */
#define FA_QUADRANTS_ALL 0xfu

/* Three of the four quadrant bits set. */
static int three_of_four_quadrants(unsigned mask)
{
	return mask == 0x7u || mask == 0xbu || mask == 0xdu || mask == 0xeu;
}

/* Per-quadrant sums of the finite refinement samples. */
typedef struct fa_quad_sums {
	float sum[4][FA_CH];
	int n[4];
	int samples;          /* finite refinement samples, all quadrants */
} fa_quad_sums;

/* The quadrants that need escalation: those crossed by a pair of nearby
 * samples (all[0..n-1]: the primaries, then the first level, slot by slot)
 * that differ by more than the escalation threshold (*seen: halo_quadrants'). */
static unsigned quadrants_to_escalate(const flipaa_frame *fr, const fa_qlayout *lay, const fa_pixel *px,
                                      const fa_sample *const *all, int n, unsigned *seen)
{
	const uint64_t above = fr->escalate_above;
	unsigned esc = 0;
	int p;
	/* FLIPAA_FLAG_NOISE: samples that do not fit one edge escalate nowhere */
	if ((fr->cfg.flags & FLIPAA_FLAG_NOISE) && fa_noise_like(all, n))
		return 0;
	/* esc is the OR of the masks of the differing pairs, whatever their
	 * order: the pairs two at a time (fa_gradient2) */
	for (p = 0; p + 1 < lay->npairs; p += 2) {
		const fa_qpair *q0 = &lay->pair[p], *q1 = &lay->pair[p + 1];
		const fa_sample *a0 = all[q0->a], *b0 = all[q0->b], *a1 = all[q1->a], *b1 = all[q1->b];
		uint32_t g0, g1;
		fa_gradient2(a0->e, b0->e, a1->e, b1->e, &g0, &g1);
		if (g0 > above && !a0->bad && !b0->bad)
			esc |= q0->mask;
		if (g1 > above && !a1->bad && !b1->bad)
			esc |= q1->mask;
	}
	if (p < lay->npairs) {
		const fa_sample *a = all[lay->pair[p].a], *b = all[lay->pair[p].b];
		if ((uint64_t)fa_gradient(a->e, b->e) > above && !a->bad && !b->bad)
			esc |= lay->pair[p].mask;
	}
	esc |= halo_quadrants(fr, lay, px, all, seen);
	/* three flagged quadrants escalate the whole pixel: a lone unflagged
	 * quadrant's one sample would otherwise weigh as much as five, which
	 * measured worse on moire (README) */
	if (three_of_four_quadrants(esc))
		esc = FA_QUADRANTS_ALL;
	return esc;
}

/* Trace the points of `pattern` whose quadrant (quad[s]) is in `quadrants`
 * into keep[s], add the finite ones to qs and append each traced one to
 * all[*nall] (the pixel's samples in tracing order, as the escalation and
 * the corner tests read them). */
static flipaa_status quadrant_level(const flipaa_frame *fr, const fa_tracer *tr, int i, int j,
                                    flipaa_refine pattern, int level, const uint8_t *quad,
                                    unsigned quadrants, fa_sample *keep, fa_quad_sums *qs,
                                    const fa_sample **all, int *nall, fa_edge_set *es)
{
	const double *u, *v;
	double stratum, span;
	/* the counts in locals, stored once: through the pointers every store
	 * to a sample would reload them */
	static const int every[16] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15 };
	int picked[16], npick = 0, n, s, l, ch, base, na = *nall, finite = 0;
	const int *pick = picked;
	n = fa_refine_points(pattern, i, j, &u, &v, &stratum);
	span = jitter_span(fr, stratum);
	if (quadrants == FA_QUADRANTS_ALL) {
		/* every point (the whole first level, most second ones) */
		pick = every;
		npick = n;
	} else {
		for (s = 0; s < n; s++)
			if ((quadrants >> quad[s]) & 1u)
				picked[npick++] = s;
	}
	for (base = 0; base < npick; base += 4) {
		fa_packet p;
		fa_sample *dst[4];
		int nl;
		for (l = 0; l < 4; l++) {
			if (base + l < npick) {
				set_refine_lane(&p, l, i, j, level, pick[base + l], u, v, span);
			} else {
				p.valid[l] = 0;
				p.x[l] = p.y[l] = 0.0;
			}
		}
		if (fa_trace_packet(tr, &p, rays_kind(level)))
			return FLIPAA_ERROR_ABORTED;
		nl = fa_imin(4, npick - base);
		for (l = 0; l < nl; l++)
			dst[l] = &keep[pick[base + l]];
		fa_fill_packet(fr, &p, nl, dst);
		for (l = 0; l < nl; l++) {
			fa_sample *smp = dst[l];
			int q;
			s = pick[base + l];
			all[na++] = smp;
			if (es)
				edge_add(es, i, j, &p, l, smp);
			if (smp->bad) {
				tr->stats->nonfinite_samples++;
				continue;
			}
			q = quad[s];
			for (ch = 0; ch < FA_CH; ch++)
				qs->sum[q][ch] = qs->sum[q][ch] + smp->c[ch];
			qs->n[q]++;
			finite++;
		}
	}
	*nall = na;
	qs->samples += finite;
	return FLIPAA_OK;
}

/* The refinement samples as a stratified box filter: each quadrant's
 * samples are averaged and the quadrants weigh the same, so a quadrant with
 * more samples does not pull the pixel towards its colour.  sum gets m x
 * the sum of the quadrant means and weight m x the number of quadrants with
 * a finite sample, m being the largest quadrant count: with every quadrant
 * escalated (or none) that is exactly the plain sum and count. */
static void combine_quadrants(const fa_quad_sums *qs, fa_refined *out)
{
	/* the sums in a local (which the compiler keeps in one register), each
	 * quadrant's scale taken once for its four channels */
	float sum[FA_CH] = { 0.0f, 0.0f, 0.0f, 0.0f }, weight = 0.0f;
	int m = 0, q, ch;
	for (q = 0; q < 4; q++)
		if (qs->n[q] > m)
			m = qs->n[q];
	for (q = 0; q < 4; q++) {
		if (qs->n[q] == 0)
			continue;
		if (qs->n[q] == m) {
			for (ch = 0; ch < FA_CH; ch++)
				sum[ch] = sum[ch] + qs->sum[q][ch];
		} else {
			const float scale = (float)m / (float)qs->n[q];
			for (ch = 0; ch < FA_CH; ch++)
				sum[ch] = sum[ch] + qs->sum[q][ch] * scale;
		}
		weight = weight + (float)m;
	}
	for (ch = 0; ch < FA_CH; ch++)
		out->sum[ch] = sum[ch];
	out->weight = weight;
	out->samples = qs->samples;
}

static flipaa_status refine_quadrants(const flipaa_frame *fr, const fa_tracer *tr, void *call,
                                      const fa_pixel *px, fa_refined *out)
{
	const flipaa_config *cfg = &fr->cfg;
	const fa_qlayout *lay = &fr->quad[(px->i & 1) | ((px->j & 1) << 1)];
	/* the traced samples (the edge set points at them) */
	fa_sample first[16], second[16], corner[4];
	/* every sample of the pixel so far: the primaries, then as traced */
	const fa_sample *all[4 + 16 + 16];
	fa_edge_set edge, *es = NULL;
	fa_quad_sums qs;
	flipaa_status st;
	unsigned esc = 0, seen = 0;
	int nall;
	(void)call; /* stateless */
	/* the four slots whatever k, as edge_primaries */
	memcpy(all, px->prim, sizeof px->prim);
	nall = px->k;
	memset(&qs, 0, sizeof qs);
	out->escalated = 0;
	if (cfg->flags & FLIPAA_FLAG_EDGE) {
		es = &edge;
		edge_primaries(fr, px, es);
	}
	st = quadrant_level(fr, tr, px->i, px->j, cfg->refine, 1, lay->quad1, FA_QUADRANTS_ALL,
	                    first, &qs, all, &nall, es);
	if (st != FLIPAA_OK)
		return st;
	if (cfg->escalate != FLIPAA_REFINE_NONE) {
		/* all[] holds the primaries and the whole first level here */
		esc = quadrants_to_escalate(fr, lay, px, all, nall, &seen);
		if (esc) {
			out->escalated = 1;
			st = quadrant_level(fr, tr, px->i, px->j, cfg->escalate, 2, lay->quad2, esc,
			                    second, &qs, all, &nall, es);
			if (st != FLIPAA_OK)
				return st;
		}
	}
	if (fr->halo) {
		unsigned corners;
		int c, ch;
		st = look_in_corners(fr, tr, px, lay, all, nall, seen, &corners, corner, es);
		if (st != FLIPAA_OK)
			return st;
		/* a corner sample counts in its corner's quadrant */
		for (c = 0; c < 4; c++) {
			if (!((corners >> c) & 1u) || corner[c].bad)
				continue;
			for (ch = 0; ch < FA_CH; ch++)
				qs.sum[c][ch] = qs.sum[c][ch] + corner[c].c[ch];
			qs.n[c]++;
			qs.samples++;
		}
	}
	combine_quadrants(&qs, out);
	if (es)
		edge_result(es, out);
	return FLIPAA_OK;
}

/* ------------------------------------------------------------------------- */
/* Choice                                                                    */
/* ------------------------------------------------------------------------- */
static const fa_refiner refiner_whole = { "whole", refine_whole, NULL, NULL };
static const fa_refiner refiner_quadrants = { "quadrants", refine_quadrants, NULL, NULL };

/* ------------------------------------------------------------------------- */
/* hybrid (FLIPAA_FLAG_NOISE_TREE): the tree for noise-like pixels           */
/* ------------------------------------------------------------------------- */
/* A pixel's three primaries and its halo (the neighbours' samples half a
 * pixel outside) are 7 samples around it; where they do not show two levels
 * (noise.c), the pixel holds texture, grain or shading rather than an edge,
 * and the tree's lattice, whose corner and edge points the neighbouring
 * tree pixels share, integrates it for fewer rays than RGSS and N-rooks
 * (chess2's wood and marble, wineglass's refractions; HACKING, "The hybrid
 * preset").  The test reads only the pixel's own primaries and halo, so the
 * choice, like both strategies, does not depend on the tiling. */
static int noise_like_neighbourhood(const fa_pixel *px)
{
	const fa_sample *all[4 + 4];
	int n = 0, s;
	for (s = 0; s < px->k; s++)
		all[n++] = px->prim[s];
	for (s = 0; s < 4; s++)
		if (px->halo_ok[s])
			all[n++] = &px->halo[s];
	return fa_noise_like(all, n);
}

static flipaa_status refine_hybrid(const flipaa_frame *fr, const fa_tracer *tr, void *call,
                                   const fa_pixel *px, fa_refined *out)
{
	if (noise_like_neighbourhood(px))
		return fa_refiner_tree.refine(fr, tr, call, px, out);
	return refine_quadrants(fr, tr, NULL, px, out);
}

/* the tree's per-call state (the points the call traced) serves both */
static flipaa_status hybrid_begin(const flipaa_frame *fr, void **call)
{
	return fa_refiner_tree.begin(fr, call);
}

static void hybrid_end(const flipaa_frame *fr, void *call)
{
	fa_refiner_tree.end(fr, call);
}

static const fa_refiner refiner_hybrid = { "hybrid", refine_hybrid, hybrid_begin, hybrid_end };

const fa_refiner *fa_select_refiner(const flipaa_config *cfg)
{
	if (cfg->refine == FLIPAA_REFINE_NONE)
		return NULL;
	if (cfg->refine == FLIPAA_REFINE_TREE)
		return &fa_refiner_tree;
	if (fa_noise_tree_on(cfg))
		return &refiner_hybrid;
	if (cfg->flags & FLIPAA_FLAG_QUADRANTS)
		return &refiner_quadrants;
	return &refiner_whole;
}
