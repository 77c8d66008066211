/*
 * fuzz_frame.c - libFuzzer target: one whole frame from arbitrary bytes.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * The input chooses a configuration (including values outside the
 * documented ranges), an image of up to 64x64 pixels, a window, two random
 * tilings (pass 1 and pass 2), the tile order, output strides, a scene whose
 * colours come from the input bytes (NaN, Inf, denormals, huge values), an
 * optional failing allocator and an optional aborting callback.  It runs the
 * complete presample / finish / render sequence and checks:
 *
 *  - every status is OK or the documented error for the situation;
 *  - a bad configuration is refused by frame_create with the status
 *    config_check gives;
 *  - packets are well formed (valid lanes -1/0, `active` matches, lanes
 *    inside the image);
 *  - the stats of every call match what the callback saw;
 *  - FRAME mode traces every unique primary sample exactly once;
 *  - every pixel of the window is written, nothing outside the tile
 *    rectangles of the output and count buffers is;
 *  - counts equal primary + extra samples of the pixel;
 *  - output is finite, and inside the range of the traced colours, whenever
 *    every traced colour was finite and |c| <= 1e30;
 *  - the threshold follows the mode (fixed, clamped mean);
 *  - an aborted tile writes no output;
 *  - the image, counts, threshold and mean do not depend on the tiling,
 *    tile order or ISA (compared with one scalar whole-window tile);
 *  - every allocation is freed.
 */
#include "fuzz_common.h"

#define FZ_MAXDIM 64
#define FZ_MAXTILES 16
#define FZ_MAXPAL 8
#define FZ_SENTINEL 0x7fa5a5a5u /* a signalling NaN the kernel cannot produce */
#define FZ_CSENTINEL 0xA5u

/* ---- the scene ---------------------------------------------------------- */
typedef struct fz_scene {
	float pal[FZ_MAXPAL][5];
	int npal;
	int pattern;      /* 0 noise, 1 stripes, 2 half-plane edge, 3 constant */
	uint32_t seed;
	double stripe;    /* stripe width / edge direction */
} fz_scene;

static uint32_t fz_hash_pos(double x, double y, uint32_t seed)
{
	uint64_t a, b, h;
	memcpy(&a, &x, sizeof a);
	memcpy(&b, &y, sizeof b);
	h = (a + seed) * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
	h ^= h >> 29;
	h *= 0xBF58476D1CE4E5B9ull;
	h ^= h >> 32;
	return (uint32_t)h;
}

/* The colour is a pure function of the position: any tiling must give the
 * same image. */
static const float *fz_colour(const fz_scene *sc, double x, double y)
{
	int idx = 0;
	switch (sc->pattern) {
	case 0:
		idx = (int)(fz_hash_pos(x, y, sc->seed) % (uint32_t)sc->npal);
		break;
	case 1:
		idx = (int)((uint32_t)(int)floor(x / sc->stripe + 1000.0) % (uint32_t)sc->npal);
		break;
	case 2:
		idx = x * sc->stripe + y > 0.5 * FZ_MAXDIM * (1.0 + sc->stripe) ? sc->npal - 1 : 0;
		break;
	default:
		idx = 0;
		break;
	}
	return sc->pal[idx];
}

static float fz_channel(fz_in *in)
{
	static const float special[] = {
		NAN, INFINITY, -INFINITY, 1e-40f, -1e-40f, 1.17549435e-38f, -0.0f, 0.0f,
		1e30f, -1e30f, 3.4e38f, 1.0f, 0.99999994f, 1.0000001f, 2.0f, -1.0f, 1e-7f
	};
	uint8_t b = fz_u8(in);
	if (b < 160)
		return (float)fz_u8(in) / 255.0f;
	if (b < 240)
		return special[b % (sizeof special / sizeof special[0])];
	return fz_f32_bits(in);
}

/* ---- the trace callback ------------------------------------------------- */
typedef struct fz_ctx {
	const fz_scene *sc;
	int W, H;
	long abort_after;        /* abort when more packets than this; <0 never */
	long calls;
	uint64_t packets, lanes, prim, ref, esc, nonfinite;
	int wild;                /* a colour was non-finite or |c| > 1e30 */
	float lo[5], hi[5];
	int have_range;
	int record;              /* record primary positions */
	double (*pos)[2];
	size_t npos, cappos;
	uint16_t extra[FZ_MAXDIM * FZ_MAXDIM]; /* refine + escalate lanes per pixel */
	int tree;                /* FLIPAA_REFINE_TREE: a packet's points lie on
	                            its pixel's border too, and neighbours share
	                            them: no attribution to one pixel */
} fz_ctx;

static int fz_trace(const flipaa_trace_args *a)
{
	fz_ctx *c = (fz_ctx *)a->user;
	int l, n = 0;
	double mx = 0.0, my = 0.0;
	FZ_CHECK(a->valid && a->x && a->y && a->r && a->g && a->b && a->f && a->t);
	FZ_CHECK(a->kind <= FLIPAA_RAYS_ESCALATE);
	FZ_CHECK(a->active >= 1 && a->active <= 4);
	for (l = 0; l < 4; l++) {
		FZ_CHECK(a->valid[l] == 0 || a->valid[l] == -1);
		n += a->valid[l] != 0;
	}
	FZ_CHECK(n == a->active);
	c->calls++;
	if (c->abort_after >= 0 && c->calls > c->abort_after)
		return 1;
	c->packets++;
	c->lanes += (uint64_t)n;
	for (l = 0; l < 4; l++) {
		const float *col;
		int ch, bad = 0;
		if (!a->valid[l]) {
			/* the kernel must ignore whatever we leave in inactive lanes */
			a->r[l] = a->g[l] = a->b[l] = a->f[l] = a->t[l] = NAN;
			continue;
		}
		FZ_CHECK(isfinite(a->x[l]) && isfinite(a->y[l]));
		FZ_CHECK(a->x[l] >= -0.5 && a->x[l] <= c->W - 0.5);
		FZ_CHECK(a->y[l] >= -0.5 && a->y[l] <= c->H - 0.5);
		mx += a->x[l];
		my += a->y[l];
		col = fz_colour(c->sc, a->x[l], a->y[l]);
		a->r[l] = col[0]; a->g[l] = col[1]; a->b[l] = col[2]; a->f[l] = col[3]; a->t[l] = col[4];
		for (ch = 0; ch < 5; ch++) {
			if (!isfinite(col[ch]))
				bad = 1;
			else if (fabsf(col[ch]) > 1e30f)
				c->wild = 1;
		}
		if (bad) {
			c->nonfinite++;
			c->wild = 1;
		} else {
			for (ch = 0; ch < 5; ch++) {
				if (!c->have_range || col[ch] < c->lo[ch]) c->lo[ch] = col[ch];
				if (!c->have_range || col[ch] > c->hi[ch]) c->hi[ch] = col[ch];
			}
			c->have_range = 1;
		}
		if (a->kind == FLIPAA_RAYS_PRIMARY && c->record && c->npos < c->cappos) {
			c->pos[c->npos][0] = a->x[l];
			c->pos[c->npos][1] = a->y[l];
			c->npos++;
		}
	}
	if (a->kind == FLIPAA_RAYS_PRIMARY) {
		c->prim += (uint64_t)n;
	} else {
		/* a refinement packet serves one pixel: the one its lanes surround */
		int i = (int)floor(mx / n + 0.5), j = (int)floor(my / n + 0.5);
		if (!c->tree) {
			FZ_CHECK(i >= 0 && i < c->W && j >= 0 && j < c->H);
			c->extra[j * c->W + i] = (uint16_t)(c->extra[j * c->W + i] + n);
		}
		if (a->kind == FLIPAA_RAYS_REFINE)
			c->ref += (uint64_t)n;
		else
			c->esc += (uint64_t)n;
	}
	return 0;
}

/* ---- a counting allocator that can fail --------------------------------- */
typedef struct fz_alloc {
	long left;   /* allocations that still succeed; <0 unlimited */
	long live;
} fz_alloc;

static void *fz_alloc_fn(void *opaque, size_t size)
{
	fz_alloc *a = (fz_alloc *)opaque;
	void *p;
	if (a->left == 0)
		return NULL;
	if (a->left > 0)
		a->left--;
	p = malloc(size);
	if (p)
		a->live++;
	return p;
}

static void fz_free_fn(void *opaque, void *ptr)
{
	fz_alloc *a = (fz_alloc *)opaque;
	FZ_CHECK(ptr != NULL);
	a->live--;
	free(ptr);
}

/* ---- tilings ------------------------------------------------------------ */
static int fz_tiling(fz_in *in, const flipaa_rect *win, flipaa_rect *t)
{
	int n = 1, step, q;
	t[0] = *win;
	for (step = 0; step < FZ_MAXTILES - 1; step++) {
		uint8_t b = fz_u8(in);
		flipaa_rect r;
		int w, h, cut;
		if (b < 48)
			break;
		q = b % n;
		r = t[q];
		w = r.x1 - r.x0;
		h = r.y1 - r.y0;
		if ((b & 1) ? w < 2 : h < 2)
			continue;
		cut = fz_u8(in);
		t[n] = r;
		if (b & 1) {
			cut = r.x0 + 1 + cut % (w - 1);
			t[q].x1 = cut;
			t[n].x0 = cut;
		} else {
			cut = r.y0 + 1 + cut % (h - 1);
			t[q].y1 = cut;
			t[n].y0 = cut;
		}
		n++;
	}
	/* tile order */
	for (q = n - 1; q > 0; q--) {
		int o = fz_u8(in) % (q + 1);
		flipaa_rect tmp = t[q];
		t[q] = t[o];
		t[o] = tmp;
	}
	return n;
}

/* ---- one frame ---------------------------------------------------------- */
typedef struct fz_run {
	const flipaa_config *cfg;
	int W, H;
	const flipaa_rect *win;      /* never NULL here */
	int pass_null_window;
	const flipaa_rect *ta, *tb;  /* pass-1 and pass-2 tilings */
	int na, nb;
	size_t ostride, cstride;     /* floats / bytes per output row */
	int use_counts, use_stats;
	int set_prev;
	double prev_mean;
	fz_ctx *ctx;
	/* results */
	float *out;
	uint8_t *counts;
	double threshold, mean;
	int have_mean;
	int complete;                /* every call succeeded */
} fz_run;

static int fz_cmp_pos(const void *pa, const void *pb)
{
	const double *a = (const double *)pa, *b = (const double *)pb;
	if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
	if (a[1] != b[1]) return a[1] < b[1] ? -1 : 1;
	return 0;
}

static double fz_clamp_threshold(const flipaa_config *cfg, double t)
{
	if (t < cfg->threshold_floor) t = cfg->threshold_floor;
	if (t > cfg->threshold_cap) t = cfg->threshold_cap;
	return t;
}

static int fz_points(flipaa_refine r)
{
	return r == FLIPAA_REFINE_RGSS4 ? 4 : r == FLIPAA_REFINE_NROOKS16 ? 16 : 0;
}

static uint32_t fz_fbits(float f)
{
	uint32_t u;
	memcpy(&u, &f, sizeof u);
	return u;
}

/* Was every float / count of tile t left untouched? */
static int fz_tile_untouched(const fz_run *r, const flipaa_rect *t)
{
	int x, y, ch;
	for (y = t->y0; y < t->y1; y++)
		for (x = t->x0; x < t->x1; x++) {
			size_t o = (size_t)(y - r->win->y0) * r->ostride + (size_t)(x - r->win->x0) * 5;
			for (ch = 0; ch < 5; ch++)
				if (fz_fbits(r->out[o + ch]) != FZ_SENTINEL)
					return 0;
			if (r->use_counts &&
			    r->counts[(size_t)(y - r->win->y0) * r->cstride + (size_t)(x - r->win->x0)] != FZ_CSENTINEL)
				return 0;
		}
	return 1;
}


/* FLIPAA_FLAG_HALO (where it applies: FLIPTRI, RGSS-4 or N-rooks, an
 * escalation) adds the H samples one position outside the window on every
 * H line and the V samples one outside on every V line, inside the image */
static int fz_halo(const flipaa_config *cfg)
{
	return (cfg->flags & FLIPAA_FLAG_HALO) && cfg->primary == FLIPAA_PRIMARY_FLIPTRI &&
	       (cfg->refine == FLIPAA_REFINE_RGSS4 || cfg->refine == FLIPAA_REFINE_NROOKS16) &&
	       cfg->escalate != FLIPAA_REFINE_NONE;
}

static uint64_t fz_halo_ring(const flipaa_config *cfg, const flipaa_rect *w, int W, int H)
{
	uint64_t hl, vl;
	if (!fz_halo(cfg))
		return 0;
	hl = (uint64_t)((w->y1 >> 1) - ((w->y0 + 1) >> 1) + 1);
	vl = (uint64_t)((w->x1 >> 1) - ((w->x0 + 1) >> 1) + 1);
	return hl * (uint64_t)((w->x0 > 0) + (w->x1 < W)) + vl * (uint64_t)((w->y0 > 0) + (w->y1 < H));
}

static flipaa_status fz_render_frame(fz_run *r)
{
	const flipaa_config *cfg = r->cfg;
	fz_ctx *c = r->ctx;
	const flipaa_rect *win = r->win;
	flipaa_frame *f = NULL;
	flipaa_status st;
	flipaa_stats s;
	double thr, m;
	int q, ww = win->x1 - win->x0, wh = win->y1 - win->y0;
	int k = cfg->primary == FLIPAA_PRIMARY_FLIPTRI ? 3 : 4;
	int frame_mode = cfg->threshold_mode == FLIPAA_THRESHOLD_FRAME;
	size_t i;

	r->complete = 0;
	r->have_mean = 0;
	for (i = 0; i < (size_t)wh * r->ostride; i++)
		memcpy(&r->out[i], &(uint32_t){ FZ_SENTINEL }, sizeof(float));
	memset(r->counts, FZ_CSENTINEL, (size_t)wh * r->cstride);
	memset(c->extra, 0, sizeof c->extra);

	st = flipaa_frame_create(cfg, r->W, r->H, r->pass_null_window ? NULL : win, &f);
	FZ_CHECK(fz_status_known(st));
	if (st != FLIPAA_OK) {
		FZ_CHECK(f == NULL);
		/* a valid configuration can only fail for want of memory or ISA */
		FZ_CHECK(st == FLIPAA_ERROR_NOMEM ||
		         (st == FLIPAA_ERROR_ISA && cfg->isa != FLIPAA_ISA_SCALAR && cfg->isa != FLIPAA_ISA_AUTO));
		return st;
	}
	FZ_CHECK(f != NULL);
	FZ_CHECK(flipaa_frame_isa(f) != FLIPAA_ISA_AUTO);
	FZ_CHECK(cfg->isa == FLIPAA_ISA_AUTO || flipaa_frame_isa(f) == cfg->isa);
	FZ_CHECK(flipaa_frame_bytes(f) > 0);
	if (frame_mode)
		FZ_CHECK(flipaa_frame_bytes(f) >= flipaa_unique_primary_samples(cfg->primary, win) * FLIPAA_SAMPLE_BYTES);

	if (frame_mode) {
		/* out of order calls */
		FZ_CHECK_STATUS(flipaa_frame_threshold(f, &thr), FLIPAA_ERROR_STATE);
		FZ_CHECK_STATUS(flipaa_frame_mean(f, &m), FLIPAA_ERROR_STATE);
		FZ_CHECK_STATUS(flipaa_frame_set_previous_mean(f, 0.5), FLIPAA_ERROR_STATE);
		FZ_CHECK_STATUS(flipaa_render_tile(f, win, fz_trace, c, r->out, r->ostride, NULL, 0, NULL),
		                FLIPAA_ERROR_STATE);
		FZ_CHECK(c->calls == 0);
		c->record = 1;
		for (q = 0; q < r->na; q++) {
			uint64_t p0 = c->packets, l0 = c->lanes, n0 = c->nonfinite, pr0 = c->prim;
			memset(&s, 0, sizeof s);
			st = flipaa_presample(f, &r->ta[q], fz_trace, c, r->use_stats ? &s : NULL);
			FZ_CHECK(fz_status_known(st));
			if (st == FLIPAA_ERROR_ABORTED || st == FLIPAA_ERROR_NOMEM)
				goto out;
			FZ_CHECK_STATUS(st, FLIPAA_OK);
			FZ_CHECK(c->ref == 0 && c->esc == 0);
			if (r->use_stats) {
				FZ_CHECK(s.packets == c->packets - p0);
				FZ_CHECK(s.active_lanes == c->lanes - l0);
				FZ_CHECK(s.primary_rays == c->prim - pr0);
				FZ_CHECK(s.nonfinite_samples == c->nonfinite - n0);
				FZ_CHECK(s.refine_rays == 0 && s.escalate_rays == 0 && s.pixels == 0);
				FZ_CHECK(s.pixels_refined == 0 && s.pixels_escalated == 0);
			}
		}
		c->record = 0;
		/* every unique primary sample exactly once: the window's, and with
		 * FLIPAA_FLAG_HALO the ring its border pixels compare */
		FZ_CHECK(c->prim == flipaa_unique_primary_samples(cfg->primary, win) + fz_halo_ring(cfg, win, r->W, r->H));
		FZ_CHECK(flipaa_frame_primary_samples(f) == c->prim);
		FZ_CHECK(c->npos == c->prim);
		qsort(c->pos, c->npos, sizeof c->pos[0], fz_cmp_pos);
		for (i = 1; i < c->npos; i++)
			if (fz_cmp_pos(c->pos[i - 1], c->pos[i]) == 0) {
				fprintf(stderr, "primary sample (%g, %g) traced twice\n", c->pos[i][0], c->pos[i][1]);
				FZ_CHECK(!"each unique primary sample traced once");
			}
		st = flipaa_frame_finish_presample(f);
		FZ_CHECK(fz_status_known(st));
		if (st == FLIPAA_ERROR_NOMEM)
			goto out;
		FZ_CHECK_STATUS(st, FLIPAA_OK);
		FZ_CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_ERROR_STATE);
		FZ_CHECK_STATUS(flipaa_presample(f, &r->ta[0], fz_trace, c, NULL), FLIPAA_ERROR_STATE);
		FZ_CHECK_STATUS(flipaa_frame_threshold(f, &thr), FLIPAA_OK);
		st = flipaa_frame_mean(f, &m);
		if (st == FLIPAA_OK) {
			FZ_CHECK(m >= 0.0 && m <= 4.0);
			FZ_CHECK(thr == fz_clamp_threshold(cfg, cfg->threshold_scale * m));
		} else {
			/* no pixel with only finite primary samples */
			FZ_CHECK_STATUS(st, FLIPAA_ERROR_STATE);
			FZ_CHECK(c->nonfinite > 0);
			FZ_CHECK(thr == fz_clamp_threshold(cfg, 0.0));
		}
	} else {
		double want;
		FZ_CHECK_STATUS(flipaa_presample(f, win, fz_trace, c, NULL), FLIPAA_ERROR_STATE);
		FZ_CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_ERROR_STATE);
		FZ_CHECK_STATUS(flipaa_frame_mean(f, &m), FLIPAA_ERROR_STATE);
		if (cfg->threshold_mode == FLIPAA_THRESHOLD_FIXED) {
			want = cfg->threshold_fixed;
			if (r->set_prev)
				FZ_CHECK_STATUS(flipaa_frame_set_previous_mean(f, r->prev_mean), FLIPAA_ERROR_STATE);
		} else {
			want = fz_clamp_threshold(cfg, cfg->threshold_fixed);
			if (r->set_prev) {
				st = flipaa_frame_set_previous_mean(f, r->prev_mean);
				if (r->prev_mean >= 0.0 && r->prev_mean <= 4.0) {
					FZ_CHECK_STATUS(st, FLIPAA_OK);
					want = fz_clamp_threshold(cfg, cfg->threshold_scale * r->prev_mean);
				} else {
					FZ_CHECK_STATUS(st, FLIPAA_ERROR_THRESHOLD);
				}
			}
		}
		FZ_CHECK_STATUS(flipaa_frame_threshold(f, &thr), FLIPAA_OK);
		FZ_CHECK(thr == want);
	}
	r->threshold = thr;

	/* pass 2 */
	for (q = 0; q < r->nb; q++) {
		const flipaa_rect *t = &r->tb[q];
		uint64_t p0 = c->packets, l0 = c->lanes, n0 = c->nonfinite, pr0 = c->prim, rf0 = c->ref, es0 = c->esc;
		float *o = r->out + (size_t)(t->y0 - win->y0) * r->ostride + (size_t)(t->x0 - win->x0) * 5;
		uint8_t *cn = r->use_counts ? r->counts + (size_t)(t->y0 - win->y0) * r->cstride + (size_t)(t->x0 - win->x0) : NULL;
		uint64_t area = (uint64_t)(t->x1 - t->x0) * (uint64_t)(t->y1 - t->y0);
		memset(&s, 0, sizeof s);
		st = flipaa_render_tile(f, t, fz_trace, c, o, r->ostride, cn, r->cstride, r->use_stats ? &s : NULL);
		FZ_CHECK(fz_status_known(st));
		if (st == FLIPAA_ERROR_ABORTED) {
			/* "returns FLIPAA_ERROR_ABORTED and writes no output" */
			if (!fz_tile_untouched(r, t) && !fz_skip("abort-output")) {
				fprintf(stderr, "aborted tile [%d,%d)x[%d,%d) wrote output\n", t->x0, t->x1, t->y0, t->y1);
				FZ_CHECK(!"an aborted tile call writes no output");
			}
			goto out;
		}
		if (st == FLIPAA_ERROR_NOMEM) {
			FZ_CHECK(fz_tile_untouched(r, t));
			goto out;
		}
		FZ_CHECK_STATUS(st, FLIPAA_OK);
		if (frame_mode)
			FZ_CHECK(c->prim == pr0);
		if (r->use_stats) {
			FZ_CHECK(s.pixels == area);
			FZ_CHECK(s.packets == c->packets - p0);
			FZ_CHECK(s.active_lanes == c->lanes - l0);
			FZ_CHECK(s.primary_rays == c->prim - pr0);
			FZ_CHECK(s.refine_rays == c->ref - rf0);
			FZ_CHECK(s.escalate_rays == c->esc - es0);
			FZ_CHECK(s.active_lanes == s.primary_rays + s.refine_rays + s.escalate_rays);
			FZ_CHECK(s.nonfinite_samples == c->nonfinite - n0);
			FZ_CHECK(s.pixels_refined <= s.pixels);
			FZ_CHECK(s.pixels_escalated <= s.pixels_refined);
			if (cfg->refine == FLIPAA_REFINE_TREE) {
				/* at most the 6 new points of the half-pixel level, and
				 * the finer points of a pixel's lattice below it */
				int side = (1 << cfg->tree_depth) + 1;
				FZ_CHECK(s.refine_rays <= s.pixels_refined * 6);
				FZ_CHECK(s.escalate_rays <= s.pixels_escalated * (uint64_t)(side * side - 9));
			} else if (s.refine_rays != s.pixels_refined * (uint64_t)fz_points(cfg->refine)) {
				FZ_CHECK(!"refine_rays == pixels_refined x pattern points");
			} else {
				/* the halo's corner samples: up to one per corner of a
				 * refined pixel, counted as escalation rays */
				const uint64_t corners = fz_halo(cfg) ? 4 * s.pixels_refined : 0;
				if (cfg->flags & FLIPAA_FLAG_QUADRANTS) {
					/* one to four quadrants' quarter of the pattern each */
					uint64_t quarter = (uint64_t)fz_points(cfg->escalate) / 4;
					FZ_CHECK(s.escalate_rays <= s.pixels_escalated * 4 * quarter + corners);
					FZ_CHECK(s.escalate_rays >= s.pixels_escalated * quarter);
					FZ_CHECK(corners || quarter == 0 || s.escalate_rays % quarter == 0);
				} else {
					FZ_CHECK(s.escalate_rays >= s.pixels_escalated * (uint64_t)fz_points(cfg->escalate));
					FZ_CHECK(s.escalate_rays <= s.pixels_escalated * (uint64_t)fz_points(cfg->escalate) + corners);
				}
			}
			if (!frame_mode)
				FZ_CHECK(s.primary_rays >= flipaa_unique_primary_samples(cfg->primary, t));
		}
	}

	/* every pixel written; the padding of both buffers untouched */
	{
		int x, y, ch;
		for (y = 0; y < wh; y++) {
			for (x = 0; x < ww; x++) {
				const float *px = r->out + (size_t)y * r->ostride + (size_t)x * 5;
				int extra = c->extra[(y + win->y0) * c->W + x + win->x0];
				for (ch = 0; ch < 5; ch++) {
					FZ_CHECK(fz_fbits(px[ch]) != FZ_SENTINEL);
					if (ch == 3) {
						/* filter: the library does not carry it (flipaa.h) */
						FZ_CHECK(px[ch] == 0.0f);
						continue;
					}
					if (!c->wild) {
						float tol = 1e-5f * fmaxf(fabsf(c->lo[ch]), fabsf(c->hi[ch])) + 1e-37f; /* + denormal rounding */
						FZ_CHECK(isfinite(px[ch]));
						FZ_CHECK(px[ch] >= c->lo[ch] - tol && px[ch] <= c->hi[ch] + tol);
					}
				}
				if (r->use_counts) {
					uint8_t n = r->counts[(size_t)y * r->cstride + x];
					if (c->tree) {
						/* a pixel's own lattice points, up to 255 */
						FZ_CHECK(n <= 255);
					} else if (c->nonfinite == 0) {
						FZ_CHECK(n >= 1);
						FZ_CHECK(n == k + extra);
					} else {
						FZ_CHECK(n <= k + extra);
					}
				}
			}
			for (x = ww * 5; x < (int)r->ostride; x++)
				FZ_CHECK(fz_fbits(r->out[(size_t)y * r->ostride + x]) == FZ_SENTINEL);
			if (r->use_counts)
				for (x = ww; x < (int)r->cstride; x++)
					FZ_CHECK(r->counts[(size_t)y * r->cstride + x] == FZ_CSENTINEL);
		}
	}
	st = flipaa_frame_mean(f, &m);
	if (st == FLIPAA_OK) {
		FZ_CHECK(m >= 0.0 && m <= 4.0);
		r->mean = m;
		r->have_mean = 1;
	} else {
		FZ_CHECK_STATUS(st, FLIPAA_ERROR_STATE);
		FZ_CHECK(c->nonfinite > 0);
	}
	FZ_CHECK_STATUS(flipaa_frame_threshold(f, &thr), FLIPAA_OK);
	FZ_CHECK(thr == r->threshold);
	r->complete = 1;
	st = FLIPAA_OK;
out:
	flipaa_frame_destroy(f);
	return st;
}

/* ---- the target --------------------------------------------------------- */

static int fz_same_float(float a, float b)
{
	return fz_fbits(a) == fz_fbits(b) || (isnan(a) && isnan(b));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	fz_in in = { data, size, 0 };
	flipaa_config cfg;
	flipaa_status want;
	fz_scene sc;
	fz_alloc al = { -1, 0 };
	fz_ctx *ctx;
	fz_run run;
	flipaa_rect win, ta[FZ_MAXTILES], tb[FZ_MAXTILES];
	flipaa_frame *f;
	int W, H, bad_size = 0, bad_window = 0, p, ch;
	uint8_t b;

	/* configuration */
	b = fz_u8(&in);
	if (b >= 250)
		FZ_CHECK_STATUS(flipaa_config_preset(&cfg, (flipaa_preset)(FLIPAA_PRESET_COUNT + b - 250)),
		                FLIPAA_ERROR_PRESET);
	FZ_CHECK_STATUS(flipaa_config_preset(&cfg, (flipaa_preset)(b % FLIPAA_PRESET_COUNT)), FLIPAA_OK);
	cfg.primary = (flipaa_primary)fz_enum(&in, 2, cfg.primary);
	cfg.refine = (flipaa_refine)fz_enum(&in, 3, cfg.refine);
	cfg.escalate = (flipaa_refine)fz_enum(&in, 3, cfg.escalate);
	cfg.threshold_mode = (flipaa_threshold_mode)fz_enum(&in, 3, cfg.threshold_mode);
	(void)fz_enum(&in, 3, 0); /* was the gradient metric: keeps the corpus's byte layout */
	cfg.isa = (flipaa_isa)fz_enum(&in, 4, cfg.isa);
	cfg.threshold_scale = fz_param(&in, cfg.threshold_scale);
	cfg.threshold_floor = fz_param(&in, cfg.threshold_floor);
	cfg.threshold_cap = fz_param(&in, cfg.threshold_cap);
	cfg.threshold_fixed = fz_param(&in, cfg.threshold_fixed);
	cfg.escalate_scale = fz_param(&in, cfg.escalate_scale);
	cfg.gamma = fz_param(&in, cfg.gamma);
	cfg.jitter = fz_param(&in, cfg.jitter);
	b = fz_u8(&in);
	if (b >= 128)
		cfg.flags = b >= 250 ? fz_u32(&in) : (unsigned)(b & FLIPAA_FLAGS_ALL);
	cfg.use_transmit = fz_u8(&in) & 1;
	b = fz_u8(&in);
	if (b >= 200) {
		al.left = b == 255 ? -1 : fz_u8(&in) % 8;
		cfg.allocator.alloc = fz_alloc_fn;
		cfg.allocator.free = b == 254 ? NULL : fz_free_fn; /* 254: half an allocator */
		cfg.allocator.opaque = &al;
	}

	/* image and window */
	W = 1 + fz_u8(&in) % FZ_MAXDIM;
	H = 1 + fz_u8(&in) % FZ_MAXDIM;
	win.x0 = 0; win.y0 = 0; win.x1 = W; win.y1 = H;
	b = fz_u8(&in);
	run.pass_null_window = b < 64;
	if (b >= 64) {
		win.x0 = fz_u8(&in) % W;
		win.x1 = win.x0 + 1 + fz_u8(&in) % (W - win.x0);
		win.y0 = fz_u8(&in) % H;
		win.y1 = win.y0 + 1 + fz_u8(&in) % (H - win.y0);
		if (b >= 250) {
			static const int bad[][4] = {
				{ 0, 0, 0, 1 }, { 1, 0, 0, 1 }, { -1, 0, 1, 1 }, { 0, 0, 65, 1 }, { 0, 0, 1, 65 },
				{ 0, -5, 1, -2 }
			};
			const int *bw = bad[b - 250];
			win.x0 = bw[0]; win.y0 = bw[1];
			win.x1 = bw[2] > 64 ? W + 1 : bw[2];
			win.y1 = bw[3] > 64 ? H + 1 : bw[3];
			bad_window = 1;
		}
	}
	b = fz_u8(&in);
	if (b >= 252) {
		static const int sizes[] = { 0, -1, FLIPAA_MAX_DIM + 1, -2147483647 - 1 };
		if (b & 1) W = sizes[b - 252]; else H = sizes[b - 252];
		bad_size = 1;
	}

	/* a bad configuration, size or window is refused up front */
	want = flipaa_config_check(&cfg);
	FZ_CHECK(fz_status_known(want));
	if (want == FLIPAA_OK && bad_size)
		want = FLIPAA_ERROR_SIZE;
	if (want == FLIPAA_OK && bad_window)
		want = FLIPAA_ERROR_RECT;
	if (want != FLIPAA_OK) {
		f = (flipaa_frame *)&al; /* must be overwritten with NULL */
		FZ_CHECK_STATUS(flipaa_frame_create(&cfg, W, H, run.pass_null_window ? NULL : &win, &f), want);
		FZ_CHECK(f == NULL);
		FZ_CHECK(al.live == 0);
		return 0;
	}

	/* the scene */
	memset(&sc, 0, sizeof sc);
	sc.npal = 1 + fz_u8(&in) % FZ_MAXPAL;
	for (p = 0; p < sc.npal; p++)
		for (ch = 0; ch < 5; ch++)
			sc.pal[p][ch] = fz_channel(&in);
	sc.pattern = fz_u8(&in) % 4;
	sc.seed = fz_u32(&in);
	sc.stripe = 0.25 + fz_u8(&in) / 16.0;

	ctx = (fz_ctx *)calloc(1, sizeof *ctx);
	FZ_CHECK(ctx != NULL);
	ctx->sc = &sc;
	ctx->W = W;
	ctx->tree = cfg.refine == FLIPAA_REFINE_TREE;
	ctx->H = H;
	b = fz_u8(&in);
	ctx->abort_after = b >= 232 ? (long)(fz_u16(&in) % 1024) : -1;
	ctx->cappos = (size_t)(W + 1) * (H + 1) * 2 + 16;
	ctx->pos = (double (*)[2])malloc(ctx->cappos * sizeof ctx->pos[0]);
	FZ_CHECK(ctx->pos != NULL);

	run.cfg = &cfg;
	run.W = W;
	run.H = H;
	run.win = &win;
	run.ostride = (size_t)(win.x1 - win.x0) * 5 + fz_u8(&in) % 4;
	run.cstride = (size_t)(win.x1 - win.x0) + fz_u8(&in) % 4;
	b = fz_u8(&in);
	run.use_counts = !(b & 1);
	run.use_stats = !(b & 2);
	run.set_prev = (b & 4) != 0;
	run.prev_mean = fz_param(&in, 0.05);
	run.na = fz_tiling(&in, &win, ta);
	run.nb = fz_tiling(&in, &win, tb);
	run.ta = ta;
	run.tb = tb;
	run.ctx = ctx;
	run.out = (float *)malloc((size_t)(win.y1 - win.y0) * run.ostride * sizeof(float));
	run.counts = (uint8_t *)malloc((size_t)(win.y1 - win.y0) * run.cstride);
	FZ_CHECK(run.out && run.counts);

	fz_render_frame(&run);
	FZ_CHECK(al.live == 0);

	/* the same frame as one scalar tile must give the same bits */
	if (run.complete) {
		fz_run ref = run;
		flipaa_config rc = cfg;
		fz_ctx *rctx = (fz_ctx *)calloc(1, sizeof *rctx);
		int y, x;
		FZ_CHECK(rctx != NULL);
		*rctx = *ctx;
		rctx->abort_after = -1;
		rctx->calls = 0;
		rctx->packets = rctx->lanes = rctx->prim = rctx->ref = rctx->esc = rctx->nonfinite = 0;
		rctx->npos = 0;
		rc.isa = FLIPAA_ISA_SCALAR;
		memset(&rc.allocator, 0, sizeof rc.allocator);
		ref.cfg = &rc;
		ref.ctx = rctx;
		ref.ta = ref.tb = &win;
		ref.na = ref.nb = 1;
		ref.out = (float *)malloc((size_t)(win.y1 - win.y0) * run.ostride * sizeof(float));
		ref.counts = (uint8_t *)malloc((size_t)(win.y1 - win.y0) * run.cstride);
		FZ_CHECK(ref.out && ref.counts);
		FZ_CHECK_STATUS(fz_render_frame(&ref), FLIPAA_OK);
		FZ_CHECK(ref.complete);
		for (y = 0; y < win.y1 - win.y0; y++)
			for (x = 0; x < (win.x1 - win.x0) * 5; x++) {
				size_t o = (size_t)y * run.ostride + x;
				if (!fz_same_float(run.out[o], ref.out[o])) {
					fprintf(stderr, "pixel (%d, %d) channel %d: tiled/ISA %d gives %a, scalar whole-window %a\n",
					        win.x0 + x / 5, win.y0 + y, x % 5, (int)cfg.isa, run.out[o], ref.out[o]);
					FZ_CHECK(!"image independent of tiling, order and ISA");
				}
			}
		if (run.use_counts)
			for (y = 0; y < win.y1 - win.y0; y++)
				FZ_CHECK(memcmp(run.counts + (size_t)y * run.cstride, ref.counts + (size_t)y * run.cstride,
				                (size_t)(win.x1 - win.x0)) == 0);
		FZ_CHECK(run.threshold == ref.threshold);
		FZ_CHECK(run.have_mean == ref.have_mean);
		FZ_CHECK(!run.have_mean || run.mean == ref.mean);
		if (cfg.threshold_mode == FLIPAA_THRESHOLD_FRAME)
			FZ_CHECK(rctx->prim == ctx->prim);
		free(ref.out);
		free(ref.counts);
		free(rctx);
	}

	free(run.out);
	free(run.counts);
	free(ctx->pos);
	free(ctx);
	return 0;
}
