/*
 * tile.c - one tile call: plan, scratch, decisions, gathering each pixel's
 * primary samples, refinement through the frame's strategy, resolve and
 * copy-out.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

#include <string.h>

_Static_assert(FA_CH == 4, "gather_row writes r, g, b and transmit by hand");
_Static_assert(sizeof(fa_stored) == 3 * sizeof(float), "the resolve reads the store's records as 3 floats");

/* The pixels a tile call reads beyond its own. */
typedef struct fa_tile_plan {
	flipaa_rect tile;
	flipaa_rect decide;    /* pixels whose decisions (and so whose primary
	                          samples) the tile needs */
	int one_pass;          /* FIXED/PREVIOUS: the call traces its own primaries */
} fa_tile_plan;

/* Decisions per aligned 2x2 block need the block mates' gradients.
 * One-pass modes look beyond the window (the image is the bound), so a
 * partial render decides exactly like the full one; frame mode only has the
 * window's samples. */
static void plan_tile(const flipaa_frame *fr, const flipaa_rect *tile, fa_tile_plan *pl)
{
	flipaa_rect bound = fr->win, dec = *tile;
	pl->tile = *tile;
	pl->one_pass = fr->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME;
	if (pl->one_pass) {
		bound.x0 = 0; bound.y0 = 0; bound.x1 = fr->width; bound.y1 = fr->height;
	}
	if (fr->cfg.flags & FLIPAA_FLAG_BLOCK2X2) {
		dec.x0 = fa_imax(dec.x0 & ~1, bound.x0);
		dec.y0 = fa_imax(dec.y0 & ~1, bound.y0);
		dec.x1 = fa_imin((dec.x1 + 1) & ~1, bound.x1);
		dec.y1 = fa_imin((dec.y1 + 1) & ~1, bound.y1);
	}
	pl->decide = dec;
}

/* Row j of the tile's primary samples for the resolve: their store indices
 * (sc->prim_idx, which refinement reads too), and each pixel's count of
 * finite ones in count[p], the weight of a pixel that is not refined.
 * Where the store has no transmit array and nothing non-finite the resolve
 * reads the store's records themselves; else the samples are gathered
 * into 4-float records (r, g, b, transmit; non-finite ones as 0).  Sets
 * the resolve job's sample source and returns k. */
static int gather_row(const flipaa_frame *fr, const fa_store *st, int x0, int j, int tw, fa_scratch *sc,
                      fa_resolve_job *job)
{
	size_t *idx = sc->prim_idx;
	int k = fa_row_indices(fr->cfg.primary, st, x0, j, tw, idx), s, p;
	const float *ta = fa_store_tarray(st);
	if (!ta && fa_store_all_finite(st)) {
		/* the common case: no transmit array, nothing non-finite */
		job->c = (const float *)(const void *)st->s;
		job->idx = idx;
		job->rec = 3;
		for (p = 0; p < tw; p++)
			sc->count[p] = (float)k;
		return k;
	}
	job->c = sc->prim_colour;
	job->idx = NULL;
	job->rec = FA_CH;
	for (p = 0; p < tw; p++)
		sc->count[p] = 0.0f;
	for (s = 0; s < k; s++) {
		float *c = sc->prim_colour + (size_t)s * FA_CH * tw;
		const size_t *ix = idx + (size_t)s * tw;
		for (p = 0; p < tw; p++, c += FA_CH) {
			const fa_stored *smp = &st->s[ix[p]];
			const float tv = fa_t_at(ta, ix[p]);
			int ok = !fa_stored_bad(smp, tv);
			c[0] = ok ? smp->c[0] : 0.0f;
			c[1] = ok ? smp->c[1] : 0.0f;
			c[2] = ok ? smp->c[2] : 0.0f;
			c[3] = ok ? tv : 0.0f;
			sc->count[p] += ok ? 1.0f : 0.0f;
		}
	}
	return k;
}

/* What the halos of row j's pixels share, set once per row: the sides
 * that have samples (left and right depend on the column only at the
 * image's ends), a neighbour's distance in the store, and the pattern
 * layouts of the row's two column parities. */
typedef struct halo_row {
	int left_from, right_below; /* a left neighbour where i > left_from, a right one where i < right_below */
	int up, down;
	size_t hstep, vstep;
	const fa_qlayout *lay[2];   /* by i & 1 */
	const float *ta;            /* the store's transmit array (fa_store_tarray) */
	int plain;                  /* no transmit array and every sample finite */
} halo_row;

static void halo_row_init(const flipaa_frame *fr, const fa_store *st, int j, halo_row *hr)
{
	const fa_class_range *hc = &st->cls[FA_CLASS_H], *vc = &st->cls[FA_CLASS_V];
	hr->left_from = hc->pos0;
	hr->right_below = hc->pos0 + hc->npos - 1;
	hr->up = j > vc->pos0;
	hr->down = j + 1 < vc->pos0 + vc->npos;
	hr->hstep = hc->pos_step;
	hr->vstep = vc->pos_step;
	hr->lay[0] = &fr->quad[(j & 1) << 1];
	hr->lay[1] = &fr->quad[1 | ((j & 1) << 1)];
	hr->ta = fa_store_tarray(st);
	hr->plain = !hr->ta && fa_store_all_finite(st);
}

/* The halo of column p (image column i) of the row gather_row took
 * (FA_HALO_*, fa_pixel), found from the row's store indices idx (k slots
 * of n): FLIPTRI's slot 0 is the H sample, whose neighbours on its line are
 * one position step away, slot 1 the V sample.  at[h] is set where ok[h],
 * where the image has that sample. */
static void halo_indices(const halo_row *hr, const size_t *idx, int n, int p, int i, size_t at[4], int ok[4])
{
	const size_t hi = idx[p], vi = idx[(size_t)n + p];
	ok[FA_HALO_LEFT] = i > hr->left_from;
	ok[FA_HALO_RIGHT] = i < hr->right_below;
	ok[FA_HALO_UP] = hr->up;
	ok[FA_HALO_DOWN] = hr->down;
	at[FA_HALO_LEFT] = hi - hr->hstep;
	at[FA_HALO_RIGHT] = hi + hr->hstep;
	at[FA_HALO_UP] = vi - hr->vstep;
	at[FA_HALO_DOWN] = vi + hr->vstep;
}

/* The encoding of finite store sample idx, through the call's memo (ta:
 * the store's transmit array). */
static inline const uint16_t *memo_encode(const flipaa_frame *fr, const fa_store *st, const float *ta, const fa_scratch *sc,
                                          size_t idx)
{
	fa_memo_entry *m = &sc->memo[idx & sc->memo_mask];
	if (m->key != idx) {
		fa_encode_stored(fr, &st->s[idx], fa_t_at(ta, idx), m->e);
		m->key = idx;
	}
	return m->e;
}

/* fa_expand_sample of store sample idx, its encoding through the memo;
 * plain (halo_row): no transmit array and every sample finite, so the
 * transmit is 0 and the sample finite without looking. */
static inline void memo_expand(const flipaa_frame *fr, const fa_store *st, const float *ta, int plain,
                               const fa_scratch *sc, size_t idx, fa_sample *s)
{
	const fa_stored *smp = &st->s[idx];
	memcpy(s->c, smp->c, sizeof smp->c);
	if (plain) {
		s->c[FA_CH_TRANSMIT] = 0.0f;
		s->bad = 0;
		memcpy(s->e, memo_encode(fr, st, ta, sc, idx), sizeof s->e);
		return;
	}
	s->c[FA_CH_TRANSMIT] = fa_t_at(ta, idx);
	s->bad = (uint8_t)fa_stored_bad(smp, s->c[FA_CH_TRANSMIT]);
	if (s->bad)
		memset(s->e, 0, sizeof s->e);
	else
		memcpy(s->e, memo_encode(fr, st, ta, sc, idx), sizeof s->e);
}

/* A pixel to refine, column p of the row gather_row took: its primary
 * samples with their encoding (the strategies' view, kept in *full). */
static void gather_refined(const flipaa_frame *fr, const fa_store *st, const halo_row *hr, int x, int j, int p,
                           int tw, int k, const fa_scratch *sc, fa_pixel *px, fa_sample full[4])
{
	int s;
	px->i = x;
	px->j = j;
	px->k = k;
	for (s = 0; s < k; s++)
		memo_expand(fr, st, hr->ta, hr->plain, sc, sc->prim_idx[(size_t)s * tw + p], &full[s]);
	/* k is 3 or 4 (fa_pixel_refs): the slots by hand, where the loop
	 * to 4 measured dearer */
	px->prim[0] = &full[0];
	px->prim[1] = &full[1];
	px->prim[2] = &full[2];
	px->prim[3] = k > 3 ? &full[3] : NULL;
	memset(px->halo_ok, 0, sizeof px->halo_ok);
	if (fr->halo) {
		size_t at[4];
		int ok[4];
		halo_indices(hr, sc->prim_idx, tw, p, x, at, ok);
		for (s = 0; s < 4; s++) {
			px->halo_ok[s] = (uint8_t)ok[s];
			if (ok[s])
				memo_expand(fr, st, hr->ta, hr->plain, sc, at[s], &px->halo[s]);
			else   /* halo_quadrants reads its encoding (and then leaves it) */
				memset(px->halo[s].e, 0, sizeof px->halo[s].e);
		}
	}
}

/* Two stored colours, bit for bit the same. */
static int same_colour(const fa_stored *a, const fa_stored *b)
{
	uint64_t a01, b01;
	uint32_t a2, b2;
	memcpy(&a01, a->c, sizeof a01);
	memcpy(&b01, b->c, sizeof b01);
	memcpy(&a2, &a->c[2], sizeof a2);
	memcpy(&b2, &b->c[2], sizeof b2);
	return ((a01 ^ b01) | (uint64_t)(a2 ^ b2)) == 0;
}

/* Two stored colours with their transmits, bit for bit the same. */
static int same_bits(const fa_stored *a, float ta, const fa_stored *b, float tb)
{
	return fa_bits_of(ta) == fa_bits_of(tb) && same_colour(a, b);
}

/* FLIPAA_FLAG_HALO for a pixel that is not refined, column p of the row
 * gather_row took: does a halo sample differ from the pixel's primary
 * nearest to it by more than the escalation threshold?  Every pixel of the
 * image asks, so two samples of the same colour, most pairs of a flat
 * region, are passed over without encoding them: their gradient is 0. */
static int halo_refines(const flipaa_frame *fr, const fa_store *st, const halo_row *hr, const fa_scratch *sc,
                        int n, int p, int i)
{
	const fa_qlayout *lay = hr->lay[i & 1];
	const float *tarr = hr->ta;
	const size_t *idx = sc->prim_idx;
	size_t at[4];
	int ok[4], h;
	halo_indices(hr, idx, n, p, i, at, ok);
	for (h = 0; h < 4; h++) {
		const size_t ia = idx[(size_t)lay->halo_prim[h] * n + p];
		uint16_t ea[4];
		float ta, tb;
		if (!ok[h])
			continue; /* outside the image */
		if (hr->plain) {
			/* transmits all 0, nothing non-finite */
			if (same_colour(&st->s[ia], &st->s[at[h]]))
				continue;
		} else {
			ta = fa_t_at(tarr, ia);
			tb = fa_t_at(tarr, at[h]);
			if (same_bits(&st->s[ia], ta, &st->s[at[h]], tb) || fa_stored_bad(&st->s[ia], ta) ||
			    fa_stored_bad(&st->s[at[h]], tb))
				continue;
		}
		/* a copy: b's look-up may take a's entry */
		memcpy(ea, memo_encode(fr, st, tarr, sc, ia), sizeof ea);
		if ((uint64_t)fa_gradient(ea, memo_encode(fr, st, tarr, sc, at[h])) > fr->escalate_above)
			return 1;
	}
	return 0;
}

/* With the halo test on, render_row's pixel loop passes over a pixel that
 * has FA_DECIDE_FLAT among four FA_DECIDE_FLAT neighbours and no REFINE,
 * OBJECT or QUIET bit (nothing to count, nothing to refine).  From column
 * p on, this passes over such pixels eight at a time, while a whole run of
 * eight qualifies and ends at or before `end`; returns the first column
 * not passed.  The caller guarantees drow[p - 1] .. drow[end] readable and
 * dup, ddown set. */
static int skip_flat(const uint8_t *drow, const uint8_t *dup, const uint8_t *ddown, int p, int end)
{
	const uint64_t ones = 0x0101010101010101u;
	const uint64_t flat = ones * FA_DECIDE_FLAT, busy = ones * (FA_DECIDE_REFINE | FA_DECIDE_OBJECT | FA_DECIDE_QUIET);
	while (p + 8 <= end) {
		uint64_t l, c, r, u, d;
		memcpy(&l, drow + p - 1, 8);
		memcpy(&c, drow + p, 8);
		memcpy(&r, drow + p + 1, 8);
		memcpy(&u, dup + p, 8);
		memcpy(&d, ddown + p, 8);
		if ((l & c & r & u & d & flat) != flat || (c & busy))
			break;
		p += 8;
	}
	return p;
}

/* Row j of the tile: gather, refine where the decisions say so, weigh and
 * resolve into the staged output.  A pixel that is not refined resolves
 * to the box of its finite primaries (weight 1 each, nothing added). */
static flipaa_status render_row(const flipaa_frame *fr, const fa_store *st, const fa_tile_plan *pl,
                                int j, const fa_tracer *tr, void *call, fa_scratch *sc, int want_counts)
{
	const flipaa_rect *tile = &pl->tile;
	int tw = tile->x1 - tile->x0, p, k, ch, scan_from, flat_end;
	/* frame mode decided the whole window once; one-pass modes the tile's
	 * decision rectangle */
	const flipaa_rect *dr = pl->one_pass ? &pl->decide : &fr->win;
	const uint8_t *drow = (pl->one_pass ? sc->decision : fr->decision) +
	                      (size_t)(j - dr->y0) * (size_t)(dr->x1 - dr->x0) + (size_t)(tile->x0 - dr->x0);
	const size_t dstride = (size_t)(dr->x1 - dr->x0);
	/* the rows above and below in the decisions, where they have them */
	const uint8_t *dup = j > dr->y0 ? drow - dstride : NULL, *ddown = j + 1 < dr->y1 ? drow + dstride : NULL;
	const int cx = tile->x0 - dr->x0;
	/* FLIPAA_FLAG_HALO's test of the pixels left alone (below) */
	const int halo_test = fr->halo && !(fr->cfg.flags & FLIPAA_FLAG_TEXTURE_GRADIENT);
	uint8_t *counts = sc->counts + (size_t)(j - tile->y0) * tw;
	fa_resolve_job job;
	halo_row hr;
	k = gather_row(fr, st, tile->x0, j, tw, sc, &job);
	halo_row_init(fr, st, j, &hr);
	memset(sc->refined_sum, 0, (size_t)FA_CH * tw * sizeof *sc->refined_sum);
	/* two loops, so the first is a vector one */
	for (p = 0; p < tw; p++)
		sc->prim_weight[p] = 1.0f;
	if (want_counts)
		for (p = 0; p < tw; p++)
			counts[p] = (uint8_t)sc->count[p];
	/* skip_flat's columns: a left and a right neighbour in the decisions
	 * (the window's, or the tile's decision rectangle) */
	scan_from = fa_imax(0, 1 - cx);
	flat_end = fa_imin(tw, (int)dstride - cx - 1);
	for (p = 0; p < tw; p++) {
		int finite_prims;
		fa_pixel px;
		fa_sample full[4];
		fa_refined ref;
		flipaa_status status;
		if (drow[p] & FA_DECIDE_OBJECT)
			tr->stats->pixels_object_edge++;
		if (drow[p] & FA_DECIDE_QUIET)
			tr->stats->pixels_texture_quiet++;
		if (!fr->refiner)
			continue;
		if (!(drow[p] & FA_DECIDE_REFINE)) {
			/* FLIPAA_FLAG_HALO: a pixel its block left alone is refined
			 * where its halo differs from its nearest primary by more
			 * than the escalation threshold (a neighbour's edge sample
			 * sees what its own three do not); not where detection
			 * compares texture-aware colours, which this would undo */
			if (!halo_test)
				continue;
			/* a flat pixel among flat neighbours: its halo samples
			 * have its encoding (FA_DECIDE_FLAT) */
			if ((drow[p] & FA_DECIDE_FLAT) && dup && ddown && cx + p > 0 && cx + p + 1 < (int)dstride &&
			    (drow[p - 1] & dup[p] & ddown[p] & drow[p + 1] & FA_DECIDE_FLAT)) {
				/* and the run of such pixels after it, eight at a
				 * time; where eight fail, the next eight go one by one */
				if (p + 1 >= scan_from) {
					int q = skip_flat(drow, dup, ddown, p + 1, flat_end);
					scan_from = q == p + 1 ? q + 8 : q;
					p = q - 1;
				}
				continue;
			}
			if (!halo_refines(fr, st, &hr, sc, tw, p, tile->x0 + p))
				continue;
		}
		gather_refined(fr, st, &hr, tile->x0 + p, j, p, tw, k, sc, &px, full);
		px.by_halo = !(drow[p] & FA_DECIDE_REFINE);
		finite_prims = (int)sc->count[p];
		memset(&ref, 0, sizeof ref);
		tr->stats->pixels_refined++;
		status = fr->refiner->refine(fr, tr, call, &px, &ref);
		if (status != FLIPAA_OK)
			return status;
		if (ref.escalated)
			tr->stats->pixels_escalated++;
		for (ch = 0; ch < FA_CH; ch++)
			sc->refined_sum[p * FA_CH + ch] = ref.sum[ch];
		if (ref.own_primaries) {
			sc->prim_weight[p] = 0.0f;
			sc->count[p] = ref.weight;
			finite_prims = 0;
		} else if (ref.samples > 0) {
			sc->prim_weight[p] = (float)fr->cfg.primary_weight;
			sc->count[p] = (float)finite_prims * sc->prim_weight[p] + ref.weight;
		}
		if (want_counts)
			counts[p] = (uint8_t)fa_imin(finite_prims + ref.samples, 255);
	}
	job.n = tw;
	job.k = k;
	job.rsum = sc->refined_sum;
	job.count = sc->count;
	job.pw = sc->prim_weight;
	job.out = sc->out + (size_t)(j - tile->y0) * tw * 5;
	fr->k->resolve(&job);
	return FLIPAA_OK;
}

static flipaa_status check_tile_call(const flipaa_frame *frame, const flipaa_rect *tile,
                                     flipaa_trace_fn trace, const float *out, size_t out_stride,
                                     const uint8_t *counts, size_t counts_stride)
{
	size_t tw;
	if (!frame || !tile || !trace || !out)
		return FLIPAA_ERROR_NULL;
	if (!fa_rect_valid(tile) || !fa_rect_inside(tile, &frame->win))
		return FLIPAA_ERROR_RECT;
	tw = (size_t)(tile->x1 - tile->x0);
	if (out_stride < tw * 5 || (counts && counts_stride < tw))
		return FLIPAA_ERROR_STRIDE;
	if (frame->cfg.threshold_mode == FLIPAA_THRESHOLD_FRAME && !frame->presample_done)
		return FLIPAA_ERROR_STATE;
	/* a tile over window rows rendered in full overlaps an earlier tile,
	 * and their store rows may be given back already (fa_rows_rendered) */
	if (frame->rows_left && tile->y0 - frame->win.y0 < atomic_load(&frame->rows_done))
		return FLIPAA_ERROR_RECT;
	return FLIPAA_OK;
}

flipaa_status flipaa_render_tile(flipaa_frame *frame, const flipaa_rect *tile,
                                 flipaa_trace_fn trace, void *user,
                                 float *out, size_t out_stride,
                                 uint8_t *counts, size_t counts_stride,
                                 flipaa_stats *stats)
{
	const flipaa_config *cfg;
	flipaa_stats local;
	fa_tracer tr;
	fa_tile_plan pl;
	fa_store own_store, *st;
	fa_scratch_size size;
	fa_scratch sc;
	void *call = NULL;
	flipaa_status status = check_tile_call(frame, tile, trace, out, out_stride, counts, counts_stride);
	int tw, th, j;
	uint64_t gsum = 0, gcount = 0;

	if (status != FLIPAA_OK)
		return status;
	cfg = &frame->cfg;
	plan_tile(frame, tile, &pl);
	tw = tile->x1 - tile->x0;
	th = tile->y1 - tile->y0;
	memset(&local, 0, sizeof local);
	fa_tracer_init(&tr, trace, user, &local);

	memset(&own_store, 0, sizeof own_store);
	if (pl.one_pass) {
		flipaa_rect image = { 0, 0, frame->width, frame->height };
		fa_store_ranges(cfg->primary, &pl.decide, fa_halo_on(cfg) ? &image : NULL, &own_store);
	}
	memset(&size, 0, sizeof size);
	if (pl.one_pass) {
		size.row = (size_t)(pl.decide.x1 - pl.decide.x0);
		size.decide = size.row * (size_t)(pl.decide.y1 - pl.decide.y0);
	}
	size.resolve = (size_t)tw;
	size.tile = (size_t)tw * (size_t)th;
	size.samples = pl.one_pass ? own_store.count : 0;
	/* the memo holds the three rows of samples a row's halos read */
	for (size.memo = 64; size.memo < 8 * (size_t)tw; size.memo <<= 1)
		;
	status = fa_scratch_alloc(cfg, &size, &sc);
	if (status != FLIPAA_OK)
		return status;
	if (frame->refiner && frame->refiner->begin) {
		status = frame->refiner->begin(frame, &call);
		if (status != FLIPAA_OK)
			goto done;
	}

	if (pl.one_pass) {
		own_store.s = sc.samples;
		/* a tile's own store always has its transmits: the scratch is small */
		atomic_init(&own_store.t, sc.samples_t);
		atomic_init(&own_store.nonfinite, 0);
		own_store.aux = sc.aux;
		status = fa_trace_store(frame, &own_store, NULL, &tr);
		if (status != FLIPAA_OK)
			goto done;
		st = &own_store;
		fa_decide(frame, st, &pl.decide, tile, &sc, &gsum, &gcount);
	} else {
		st = &frame->store;
	}
	for (j = tile->y0; j < tile->y1; j++) {
		status = render_row(frame, st, &pl, j, &tr, call, &sc, counts != NULL);
		if (status != FLIPAA_OK)
			goto done;
	}
	for (j = 0; j < th; j++) {
		memcpy(out + (size_t)j * out_stride, sc.out + (size_t)j * tw * 5, (size_t)tw * 5 * sizeof *out);
		if (counts)
			memcpy(counts + (size_t)j * counts_stride, sc.counts + (size_t)j * tw, (size_t)tw);
	}
	local.pixels += (uint64_t)tw * (uint64_t)th;
	if (pl.one_pass) {
		atomic_fetch_add(&frame->grad_sum, gsum);
		atomic_fetch_add(&frame->grad_count, gcount);
	} else {
		fa_rows_rendered(frame, tile);
	}

done:
	if (call)
		frame->refiner->end(frame, call);
	fa_scratch_free(cfg, &sc);
	if (stats)
		flipaa_stats_add(stats, &local);
	return status;
}
