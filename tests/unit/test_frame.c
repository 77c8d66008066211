/*
 * test_frame.c - frames and tiles: every sample traced once, identical
 * images for any tiling, thread count and partial render, thresholds,
 * non-finite samples, bad input, allocation failure and abort.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "testutil.h"

#include <pthread.h>
#include <stdatomic.h>

/* ---- every unique sample traced exactly once per frame ------------------ */
typedef struct rec {
	tu_scene sc;
	int64_t *keys;
	size_t n, cap;
	pthread_mutex_t lock;
} rec;

static int rec_trace(const flipaa_trace_args *a)
{
	rec *r = (rec *)a->user;
	int l;
	pthread_mutex_lock(&r->lock);
	for (l = 0; l < 4; l++) {
		if (!a->valid[l])
			continue;
		if (a->kind == FLIPAA_RAYS_PRIMARY && r->n < r->cap)
			r->keys[r->n++] = ((int64_t)llround(a->x[l] * 4.0) + 8) * 1000003 + (int64_t)llround(a->y[l] * 4.0) + 8;
	}
	pthread_mutex_unlock(&r->lock);
	if (a->active < 1 || a->active > 4)
		tu_failures++;
	return tu_trace(&(flipaa_trace_args){ a->valid, a->x, a->y, a->r, a->g, a->b, a->f, a->t, a->kind, a->active, &r->sc });
}

static int cmp_i64(const void *a, const void *b)
{
	int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
	return x < y ? -1 : x > y;
}

static void traced_once(void)
{
	static const int sizes[][2] = { { 1, 1 }, { 1, 7 }, { 7, 1 }, { 3, 5 }, { 8, 8 }, { 13, 9 }, { 32, 32 } };
	static const flipaa_rect wins[] = { { 0, 0, 37, 29 }, { 1, 3, 30, 20 }, { 5, 2, 6, 3 }, { 2, 2, 4, 9 } };
	int prim, si, wi;
	/* prim 2: FLIPTRI with fast, whose FLIPAA_FLAG_HALO also traces, once,
	 * the H samples one position outside the window on each H line and the
	 * V samples one outside on each V line, inside the image */
	for (prim = 0; prim < 3; prim++)
		for (wi = 0; wi < 4; wi++)
			for (si = 0; si < 7; si++) {
				flipaa_config cfg;
				rec r;
				float *img = malloc(37 * 29 * 5 * sizeof(float));
				size_t q;
				const flipaa_rect *w = &wins[wi];
				uint64_t uniq = flipaa_unique_primary_samples(prim == 1 ? FLIPAA_PRIMARY_FLIPQUAD : FLIPAA_PRIMARY_FLIPTRI, w);
				flipaa_stats stats = { 0 };
				if (prim == 2)
					uniq += (uint64_t)((w->y1 >> 1) - ((w->y0 + 1) >> 1) + 1) * (uint64_t)((w->x0 > 0) + (w->x1 < 37)) +
					        (uint64_t)((w->x1 >> 1) - ((w->x0 + 1) >> 1) + 1) * (uint64_t)((w->y0 > 0) + (w->y1 < 29));
				flipaa_config_preset(&cfg, prim == 2 ? FLIPAA_PRESET_FAST :
				                     prim ? FLIPAA_PRESET_PAPER_QUAD : FLIPAA_PRESET_PAPER_TRI);
				memset(&r, 0, sizeof r);
				r.cap = 4 * 37 * 29;
				r.keys = malloc(r.cap * sizeof *r.keys);
				pthread_mutex_init(&r.lock, NULL);
				CHECK_STATUS(tu_render(&cfg, 37, 29, &wins[wi], sizes[si][0], sizes[si][1], rec_trace, &r,
				                       img, NULL, &stats, NULL), FLIPAA_OK);
				/* only presample rays are primary in frame mode */
				CHECK(stats.primary_rays == uniq);
				CHECK(r.n == uniq);
				qsort(r.keys, r.n, sizeof *r.keys, cmp_i64);
				for (q = 1; q < r.n; q++)
					if (r.keys[q] == r.keys[q - 1]) {
						fprintf(stderr, "sample traced twice (prim %d win %d tiles %dx%d)\n",
						        prim, wi, sizes[si][0], sizes[si][1]);
						tu_failures++;
						break;
					}
				pthread_mutex_destroy(&r.lock);
				free(r.keys);
				free(img);
			}
}

/* ---- FLIPAA_FLAG_HALO ----------------------------------------------------- */
/* A white disc on a black frame, centred on one of pixel P's halo samples
 * (a neighbour's edge sample half a pixel outside P, on P's own H or V
 * line), 0.6 px across the radius: it covers a sliver of P but none of P's
 * own three primaries and four RGSS samples.  Where the neighbour that sees
 * it is P's 2x2 block mate, P is refined (the block is) and without the
 * halo keeps its seven samples; where the neighbour is in the next block,
 * P is not refined at all without the halo.  With it, P is refined either
 * way and escalates the one quadrant beside the disc.  The disc also covers
 * the corner of P where the halo sample's line enters it: where none of the
 * quadrant's four N-rooks samples sees the disc, one corner sample does,
 * so P is never black. */
typedef struct disc {
	double x, y, r;
	int pi, pj;            /* P */
	int esc_in_p, esc_out; /* escalation rays inside P: in the quadrant, elsewhere */
	int lit_in_p;          /* of those in the quadrant, the ones inside the disc */
	int qx, qy;            /* the quadrant wanted */
} disc;

static int disc_trace(const flipaa_trace_args *a)
{
	disc *d = (disc *)a->user;
	int l;
	for (l = 0; l < 4; l++) {
		double dx = a->x[l] - d->x, dy = a->y[l] - d->y;
		float v = dx * dx + dy * dy <= d->r * d->r ? 1.0f : 0.0f;
		if (!a->valid[l])
			continue;
		a->r[l] = a->g[l] = a->b[l] = v;
		a->f[l] = a->t[l] = 0.0f;
		if (a->kind == FLIPAA_RAYS_ESCALATE && fabs(a->x[l] - d->pi) < 0.5 && fabs(a->y[l] - d->pj) < 0.5) {
			int qx = a->x[l] > d->pi, qy = a->y[l] > d->pj;
			if (qx == d->qx && qy == d->qy) {
				d->esc_in_p++;
				d->lit_in_p += v > 0.0f;
			} else
				d->esc_out++;
		}
	}
	return 0;
}

enum { DISC_W = 16, DISC_H = 16 };

/* Render `preset` without jitter and without the flags `off` on a
 * DISC_W x DISC_H frame with the disc of radius 0.6 at (x, y); P is
 * pixel (pi, pj), the quadrant wanted the one towards the disc. */
static void disc_render(flipaa_preset preset, unsigned off, double x, double y, int pi, int pj,
                        disc *d, float *img, uint8_t *counts)
{
	flipaa_config cfg;
	const disc z = { x, y, 0.6, pi, pj, 0, 0, 0, x > pi, y > pj };
	*d = z;
	flipaa_config_preset(&cfg, preset);
	cfg.jitter = 0.0;
	cfg.flags &= ~off;
	CHECK_STATUS(tu_render(&cfg, DISC_W, DISC_H, NULL, 5, 3, disc_trace, d, img, counts, NULL, NULL), FLIPAA_OK);
}

static void halo(void)
{
	enum { W = DISC_W, H = DISC_H };
	int par, h, with, corner_cases = 0;
	for (par = 0; par < 4; par++)
		for (h = 0; h < 4; h++) {
			const int pi = 6 + (par & 1), pj = 6 + (par >> 1);
			double u[4], v[4], hx, hy;
			/* is the neighbour that sees the disc P's block mate? */
			const int inward = h == 0 ? (pi & 1) : h == 1 ? !(pi & 1) : h == 2 ? (pj & 1) : !(pj & 1);
			int counts7[2] = { -1, -1 }, failed = tu_failures;
			CHECK(flipaa_primary_points(FLIPAA_PRIMARY_FLIPTRI, pi, pj, u, v) == 3);
			/* slot 0 is P's H sample, slot 1 its V sample (trace coordinates) */
			hx = (h < 2 ? pi - 0.5 + u[0] + (h ? 1.0 : -1.0) : pi - 0.5 + u[1]);
			hy = (h < 2 ? pj - 0.5 + v[0] : pj - 0.5 + v[1] + (h == 3 ? 1.0 : -1.0));
			for (with = 0; with < 2; with++) {
				float img[W * H * 5];
				uint8_t counts[W * H];
				disc d;
				disc_render(FLIPAA_PRESET_FAST, with ? 0u : FLIPAA_FLAG_HALO, hx, hy, pi, pj, &d, img, counts);
				counts7[with] = counts[pj * W + pi];
				if (with) {
					/* refined (by its block, or by the halo) and escalated:
					 * the four N-rooks samples of that quadrant, and the
					 * corner sample where none of them saw the disc */
					const int corner = d.esc_in_p == 5;
					corner_cases += corner;
					CHECK(counts[pj * W + pi] == 3 + 4 + 4 + corner);
					CHECK((d.esc_in_p == 4 || corner) && d.esc_out == 0);
					CHECK(corner ? d.lit_in_p == 1 : d.lit_in_p > 0);
					CHECK(img[(pj * W + pi) * 5] > 0.0f);
				} else {
					CHECK(counts[pj * W + pi] == (inward ? 3 + 4 : 3));
					CHECK(d.esc_in_p == 0 && d.esc_out == 0);
				}
			}
			{
				/* high: where P's block refined it, the halo escalates the
				 * whole pixel (16 N-rooks, and the corner sample where none
				 * of them sees the disc); where only the halo refines P, its
				 * four RGSS samples (none reaches the disc) and the corner
				 * sample, which sees it */
				float img[W * H * 5];
				uint8_t counts[W * H];
				disc d;
				disc_render(FLIPAA_PRESET_HIGH, 0u, hx, hy, pi, pj, &d, img, counts);
				CHECK(img[(pj * W + pi) * 5] > 0.0f);
				if (inward)
					CHECK(counts[pj * W + pi] == 3 + 4 + 16 || counts[pj * W + pi] == 3 + 4 + 16 + 1);
				else
					CHECK(counts[pj * W + pi] == 3 + 4 + 1);
			}
			if (tu_failures != failed)
				fprintf(stderr, "halo: P (%d, %d), halo sample %d at (%g, %g): counts %d without, %d with\n",
				        pi, pj, h, hx, hy, counts7[0], counts7[1]);
		}
	/* the disc reaches some of P's N-rooks samples, not all of them */
	CHECK(corner_cases > 0 && corner_cases < 16);
}

/* ---- identical images for any tiling, thread count and order ------------ */
typedef struct job {
	flipaa_frame *f;
	int w, h, tw, th, ntx, nty, reverse;
	atomic_int next;
	float *img;
	uint8_t *counts;
	int pass;
	tu_scene *sc;
	atomic_int errors;
} job;

static void *worker(void *arg)
{
	job *jb = (job *)arg;
	int n = jb->ntx * jb->nty, t;
	while ((t = atomic_fetch_add(&jb->next, 1)) < n) {
		int tt = jb->reverse ? n - 1 - t : t;
		int x = (tt % jb->ntx) * jb->tw, y = (tt / jb->ntx) * jb->th;
		flipaa_rect r = { x, y, x + jb->tw < jb->w ? x + jb->tw : jb->w, y + jb->th < jb->h ? y + jb->th : jb->h };
		flipaa_status s;
		if (jb->pass == 1)
			s = flipaa_presample(jb->f, &r, tu_trace, jb->sc, NULL);
		else
			s = flipaa_render_tile(jb->f, &r, tu_trace, jb->sc, jb->img + ((size_t)y * jb->w + x) * 5,
			                       (size_t)jb->w * 5, jb->counts + (size_t)y * jb->w + x, (size_t)jb->w, NULL);
		if (s != FLIPAA_OK)
			atomic_fetch_add(&jb->errors, 1);
	}
	return NULL;
}

static void render_threads(const flipaa_config *cfg, int w, int h, int tw, int th, int threads, int reverse,
                           tu_scene *sc, float *img, uint8_t *counts, double *thr, double *mean)
{
	job jb;
	pthread_t tid[8];
	int t, pass;
	memset(&jb, 0, sizeof jb);
	CHECK_STATUS(flipaa_frame_create(cfg, w, h, NULL, &jb.f), FLIPAA_OK);
	jb.w = w; jb.h = h; jb.tw = tw; jb.th = th;
	jb.ntx = (w + tw - 1) / tw; jb.nty = (h + th - 1) / th;
	jb.reverse = reverse; jb.img = img; jb.counts = counts; jb.sc = sc;
	for (pass = cfg->threshold_mode == FLIPAA_THRESHOLD_FRAME ? 1 : 2; pass <= 2; pass++) {
		jb.pass = pass;
		atomic_store(&jb.next, 0);
		for (t = 0; t < threads; t++)
			pthread_create(&tid[t], NULL, worker, &jb);
		for (t = 0; t < threads; t++)
			pthread_join(tid[t], NULL);
		if (pass == 1)
			CHECK_STATUS(flipaa_frame_finish_presample(jb.f), FLIPAA_OK);
	}
	CHECK(atomic_load(&jb.errors) == 0);
	CHECK_STATUS(flipaa_frame_threshold(jb.f, thr), FLIPAA_OK);
	CHECK_STATUS(flipaa_frame_mean(jb.f, mean), FLIPAA_OK);
	flipaa_frame_destroy(jb.f);
}

/* Render cfg's frame with tiles[0] (the reference), then with each other
 * tiling: images, counts, threshold and mean must not change. */
static void compare_tilings(const flipaa_config *cfg, int w, int h, const int (*tiles)[4], int ntiles,
                            tu_scene *sc, const char *what)
{
	float *ref = malloc((size_t)w * h * 5 * sizeof(float));
	float *img = malloc((size_t)w * h * 5 * sizeof(float));
	uint8_t *rc = malloc((size_t)w * h), *cc = malloc((size_t)w * h);
	double thr0, mean0;
	int t;
	render_threads(cfg, w, h, tiles[0][0], tiles[0][1], tiles[0][2], tiles[0][3], sc, ref, rc, &thr0, &mean0);
	for (t = 1; t < ntiles; t++) {
		double thr, mean;
		render_threads(cfg, w, h, tiles[t][0], tiles[t][1], tiles[t][2], tiles[t][3], sc, img, cc, &thr, &mean);
		if (memcmp(ref, img, (size_t)w * h * 5 * sizeof(float)) || memcmp(rc, cc, (size_t)w * h) ||
		    memcmp(&thr, &thr0, sizeof thr) || memcmp(&mean, &mean0, sizeof mean)) {
			fprintf(stderr, "%s: tiles %dx%d on %d threads differ from %dx%d\n", what, tiles[t][0],
			        tiles[t][1], tiles[t][2], tiles[0][0], tiles[0][1]);
			tu_failures++;
		}
	}
	free(ref); free(img); free(rc); free(cc);
}

static void tiling_independence(void)
{
	static const int tiles[][4] = { /* tw, th, threads, reverse */
		{ 64, 64, 1, 0 }, { 8, 8, 2, 0 }, { 16, 16, 4, 1 }, { 5, 7, 3, 0 }, { 1, 3, 2, 1 }, { 32, 32, 2, 1 }
	};
	int preset, mode;
	tu_scene sc = { 1, 5.0 };
	for (preset = 0; preset < FLIPAA_PRESET_COUNT; preset++)
		for (mode = 0; mode < 3; mode++) {
			flipaa_config cfg;
			char what[64];
			flipaa_config_preset(&cfg, (flipaa_preset)preset);
			cfg.threshold_mode = (flipaa_threshold_mode)mode;
			cfg.jitter = 0.5;
			snprintf(what, sizeof what, "preset %d mode %d", preset, mode);
			compare_tilings(&cfg, 61, 47, tiles, 6, &sc, what);
		}
}

/* ---- the store given back during the render pass ----------------------- */
/* Frame mode's render pass gives back the store pages no row still to
 * render reads (frame.c).  A frame wide enough for whole pages per store
 * row, rendered top-down in tiles of several sizes and threads, must give
 * the image of one tile (which gives nothing back before its end); a tile
 * over rows already rendered is refused instead of reading given-back
 * pages. */
static void store_given_back(void)
{
	enum { W = 600, H = 90 };
	static const int tiles[][4] = { /* tw, th, threads, reverse */
		{ W, H, 1, 0 }, { 32, 32, 1, 0 }, { W, 1, 1, 0 }, { 64, 16, 2, 0 }, { 7, 5, 2, 0 }, { 48, 24, 2, 1 }
	};
	tu_scene sc = { 1, 5.0 };
	int preset;
	for (preset = 0; preset < FLIPAA_PRESET_COUNT; preset++) {
		flipaa_config cfg;
		char what[64];
		flipaa_config_preset(&cfg, (flipaa_preset)preset);
		cfg.jitter = 0.5;
		snprintf(what, sizeof what, "preset %d, store given back", preset);
		compare_tilings(&cfg, W, H, tiles, 6, &sc, what);
	}
	{
		flipaa_config cfg;
		flipaa_frame *f;
		flipaa_rect all = { 0, 0, W, H }, top = { 0, 0, W, 20 }, again = { 8, 4, 16, 12 }, next = { 0, 20, W, 40 };
		float *img = malloc((size_t)W * H * 5 * sizeof(float));
		flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
		CHECK_STATUS(flipaa_frame_create(&cfg, W, H, NULL, &f), FLIPAA_OK);
		CHECK_STATUS(flipaa_presample(f, &all, tu_trace, &sc, NULL), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_OK);
		CHECK_STATUS(flipaa_render_tile(f, &top, tu_trace, &sc, img, (size_t)W * 5, NULL, 0, NULL), FLIPAA_OK);
		CHECK_STATUS(flipaa_render_tile(f, &again, tu_trace, &sc, img, (size_t)W * 5, NULL, 0, NULL), FLIPAA_ERROR_RECT);
		CHECK_STATUS(flipaa_render_tile(f, &next, tu_trace, &sc, img, (size_t)W * 5, NULL, 0, NULL), FLIPAA_OK);
		flipaa_frame_destroy(f);
		free(img);
	}
}

/* ---- partial renders: a window of the image gives the same pixels ------- */
static void partial_renders(void)
{
	const int w = 40, h = 30;
	int preset;
	tu_scene sc = { 0, 4.0 };
	for (preset = 0; preset < FLIPAA_PRESET_COUNT; preset++) {
		flipaa_config cfg;
		float *full = calloc((size_t)w * h * 5, sizeof(float));
		float *part = calloc((size_t)w * h * 5, sizeof(float));
		int strip;
		flipaa_config_preset(&cfg, (flipaa_preset)preset);
		cfg.threshold_mode = FLIPAA_THRESHOLD_FIXED;
		cfg.threshold_fixed = 0.05;
		cfg.flags = FLIPAA_FLAGS_ALL;
		CHECK_STATUS(tu_render(&cfg, w, h, NULL, 16, 16, tu_trace, &sc, full, NULL, NULL, NULL), FLIPAA_OK);
		/* four strips with odd boundaries, each its own frame */
		for (strip = 0; strip < 4; strip++) {
			static const int ys[5] = { 0, 7, 15, 22, 30 };
			flipaa_rect win = { 3 * strip % 2, ys[strip], w, ys[strip + 1] };
			if (win.x0) {
				/* and a column split in two for good measure */
				flipaa_rect left = { 0, ys[strip], 1, ys[strip + 1] };
				CHECK_STATUS(tu_render(&cfg, w, h, &left, 8, 8, tu_trace, &sc, part, NULL, NULL, NULL), FLIPAA_OK);
			}
			CHECK_STATUS(tu_render(&cfg, w, h, &win, 8, 8, tu_trace, &sc, part, NULL, NULL, NULL), FLIPAA_OK);
		}
		if (memcmp(full, part, (size_t)w * h * 5 * sizeof(float))) {
			fprintf(stderr, "preset %d: stitched partial renders differ from the full render\n", preset);
			tu_failures++;
		}
		free(full);
		free(part);
	}
}

/* ---- thresholds --------------------------------------------------------- */
static int two_tone(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		float v = a->x[l] < 2.0 ? 0.0f : 1.0f;   /* an edge at x = 2 */
		if (!a->valid[l])
			continue;
		a->r[l] = a->g[l] = a->b[l] = v;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

static int flat(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		a->r[l] = 0.25f; a->g[l] = 0.5f; a->b[l] = 0.75f; a->f[l] = 0.0f; a->t[l] = 0.0f;
	}
	return 0;
}

/* an edge at x = 2 in one channel only (user: its index, 3 the transmit),
 * the others equal on both sides */
static int one_channel_edge(const flipaa_trace_args *a)
{
	const int ch = *(const int *)a->user;
	int l;
	for (l = 0; l < 4; l++) {
		float c[4] = { 0.25f, 0.5f, 0.75f, 0.0f };
		if (!a->valid[l])
			continue;
		c[ch] = a->x[l] < 2.0 ? 0.125f : 0.875f;
		a->r[l] = c[0]; a->g[l] = c[1]; a->b[l] = c[2]; a->t[l] = c[3];
		a->f[l] = 0.0f;
	}
	return 0;
}

/* an edge at x = 2 from 0 to 0.5 in rows above y = 4 and to 0.52 below:
 * with gamma 1 gradients of 98304 and 102234, one bucket of the frame's
 * (fa_grad_bucket) */
static int two_edges(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		float v = a->x[l] < 2.0 ? 0.0f : a->y[l] < 4.0 ? 0.5f : 0.52f;
		if (!a->valid[l])
			continue;
		a->r[l] = a->g[l] = a->b[l] = v;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

static void thresholds(void)
{
	flipaa_config cfg;
	flipaa_stats st;
	float img[8 * 4 * 5], img8[8 * 8 * 5];
	double t;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_PAPER_TRI);
	cfg.gamma = 1.0;
	cfg.threshold_mode = FLIPAA_THRESHOLD_FIXED;
	/* 0 vs 1 in r, g and b: the SUM gradient is exactly 3.0 */
	cfg.threshold_fixed = 3.0;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 8, 4, NULL, 8, 4, two_tone, NULL, img, NULL, &st, &t), FLIPAA_OK);
	CHECK(st.pixels_refined == 0);   /* equal is not "exceeds" */
	cfg.threshold_fixed = 3.0 - 1.0 / 65535;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 8, 4, NULL, 8, 4, two_tone, NULL, img, NULL, &st, &t), FLIPAA_OK);
	CHECK(st.pixels_refined == 4);   /* the column of pixels the edge crosses (x = 1.5..2.5) */
	/* flat frame: mean 0, nothing refines, with or without a floor */
	cfg.threshold_mode = FLIPAA_THRESHOLD_FRAME;
	cfg.threshold_floor = 0.0;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 8, 4, NULL, 3, 3, flat, NULL, img, NULL, &st, &t), FLIPAA_OK);
	CHECK(st.pixels_refined == 0 && t == 0.0);
	CHECK(img[0] == 0.25f && img[1] == 0.5f && img[2] == 0.75f);
	/* an edge in one channel alone is seen in frame mode, whose rows
	 * keep the encoding of a repeated colour (detect.c, encode_slot) and
	 * compare transmits only where some transmit is not 0: the same
	 * pixels refine as for an edge in all three colour channels */
	{
		flipaa_stats ref;
		const int use_transmit0 = cfg.use_transmit;
		int ch;
		cfg.use_transmit = 1;
		memset(&ref, 0, sizeof ref);
		CHECK_STATUS(tu_render(&cfg, 8, 4, NULL, 3, 3, two_tone, NULL, img, NULL, &ref, &t), FLIPAA_OK);
		CHECK(ref.pixels_refined > 0);
		for (ch = 0; ch < 4; ch++) {
			memset(&st, 0, sizeof st);
			CHECK_STATUS(tu_render(&cfg, 8, 4, NULL, 3, 3, one_channel_edge, &ch, img, NULL, &st, &t),
			             FLIPAA_OK);
			CHECK(t > 0.0 && st.pixels_refined == ref.pixels_refined);
		}
		cfg.use_transmit = use_transmit0;
	}
	/* a threshold inside a bucket: frame mode decides that bucket's
	 * pixels by their exact gradient (floor = cap sets the threshold) */
	{
		const double at[3] = { 1.49, 1.53, 1.57 };   /* below, between, above */
		const double floor0 = cfg.threshold_floor, cap0 = cfg.threshold_cap;
		uint64_t refined[3];
		int i;
		for (i = 0; i < 3; i++) {
			cfg.threshold_floor = cfg.threshold_cap = at[i];
			memset(&st, 0, sizeof st);
			CHECK_STATUS(tu_render(&cfg, 8, 8, NULL, 3, 3, two_edges, NULL, img8, NULL, &st, &t), FLIPAA_OK);
			CHECK(t == at[i]);
			refined[i] = st.pixels_refined;
		}
		CHECK(refined[2] == 0 && refined[1] > 0 && refined[1] < refined[0]);
		cfg.threshold_floor = floor0;
		cfg.threshold_cap = cap0;
	}
	/* the floor and the cap clamp the frame mean */
	cfg.threshold_floor = 0.5;
	CHECK_STATUS(tu_render(&cfg, 8, 4, NULL, 3, 3, flat, NULL, img, NULL, NULL, &t), FLIPAA_OK);
	CHECK(t == 0.5);
	cfg.threshold_floor = 0.0;
	cfg.threshold_cap = 0.01;
	CHECK_STATUS(tu_render(&cfg, 8, 4, NULL, 3, 3, two_tone, NULL, img, NULL, NULL, &t), FLIPAA_OK);
	CHECK(t == 0.01);
	/* previous-frame mode: first frame uses threshold_fixed, then the mean */
	{
		flipaa_frame *f;
		double m;
		flipaa_rect all = { 0, 0, 8, 4 };
		cfg.threshold_cap = 4.0;
		cfg.threshold_mode = FLIPAA_THRESHOLD_PREVIOUS;
		cfg.threshold_fixed = 0.2;
		CHECK_STATUS(flipaa_frame_create(&cfg, 8, 4, NULL, &f), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_threshold(f, &t), FLIPAA_OK);
		CHECK(t == 0.2);
		CHECK_STATUS(flipaa_frame_mean(f, &m), FLIPAA_ERROR_STATE);
		CHECK_STATUS(flipaa_render_tile(f, &all, two_tone, NULL, img, 40, NULL, 0, NULL), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_mean(f, &m), FLIPAA_OK);
		/* 4 edge pixels of 32 each have 2 of 3 gradients at 3.0 */
		CHECK(fabs(m - 4.0 * 2.0 * 3.0 / (32.0 * 3.0)) < 1e-12);
		CHECK_STATUS(flipaa_frame_set_previous_mean(f, m), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_threshold(f, &t), FLIPAA_OK);
		CHECK(t == m);
		CHECK_STATUS(flipaa_frame_set_previous_mean(f, NAN), FLIPAA_ERROR_THRESHOLD);
		flipaa_frame_destroy(f);
	}
}

/* ---- per-quadrant escalation -------------------------------------------- */
typedef struct esc_rec {
	int shape;                        /* 0: edge at x = 2.3, 1: spot */
	int esc_rays, esc_right, esc_left;
} esc_rec;

static int edge_or_spot(const flipaa_trace_args *a)
{
	esc_rec *r = (esc_rec *)a->user;
	int l;
	for (l = 0; l < 4; l++) {
		float v;
		double dx = a->x[l] - 2.5, dy = a->y[l] - 0.5;
		if (!a->valid[l])
			continue;
		if (r->shape == 0)
			v = a->x[l] > 2.3 ? 1.0f : 0.0f;
		else
			v = dx * dx + dy * dy < 0.2 * 0.2 ? 1.0f : 0.5f;
		a->r[l] = a->g[l] = a->b[l] = v;
		a->f[l] = a->t[l] = 0.0f;
		if (a->kind == FLIPAA_RAYS_ESCALATE) {
			r->esc_rays++;
			if (a->x[l] > 2.0)
				r->esc_right++;
			else
				r->esc_left++;
		}
	}
	return 0;
}

static void quadrants(void)
{
	flipaa_config cfg;
	flipaa_stats st;
	float img[6 * 4 * 5];
	esc_rec r;
	int i, j;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_PAPER_TRI);
	cfg.gamma = 1.0;
	cfg.threshold_mode = FLIPAA_THRESHOLD_FIXED;
	cfg.threshold_fixed = 0.5;
	cfg.escalate = FLIPAA_REFINE_NROOKS16;
	cfg.escalate_scale = 1.0;
	cfg.primary_weight = 0.5;
	cfg.flags = FLIPAA_FLAG_QUADRANTS;

	/* A white spot of radius 0.2 on grey 0.5, on the shared centre sample of the block of
	 * pixels 2..3 x 0..1: in each of the four pixels only the pairs from
	 * that corner sample differ, and they run through the two quadrants
	 * next to it: 2 x 4 of the 16 N-rooks samples. */
	memset(&st, 0, sizeof st);
	memset(&r, 0, sizeof r);
	r.shape = 1;
	CHECK_STATUS(tu_render(&cfg, 6, 4, NULL, 6, 4, edge_or_spot, &r, img, NULL, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 4 && st.pixels_escalated == 4);
	CHECK(st.escalate_rays == 4 * 8 && r.esc_rays == 4 * 8);
	/* stratified box: the four quadrant means (0.5, 0.5, 0.5 and, with one
	 * of its five samples in the spot, 0.6) weigh 5 each, the three primary
	 * samples (the corner one white) 1/2 each: (1 + 10.5) / (1.5 + 20);
	 * equal weights for the 12 samples would give 7.5 / 13.5 */
	for (j = 0; j < 2; j++)
		for (i = 2; i < 4; i++)
			CHECK(fabsf(img[(j * 6 + i) * 5] - 11.5f / 21.5f) < 1e-6f);
	CHECK(img[(0 * 6 + 1) * 5] == 0.5f && img[(2 * 6 + 2) * 5] == 0.5f);

	/* An edge at x = 2.3 runs through the right-hand quadrants of pixel
	 * 2 (x 1.5..2.5); the rotated grid's upper (or lower) pair flags one
	 * left-hand quadrant too, and three flagged quadrants escalate the
	 * whole pixel: 16 samples, 8 on each side of x = 2. */
	memset(&st, 0, sizeof st);
	memset(&r, 0, sizeof r);
	CHECK_STATUS(tu_render(&cfg, 6, 4, NULL, 6, 4, edge_or_spot, &r, img, NULL, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 4 && st.pixels_escalated == 4);
	CHECK(st.escalate_rays == 4 * 16 && r.esc_right == 4 * 8 && r.esc_left == 4 * 8);
	/* 4 of the 20 refinement samples and 1 of 3 primary ones are white */
	for (j = 0; j < 4; j++) {
		CHECK(fabsf(img[(j * 6 + 2) * 5] - 4.5f / 21.5f) < 1e-6f);
		CHECK(img[(j * 6 + 1) * 5] == 0.0f && img[(j * 6 + 3) * 5] == 1.0f);
	}

	/* the escalation threshold is a strict bound: differences equal to
	 * it (black against white: 1 + 1 + 1 = 3.0 = 6 x 0.5) escalate nothing */
	cfg.escalate_scale = 6.0;
	memset(&st, 0, sizeof st);
	memset(&r, 0, sizeof r);
	CHECK_STATUS(tu_render(&cfg, 6, 4, NULL, 6, 4, edge_or_spot, &r, img, NULL, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 4 && st.pixels_escalated == 0 && r.esc_rays == 0);
}

/* ---- hierarchical refinement (FLIPAA_REFINE_TREE) ----------------------- */
/* shape 0: black left of an edge at x = 1.3, white right of it;
 * shape 1: a checker of half-pixel squares centred on the half-pixel
 * lattice, so that every quadrant's four corners alternate */
static float tree_grey(const void *user, double x, double y)
{
	if (*(const int *)user == 0)
		return x > 1.3 ? 1.0f : 0.0f;
	return (float)(((long)floor(2.0 * (x + 0.5) + 0.25) + (long)floor(2.0 * (y + 0.5) + 0.25)) & 1);
}

static int tree_scene(const flipaa_trace_args *a)
{
	return tu_trace_grey(a, tree_grey);
}

static void tree(void)
{
	flipaa_config cfg;
	flipaa_stats st;
	float img[4 * 2 * 5], one[4 * 2 * 5];
	uint8_t counts[4 * 2];
	int shape = 0, i, j;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_PAPER_TRI);
	cfg.gamma = 1.0;
	cfg.threshold_mode = FLIPAA_THRESHOLD_FIXED;
	cfg.threshold_fixed = 0.5;
	cfg.refine = FLIPAA_REFINE_TREE;
	cfg.escalate_scale = 1.0;
	cfg.tree_depth = 2;

	/* The edge runs through pixels (1, 0) and (1, 1) (x 0.5..1.5) at
	 * u = 0.8; FLIPTRI's samples of those differ, of the others not.  On the
	 * 1/16 px lattice of pixel column 1 (X 16..32, edge at X = 28.8): the
	 * half-pixel level adds 6 points to pixel (1, 0)'s 3 primary ones and 4
	 * to pixel (1, 1)'s (3 of its 9 are primary, 3 on the shared edge);
	 * the right-hand quadrants (X 24..32) divide: 9 points in each pixel,
	 * one of them on the shared edge.  10 first-level rays, 17 more. */
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 2, NULL, 4, 2, tree_scene, &shape, img, counts, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 2 && st.pixels_escalated == 2);
	CHECK(st.refine_rays == 10 && st.escalate_rays == 17);
	/* trapezoid over the leaves: the left quadrants (weight 4 per corner)
	 * are black; of the 8 cells of 1/4 px (weight 1) the 4 at X 28..32 have
	 * 2 white corners: 8 / (32 + 32) */
	for (j = 0; j < 2; j++) {
		CHECK(img[(j * 4 + 1) * 5] == 0.125f);
		CHECK(img[(j * 4 + 0) * 5] == 0.0f && img[(j * 4 + 2) * 5] == 1.0f);
		CHECK(counts[j * 4 + 1] == 18 && counts[j * 4 + 2] == 3);
	}
	/* tiles of one pixel: the same image; points on the pixels' shared edge
	 * (3 of the half-pixel level, 1 below) are traced by both */
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 2, NULL, 1, 1, tree_scene, &shape, one, NULL, &st, NULL), FLIPAA_OK);
	CHECK(memcmp(img, one, sizeof img) == 0);
	CHECK(st.refine_rays == 12 && st.escalate_rays == 18);

	/* depth 1: the 3 x 3 points only, 4 of 16 corner weights white */
	cfg.tree_depth = 1;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 2, NULL, 4, 2, tree_scene, &shape, img, NULL, &st, NULL), FLIPAA_OK);
	CHECK(st.refine_rays == 10 && st.escalate_rays == 0 && st.pixels_escalated == 0);
	CHECK(img[1 * 5] == 0.25f && img[5 * 5] == 0.25f);
	/* a cell divides only where its corners differ by more than the
	 * threshold: 3.0 = 6 x 0.5 is not more */
	cfg.tree_depth = 2;
	cfg.escalate_scale = 6.0;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 2, NULL, 4, 2, tree_scene, &shape, img, NULL, &st, NULL), FLIPAA_OK);
	CHECK(st.escalate_rays == 0 && img[1 * 5] == 0.25f);

	/* the checker: every pixel refines and all four quadrants of each
	 * differ; they divide (the 17 x 9 points of the 1/4 px lattice minus
	 * the 9 x 5 of the half-pixel one), with FLIPAA_FLAG_NOISE too: two
	 * levels are structure, not noise (test_noise holds the noise) */
	shape = 1;
	cfg.escalate_scale = 1.0;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 2, NULL, 4, 2, tree_scene, &shape, img, NULL, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 8 && st.pixels_escalated == 8 && st.escalate_rays == 17 * 9 - 9 * 5);
	cfg.flags = FLIPAA_FLAG_NOISE;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 2, NULL, 4, 2, tree_scene, &shape, img, NULL, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 8 && st.pixels_escalated == 8 && st.escalate_rays == 17 * 9 - 9 * 5);
	for (i = 0; i < 8; i++)
		CHECK(img[i * 5] == 0.5f);
}

/* ---- hybrid (FLIPAA_FLAG_NOISE_TREE): the tree for noise-like pixels ---- */
/* Left of x = 9.5 every ray gets a grey of its own (a hash of its
 * position: noise); right of it black, white from x = 16.3 (one clean
 * edge).  Every pixel refines at a fixed threshold of 0.05.  Each pixel is
 * exactly fast's or the tree's; at the edge fast's, in the noise mostly the
 * tree's (seven uniform greys show no two levels unless fewer than two lie
 * in the middle half of their range, which happens to some). */
static float noise_and_edge(const void *user, double x, double y)
{
	uint64_t h;
	(void)user;
	if (x >= 9.5)
		return x > 16.3 ? 1.0f : 0.0f;
	h = (uint64_t)(llround(x * 1024.0) + 4096) * 0x9E3779B97F4A7C15ull ^
	    (uint64_t)(llround(y * 1024.0) + 4096) * 0xC2B2AE3D27D4EB4Full;
	h ^= h >> 29;
	h *= 0xBF58476D1CE4E5B9ull;
	h ^= h >> 32;
	return (float)(h >> 40) / 16777216.0f;
}

static int noise_and_edge_scene(const flipaa_trace_args *a)
{
	return tu_trace_grey(a, noise_and_edge);
}

static void hybrid(void)
{
	enum { W = 24, H = 8 };
	static const flipaa_preset presets[3] = { FLIPAA_PRESET_HYBRID, FLIPAA_PRESET_FAST, FLIPAA_PRESET_TREE };
	float img[3][W * H * 5];
	uint8_t counts[3][W * H];
	flipaa_stats st[3];
	int p, i, j, tree_pixels = 0, fast_pixels = 0;
	for (p = 0; p < 3; p++) {
		flipaa_config cfg;
		flipaa_config_preset(&cfg, presets[p]);
		cfg.gamma = 1.0;
		cfg.threshold_mode = FLIPAA_THRESHOLD_FIXED;
		cfg.threshold_fixed = 0.05;
		memset(&st[p], 0, sizeof st[p]);
		CHECK_STATUS(tu_render(&cfg, W, H, NULL, 8, 4, noise_and_edge_scene, NULL, img[p], counts[p], &st[p], NULL),
		             FLIPAA_OK);
	}
	for (j = 0; j < H; j++)
		for (i = 0; i < W; i++) {
			const size_t q = (size_t)j * W + i;
			const int as_fast = img[0][q * 5] == img[1][q * 5] && counts[0][q] == counts[1][q];
			const int as_tree = img[0][q * 5] == img[2][q * 5] && counts[0][q] == counts[2][q];
			/* deep in the noise the tree's, at the edge fast's (the two
			 * differ there: the tree counts every lattice point) */
			if (i <= 6) {
				CHECK(as_tree || as_fast);
				tree_pixels += as_tree && !as_fast;
			} else if (i >= 13 && i <= 19) {
				CHECK(as_fast);
				fast_pixels += as_fast && !as_tree;
			}
		}
	CHECK(tree_pixels > 7 * H / 2);
	CHECK(fast_pixels > 0);
	/* the tree's rays are escalation rays past its first level; the hybrid
	 * traces fewer than fast over the noise */
	CHECK(st[0].refine_rays + st[0].escalate_rays < st[1].refine_rays + st[1].escalate_rays);
	/* its tree needs a depth; without the halo (three samples always show
	 * two levels) or fast's quadrants the flag changes nothing */
	{
		flipaa_config c;
		float other[W * H * 5];
		uint8_t other_counts[W * H];
		flipaa_config_preset(&c, FLIPAA_PRESET_HYBRID);
		c.tree_depth = 0;
		CHECK_STATUS(flipaa_config_check(&c), FLIPAA_ERROR_OPTION);
		c.flags &= ~FLIPAA_FLAG_QUADRANTS;
		CHECK_STATUS(flipaa_config_check(&c), FLIPAA_OK);
		flipaa_config_preset(&c, FLIPAA_PRESET_HYBRID);
		c.gamma = 1.0;
		c.threshold_mode = FLIPAA_THRESHOLD_FIXED;
		c.threshold_fixed = 0.05;
		c.flags &= ~FLIPAA_FLAG_HALO;
		CHECK_STATUS(tu_render(&c, W, H, NULL, 8, 4, noise_and_edge_scene, NULL, other, other_counts, NULL, NULL),
		             FLIPAA_OK);
		flipaa_config_preset(&c, FLIPAA_PRESET_FAST);
		c.gamma = 1.0;
		c.threshold_mode = FLIPAA_THRESHOLD_FIXED;
		c.threshold_fixed = 0.05;
		c.flags &= ~FLIPAA_FLAG_HALO;
		CHECK_STATUS(tu_render(&c, W, H, NULL, 8, 4, noise_and_edge_scene, NULL, img[1], counts[1], NULL, NULL),
		             FLIPAA_OK);
		CHECK(memcmp(other, img[1], sizeof other) == 0 && memcmp(other_counts, counts[1], sizeof other_counts) == 0);
	}
}

/* ---- 2x2 blocks cut by a window ------------------------------------------- */
/* Bright above y = 2.6: of the rows from 3 on, only row 3 (odd: its corner
 * sample at y = 2.5 on top, its edge samples at 3 and 3.5) sees a difference */
static float above_26(const void *user, double x, double y)
{
	(void)user;
	(void)x;
	return y < 2.6 ? 1.0f : 0.0f;
}

static int trace_above_26(const flipaa_trace_args *a)
{
	return tu_trace_grey(a, above_26);
}

/* A window starting at an odd row cuts the block of rows 2 and 3: row 3 is
 * a block of its own, so its decisions do not spread to row 4 (whose block
 * is rows 4 and 5); likewise for an odd first column, on the transposed
 * scene. */
static float left_of_26(const void *user, double x, double y)
{
	return above_26(user, y, x);
}

static int trace_left_of_26(const flipaa_trace_args *a)
{
	return tu_trace_grey(a, left_of_26);
}

static void cut_blocks(void)
{
	flipaa_config cfg;
	flipaa_stats st;
	flipaa_rect rows = { 0, 3, 8, 9 }, cols = { 3, 0, 9, 8 };
	float img[12 * 12 * 5];
	uint8_t counts[12 * 12];
	int x, y;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_PAPER_TRI);
	cfg.flags = FLIPAA_FLAG_BLOCK2X2;
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 8, 12, &rows, 8, 6, trace_above_26, NULL, img, counts, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 8);
	for (y = 3; y < 9; y++)
		for (x = 0; x < 8; x++)
			CHECK((counts[y * 8 + x] > 3) == (y == 3));
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 12, 8, &cols, 6, 8, trace_left_of_26, NULL, img, counts, &st, NULL), FLIPAA_OK);
	CHECK(st.pixels_refined == 8);
	for (y = 0; y < 8; y++)
		for (x = 3; x < 9; x++)
			CHECK((counts[y * 12 + x] > 3) == (x == 3));
}

/* ---- non-finite samples -------------------------------------------------- */
static int nan_at_origin(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		/* pixel (0,0)'s top-edge sample, which no other pixel uses */
		int bad = a->kind == FLIPAA_RAYS_PRIMARY && a->x[l] == 0.0 && a->y[l] == -0.5;
		float v = 0.5f;
		a->r[l] = bad ? NAN : v;
		a->g[l] = bad ? INFINITY : v;
		a->b[l] = v;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

static int all_nan(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		a->r[l] = a->g[l] = a->b[l] = NAN;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

static void nonfinite(void)
{
	flipaa_config cfg;
	flipaa_stats st;
	float img[4 * 4 * 5];
	uint8_t counts[16];
	int p;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_PAPER_TRI);
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 4, NULL, 4, 4, nan_at_origin, NULL, img, counts, &st, NULL), FLIPAA_OK);
	CHECK(st.nonfinite_samples == 1);
	/* the bad sample forces refinement of its pixel, is left out of the
	 * average, and does not move the mean (the frame is otherwise flat) */
	CHECK(st.pixels_refined == 1);
	CHECK(counts[0] == 2 + 4);
	for (p = 0; p < 16 * 5; p++)
		CHECK(isfinite(img[p]));
	CHECK(img[0] == 0.5f && img[1] == 0.5f);
	/* every sample bad: the pixel is black (0), never NaN */
	memset(&st, 0, sizeof st);
	CHECK_STATUS(tu_render(&cfg, 4, 4, NULL, 2, 2, all_nan, NULL, img, counts, &st, NULL), FLIPAA_OK);
	for (p = 0; p < 16 * 5; p++)
		CHECK(img[p] == 0.0f);
	CHECK(counts[5] == 0);
	CHECK(st.pixels_refined == 16);
}

/* ---- the transmit array ------------------------------------------------- */
/* grey 0.5 with transmit *t; filter NaN at pixel (0,0)'s top-edge sample
 * when *t is negative (the sample is then non-finite, transmit 0) */
static int flat_transmit(const flipaa_trace_args *a)
{
	const float t = *(const float *)a->user;
	int l;
	for (l = 0; l < 4; l++) {
		int at0 = a->kind == FLIPAA_RAYS_PRIMARY && a->x[l] == 0.0 && a->y[l] == -0.5;
		a->r[l] = a->g[l] = a->b[l] = 0.5f;
		a->t[l] = t < 0.0f ? 0.0f : t;
		a->f[l] = t < 0.0f && at0 ? NAN : 0.0f;
	}
	return 0;
}

/* Expected: the store keeps FLIPAA_SAMPLE_BYTES per sample while every
 * transmit is 0, and FLIPAA_TRANSMIT_BYTES more per sample from the first
 * one that is not; the transmits render as traced; a non-finite filter
 * still makes its sample non-finite (it is kept as a NaN transmit). */
static void transmit_store(void)
{
	const float ts[3] = { 0.0f, 0.25f, -1.0f };
	int c;
	for (c = 0; c < 3; c++) {
		flipaa_config cfg;
		flipaa_frame *f;
		flipaa_rect all = { 0, 0, 8, 8 };
		flipaa_stats st = { 0 };
		float img[8 * 8 * 5];
		size_t before;
		int p;
		flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
		CHECK_STATUS(flipaa_frame_create(&cfg, 8, 8, NULL, &f), FLIPAA_OK);
		before = flipaa_frame_bytes(f);
		CHECK_STATUS(flipaa_presample(f, &all, flat_transmit, (void *)&ts[c], &st), FLIPAA_OK);
		CHECK(flipaa_frame_bytes(f) ==
		      before + (ts[c] != 0.0f ? flipaa_frame_primary_samples(f) * FLIPAA_TRANSMIT_BYTES : 0));
		CHECK(st.nonfinite_samples == (ts[c] < 0.0f ? 1u : 0u));
		CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_OK);
		CHECK_STATUS(flipaa_render_tile(f, &all, flat_transmit, (void *)&ts[c], img, 8 * 5, NULL, 0, NULL),
		             FLIPAA_OK);
		for (p = 0; p < 8 * 8; p++)
			CHECK(img[p * 5 + 4] == (ts[c] < 0.0f ? 0.0f : ts[c]) && img[p * 5] == 0.5f);
		flipaa_frame_destroy(f);
	}
}

/* ---- one 1e6 pixel on black ---------------------------------------------- */
/* Every ray inside pixel (5, 5)'s square, edges included, returns `hot`. */
static int hot_pixel(const flipaa_trace_args *a)
{
	float hot = *(const float *)a->user;
	int l;
	for (l = 0; l < 4; l++) {
		int in = a->x[l] >= 4.5 && a->x[l] <= 5.5 && a->y[l] >= 4.5 && a->y[l] <= 5.5;
		a->r[l] = a->g[l] = a->b[l] = in ? hot : 0.0f;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

/* Expected: the gradient encoding clamps colours to [0, 1], so a 1e6
 * highlight moves the mean, the threshold and every refinement decision
 * exactly as much as a 1.0 one (it cannot drag the frame's threshold up);
 * the image stays finite, pixels that see none of it stay exactly 0, and
 * the pixels that do see it get the 1.0 frame's value times 1e6. */
static void hot_pixel_frame(void)
{
	enum { W = 12, H = 10 };
	flipaa_config cfg;
	flipaa_stats st1, st6;
	float img1[W * H * 5], img6[W * H * 5], one = 1.0f, big = 1e6f;
	uint8_t c1[W * H], c6[W * H];
	double t1, t6;
	int p, lit = 0;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
	memset(&st1, 0, sizeof st1);
	memset(&st6, 0, sizeof st6);
	CHECK_STATUS(tu_render(&cfg, W, H, NULL, 4, 4, hot_pixel, &one, img1, c1, &st1, &t1), FLIPAA_OK);
	CHECK_STATUS(tu_render(&cfg, W, H, NULL, 4, 4, hot_pixel, &big, img6, c6, &st6, &t6), FLIPAA_OK);
	CHECK(t1 == t6);
	CHECK(memcmp(c1, c6, sizeof c1) == 0);
	CHECK(st1.pixels_refined == st6.pixels_refined && st1.pixels_refined > 0);
	CHECK(st6.nonfinite_samples == 0);
	for (p = 0; p < W * H; p++) {
		float a = img1[p * 5], b = img6[p * 5];
		CHECK(isfinite(b));
		if (a == 0.0f)
			CHECK(b == 0.0f);
		else {
			CHECK(fabsf(b - 1e6f * a) <= 1e-6f * b);
			lit++;
		}
	}
	CHECK(img6[(5 * W + 5) * 5] > 0.0f && lit >= 1);
}

/* ---- bad input ----------------------------------------------------------- */
static void fail_free(void *opaque, void *p);
static void bad_input(void)
{
	flipaa_config cfg, c;
	flipaa_frame *f = (flipaa_frame *)&cfg;
	flipaa_preset pr;
	flipaa_rect r;
	float img[64 * 5];
	int s;
	CHECK_STATUS(flipaa_config_preset(NULL, FLIPAA_PRESET_FAST), FLIPAA_ERROR_NULL);
	CHECK_STATUS(flipaa_config_preset(&cfg, (flipaa_preset)FLIPAA_PRESET_COUNT), FLIPAA_ERROR_PRESET);
	CHECK_STATUS(flipaa_preset_from_name("tree", &pr), FLIPAA_OK);
	CHECK(pr == FLIPAA_PRESET_TREE);
	CHECK_STATUS(flipaa_config_preset(&cfg, (flipaa_preset)-1), FLIPAA_ERROR_PRESET);
	CHECK_STATUS(flipaa_preset_from_name("nope", &pr), FLIPAA_ERROR_PRESET);
	CHECK_STATUS(flipaa_preset_from_name(NULL, &pr), FLIPAA_ERROR_NULL);
	CHECK_STATUS(flipaa_preset_from_name("high", &pr), FLIPAA_OK);
	CHECK(pr == FLIPAA_PRESET_HIGH);
	CHECK(flipaa_preset_name((flipaa_preset)FLIPAA_PRESET_COUNT) == NULL);
	CHECK_STATUS(flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST), FLIPAA_OK);
	CHECK_STATUS(flipaa_frame_create(&cfg, 8, 8, NULL, NULL), FLIPAA_ERROR_NULL);
	CHECK_STATUS(flipaa_frame_create(NULL, 8, 8, NULL, &f), FLIPAA_ERROR_NULL);
	CHECK(f == NULL);
	CHECK_STATUS(flipaa_frame_create(&cfg, 0, 8, NULL, &f), FLIPAA_ERROR_SIZE);
	CHECK_STATUS(flipaa_frame_create(&cfg, 8, -3, NULL, &f), FLIPAA_ERROR_SIZE);
	CHECK_STATUS(flipaa_frame_create(&cfg, FLIPAA_MAX_DIM + 1, 8, NULL, &f), FLIPAA_ERROR_SIZE);
	r = (flipaa_rect){ 2, 2, 2, 5 };
	CHECK_STATUS(flipaa_frame_create(&cfg, 8, 8, &r, &f), FLIPAA_ERROR_RECT);
	r = (flipaa_rect){ 2, 2, 9, 5 };
	CHECK_STATUS(flipaa_frame_create(&cfg, 8, 8, &r, &f), FLIPAA_ERROR_RECT);
	r = (flipaa_rect){ -1, 0, 3, 5 };
	CHECK_STATUS(flipaa_frame_create(&cfg, 8, 8, &r, &f), FLIPAA_ERROR_RECT);
#define BAD(field, value, want) do { c = cfg; c.field = value; CHECK_STATUS(flipaa_config_check(&c), want); \
		CHECK_STATUS(flipaa_frame_create(&c, 8, 8, NULL, &f), want); } while (0)
	BAD(primary, (flipaa_primary)(FLIPAA_PRIMARY_CORNERS + 1), FLIPAA_ERROR_OPTION);
	BAD(refine, (flipaa_refine)4, FLIPAA_ERROR_OPTION);
	BAD(escalate, FLIPAA_REFINE_RGSS4, FLIPAA_ERROR_OPTION);         /* same as refine */
	BAD(threshold_mode, (flipaa_threshold_mode)3, FLIPAA_ERROR_OPTION);
	BAD(flags, 0x200u, FLIPAA_ERROR_OPTION);
	BAD(isa, (flipaa_isa)9, FLIPAA_ERROR_OPTION);
	BAD(threshold_scale, 0.0, FLIPAA_ERROR_THRESHOLD);
	BAD(threshold_scale, NAN, FLIPAA_ERROR_THRESHOLD);
	BAD(threshold_scale, 1e9, FLIPAA_ERROR_THRESHOLD);
	BAD(threshold_floor, -0.1, FLIPAA_ERROR_THRESHOLD);
	BAD(threshold_cap, NAN, FLIPAA_ERROR_THRESHOLD);
	BAD(threshold_fixed, 4.5, FLIPAA_ERROR_THRESHOLD);
	BAD(threshold_fixed, -1.0, FLIPAA_ERROR_THRESHOLD);
	BAD(escalate_scale, INFINITY, FLIPAA_ERROR_THRESHOLD);
	BAD(primary_weight, 1.5, FLIPAA_ERROR_THRESHOLD);
	BAD(primary_weight, NAN, FLIPAA_ERROR_THRESHOLD);
	BAD(gamma, 0.0, FLIPAA_ERROR_GAMMA);
	BAD(gamma, NAN, FLIPAA_ERROR_GAMMA);
	BAD(jitter, 1.5, FLIPAA_ERROR_JITTER);
	BAD(jitter, -0.01, FLIPAA_ERROR_JITTER);
	BAD(allocator.free, fail_free, FLIPAA_ERROR_OPTION);              /* half an allocator */
#undef BAD
	c = cfg;
	c.refine = FLIPAA_REFINE_NONE;
	c.escalate = FLIPAA_REFINE_NROOKS16;
	CHECK_STATUS(flipaa_config_check(&c), FLIPAA_ERROR_OPTION);
	/* the tree: FLIPTRI only, no second pattern, depth 1..4 */
	c = cfg;
	c.refine = FLIPAA_REFINE_TREE;
	c.escalate = FLIPAA_REFINE_NONE;
	for (s = 0; s <= FLIPAA_TREE_MAX_DEPTH + 1; s++) {
		c.tree_depth = s;
		CHECK_STATUS(flipaa_config_check(&c), s >= 1 && s <= FLIPAA_TREE_MAX_DEPTH ? FLIPAA_OK : FLIPAA_ERROR_OPTION);
	}
	c.tree_depth = 2;
	c.escalate = FLIPAA_REFINE_NROOKS16;
	CHECK_STATUS(flipaa_config_check(&c), FLIPAA_ERROR_OPTION);
	c.escalate = FLIPAA_REFINE_NONE;
	c.primary = FLIPAA_PRIMARY_FLIPQUAD;
	CHECK_STATUS(flipaa_config_check(&c), FLIPAA_ERROR_OPTION);
	c.primary = FLIPAA_PRIMARY_CORNERS;
	CHECK_STATUS(flipaa_config_check(&c), FLIPAA_OK);
	/* calls out of order and bad tiles */
	CHECK_STATUS(flipaa_frame_create(&cfg, 8, 8, NULL, &f), FLIPAA_OK);
	r = (flipaa_rect){ 0, 0, 8, 8 };
	CHECK_STATUS(flipaa_render_tile(f, &r, tu_trace, &(tu_scene){ 0, 3 }, img, 40, NULL, 0, NULL), FLIPAA_ERROR_STATE);
	CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_OK);
	CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_ERROR_STATE);
	CHECK_STATUS(flipaa_presample(f, &r, tu_trace, NULL, NULL), FLIPAA_ERROR_STATE);
	CHECK_STATUS(flipaa_render_tile(f, &r, tu_trace, NULL, img, 39, NULL, 0, NULL), FLIPAA_ERROR_STRIDE);
	CHECK_STATUS(flipaa_render_tile(f, &r, tu_trace, NULL, img, 40, (uint8_t *)img, 7, NULL), FLIPAA_ERROR_STRIDE);
	CHECK_STATUS(flipaa_render_tile(f, &r, NULL, NULL, img, 40, NULL, 0, NULL), FLIPAA_ERROR_NULL);
	CHECK_STATUS(flipaa_render_tile(f, &r, tu_trace, NULL, NULL, 40, NULL, 0, NULL), FLIPAA_ERROR_NULL);
	r = (flipaa_rect){ 4, 4, 9, 8 };
	CHECK_STATUS(flipaa_render_tile(f, &r, tu_trace, NULL, img, 40, NULL, 0, NULL), FLIPAA_ERROR_RECT);
	r = (flipaa_rect){ 4, 4, 4, 8 };
	CHECK_STATUS(flipaa_render_tile(f, &r, tu_trace, NULL, img, 40, NULL, 0, NULL), FLIPAA_ERROR_RECT);
	CHECK_STATUS(flipaa_frame_set_previous_mean(f, 0.1), FLIPAA_ERROR_STATE);
	flipaa_frame_destroy(f);
	flipaa_frame_destroy(NULL);
	cfg.threshold_mode = FLIPAA_THRESHOLD_FIXED;
	CHECK_STATUS(flipaa_frame_create(&cfg, 8, 8, NULL, &f), FLIPAA_OK);
	r = (flipaa_rect){ 0, 0, 8, 8 };
	CHECK_STATUS(flipaa_presample(f, &r, tu_trace, NULL, NULL), FLIPAA_ERROR_STATE);
	CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_ERROR_STATE);
	flipaa_frame_destroy(f);
	for (s = 0; s <= 15; s++)
		CHECK(strcmp(flipaa_status_string((flipaa_status)s), "unknown status") != 0);
	CHECK(strcmp(flipaa_status_string((flipaa_status)16), "unknown status") == 0);
	CHECK(strcmp(flipaa_status_string((flipaa_status)-1), "unknown status") == 0);
}

/* ---- allocation failure and abort ---------------------------------------- */
/* fails every allocation from the (left + 1)-th on; counts calls and live blocks */
typedef struct failing { int left, live, calls; } failing;

static void *fail_alloc(void *opaque, size_t size)
{
	failing *fl = (failing *)opaque;
	void *p;
	fl->calls++;
	if (fl->left-- <= 0)
		return NULL;
	p = malloc(size);
	if (p)
		fl->live++;
	return p;
}

static void fail_free(void *opaque, void *p)
{
	((failing *)opaque)->live--;
	free(p);
}

static int abort_after(const flipaa_trace_args *a)
{
	int *left = (int *)a->user;
	int l;
	for (l = 0; l < 4; l++) {
		a->r[l] = a->g[l] = a->b[l] = (float)(a->x[l] * 0.01);
		a->f[l] = a->t[l] = 0.0f;
	}
	return --*left < 0;
}

/* one 16x16 tile of the high preset (refinement and escalation packets
 * after the primary ones) whose trace aborts after `left` packets; the
 * frame-mode presample pass runs to the end first.  Returns the tile
 * call's status; *packets gets the packets the tile handed out. */
static flipaa_status abort_tile(flipaa_threshold_mode mode, int left, float *img, uint8_t *counts, uint64_t *packets)
{
	flipaa_config cfg;
	flipaa_frame *f;
	flipaa_rect all = { 0, 0, 16, 16 };
	flipaa_stats st = { 0 };
	int never = 1 << 30;
	flipaa_status s;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_HIGH);
	cfg.threshold_mode = mode;
	cfg.threshold_fixed = 0.0;
	CHECK_STATUS(flipaa_frame_create(&cfg, 16, 16, NULL, &f), FLIPAA_OK);
	if (mode == FLIPAA_THRESHOLD_FRAME) {
		CHECK_STATUS(flipaa_presample(f, &all, abort_after, &never, NULL), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_OK);
	}
	s = flipaa_render_tile(f, &all, abort_after, &left, img, 16 * 5, counts, 16, &st);
	*packets = st.packets;
	flipaa_frame_destroy(f);
	return s;
}

static void faults(void)
{
	int mode, n;
	/* every allocation a render makes is needed: with the n-th of the
	 * `calls` allocations of a full render failing, the render returns
	 * NOMEM (a kernel that bypassed the allocator would return OK at
	 * n = 0); with none failing it returns OK; nothing leaks either way */
	for (mode = 0; mode < 3; mode++) {
		flipaa_config cfg;
		float img[16 * 16 * 5];
		failing all = { 1 << 30, 0, 0 };
		flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
		cfg.threshold_mode = (flipaa_threshold_mode)mode;
		cfg.allocator.alloc = fail_alloc;
		cfg.allocator.free = fail_free;
		cfg.allocator.opaque = &all;
		CHECK_STATUS(tu_render(&cfg, 16, 16, NULL, 8, 8, tu_trace, &(tu_scene){ 0, 3 }, img, NULL, NULL, NULL), FLIPAA_OK);
		CHECK(all.live == 0);
		CHECK(all.calls > 0);
		for (n = 0; n <= all.calls; n++) {
			failing fl = { n, 0, 0 };
			flipaa_status st;
			cfg.allocator.opaque = &fl;
			st = tu_render(&cfg, 16, 16, NULL, 8, 8, tu_trace, &(tu_scene){ 0, 3 }, img, NULL, NULL, NULL);
			if (st != (n < all.calls ? FLIPAA_ERROR_NOMEM : FLIPAA_OK)) {
				if (n < all.calls)
					fprintf(stderr, "mode %d: allocation %d of %d failing: render returned %s\n", mode,
					        n + 1, all.calls, flipaa_status_string(st));
				else
					fprintf(stderr, "mode %d: no allocation failing: render returned %s\n", mode,
					        flipaa_status_string(st));
				tu_failures++;
			}
			CHECK(fl.live == 0);   /* nothing leaks on any failure path */
		}
		printf("faults: mode %d: each of the %d allocations failed in turn\n", mode, all.calls);
	}
	/* an abort during the presample pass or the one-pass tiles */
	for (mode = 0; mode < 3; mode++)
		for (n = 0; n < 40; n += 7) {
			flipaa_config cfg;
			float img[16 * 16 * 5];
			int left = n;
			flipaa_status st;
			flipaa_config_preset(&cfg, FLIPAA_PRESET_HIGH);
			cfg.threshold_mode = (flipaa_threshold_mode)mode;
			cfg.threshold_fixed = 0.0;
			st = tu_render(&cfg, 16, 16, NULL, 8, 8, abort_after, &left, img, NULL, NULL, NULL);
			CHECK(st == FLIPAA_ERROR_ABORTED);
		}
	/* an aborted tile call writes nothing to out or counts, wherever its
	 * packets stop (primary, refinement, escalation) */
	for (mode = 0; mode < 3; mode++) {
		static float img[16 * 16 * 5], sentinel[16 * 16 * 5];
		uint8_t counts[16 * 16];
		uint64_t packets, total;
		int aborted = 0;
		memset(sentinel, 0x7d, sizeof sentinel);
		CHECK_STATUS(abort_tile((flipaa_threshold_mode)mode, 1 << 30, img, counts, &total), FLIPAA_OK);
		CHECK(total > 0);
		for (n = 0; n < (int)total; n++) {
			flipaa_status st;
			memcpy(img, sentinel, sizeof img);
			memset(counts, 0x7d, sizeof counts);
			st = abort_tile((flipaa_threshold_mode)mode, n, img, counts, &packets);
			if (st != FLIPAA_ERROR_ABORTED || memcmp(img, sentinel, sizeof img) ||
			    memcmp(counts, sentinel, sizeof counts)) {
				fprintf(stderr, "mode %d, abort after %d of %d packets: %s, %s\n", mode, n, (int)total,
				        flipaa_status_string(st),
				        memcmp(img, sentinel, sizeof img) || memcmp(counts, sentinel, sizeof counts)
				                ? "output written" : "nothing written");
				tu_failures++;
			} else
				aborted++;
		}
		CHECK(aborted == (int)total);
		printf("faults: mode %d: the tile aborted after each of its %d packets, nothing written\n", mode, aborted);
	}
}

/* ---- statistics and the sample-count map agree ---------------------------- */
static void counting(void)
{
	int preset;
	for (preset = 0; preset < FLIPAA_PRESET_COUNT; preset++) {
		flipaa_config cfg;
		flipaa_stats st;
		float *img = malloc(50 * 30 * 5 * sizeof(float));
		uint8_t counts[50 * 30];
		uint64_t sum = 0;
		int p, k;
		flipaa_config_preset(&cfg, (flipaa_preset)preset);
		k = cfg.primary == FLIPAA_PRIMARY_FLIPTRI ? 3 : 4;
		memset(&st, 0, sizeof st);
		CHECK_STATUS(tu_render(&cfg, 50, 30, NULL, 16, 16, tu_trace, &(tu_scene){ 0, 3 }, img, counts, &st, NULL), FLIPAA_OK);
		for (p = 0; p < 50 * 30; p++)
			sum += counts[p];
		CHECK(st.pixels == 50 * 30);
		if (cfg.flags & FLIPAA_FLAG_NOISE_TREE) {
			/* fast's refined pixels count 3 + 4 samples or more, the
			 * tree's their 9 or more lattice points */
			CHECK(sum >= (uint64_t)k * (50 * 30 - st.pixels_refined) + 7 * st.pixels_refined);
			CHECK(st.refine_rays <= 6 * st.pixels_refined);
		} else if (cfg.refine == FLIPAA_REFINE_TREE) {
			/* a refined pixel counts its lattice points (9 or more), which
			 * it shares with its neighbours */
			CHECK(sum >= (uint64_t)k * (50 * 30 - st.pixels_refined) + 9 * st.pixels_refined);
			CHECK(st.refine_rays <= 6 * st.pixels_refined);
		} else {
			CHECK(sum == (uint64_t)k * 50 * 30 + st.refine_rays + st.escalate_rays);
			CHECK(st.refine_rays == st.pixels_refined * (cfg.refine == FLIPAA_REFINE_RGSS4 ? 4 : 16));
		}
		CHECK(st.pixels_refined > 0);
		if (preset == FLIPAA_PRESET_PAPER_TRI || preset == FLIPAA_PRESET_PAPER_QUAD)
			CHECK(st.pixels_refined < st.pixels);
		CHECK(st.active_lanes == st.primary_rays + st.refine_rays + st.escalate_rays);
		printf("%-10s 50x30: %.3f rays/px, %.1f%% refined, %.1f%% escalated, lanes %.1f%%\n",
		       flipaa_preset_name((flipaa_preset)preset),
		       (double)(st.primary_rays + st.refine_rays + st.escalate_rays) / st.pixels,
		       100.0 * st.pixels_refined / st.pixels, 100.0 * st.pixels_escalated / st.pixels,
		       100.0 * st.active_lanes / (4.0 * st.packets));
		free(img);
	}
}

/* ---- names ---------------------------------------------------------------- */
/* Every value's name parses back to it, and the names are the ones the
 * README, the man page and POV-Ray's options use. */
static void names(void)
{
	static const char *const presets[] = { "paper-tri", "paper-quad", "fast", "high", "tree",
	                                       "fast-noise", "tree-noise", "corners", "corners-tree", "hybrid" };
	static const char *const modes[] = { "frame", "previous", "fixed" };
	static const char *const isas[] = { "auto", "scalar", "sse2", "sse41" };
	flipaa_preset p;
	flipaa_threshold_mode m;
	flipaa_isa a;
	int v;
	CHECK(FLIPAA_PRESET_COUNT == 10 && FLIPAA_THRESHOLD_MODE_COUNT == 3 && FLIPAA_ISA_COUNT == 4);
	for (v = 0; v < FLIPAA_PRESET_COUNT; v++) {
		CHECK(flipaa_preset_name((flipaa_preset)v) && strcmp(flipaa_preset_name((flipaa_preset)v), presets[v]) == 0);
		CHECK_STATUS(flipaa_preset_from_name(presets[v], &p), FLIPAA_OK);
		CHECK(p == (flipaa_preset)v);
	}
	for (v = 0; v < FLIPAA_THRESHOLD_MODE_COUNT; v++) {
		CHECK(flipaa_threshold_mode_name((flipaa_threshold_mode)v) &&
		      strcmp(flipaa_threshold_mode_name((flipaa_threshold_mode)v), modes[v]) == 0);
		CHECK_STATUS(flipaa_threshold_mode_from_name(modes[v], &m), FLIPAA_OK);
		CHECK(m == (flipaa_threshold_mode)v);
	}
	for (v = 0; v < FLIPAA_ISA_COUNT; v++) {
		CHECK(flipaa_isa_name((flipaa_isa)v) && strcmp(flipaa_isa_name((flipaa_isa)v), isas[v]) == 0);
		CHECK_STATUS(flipaa_isa_from_name(isas[v], &a), FLIPAA_OK);
		CHECK(a == (flipaa_isa)v);
	}
	CHECK(flipaa_preset_name((flipaa_preset)FLIPAA_PRESET_COUNT) == NULL);
	CHECK(flipaa_threshold_mode_name((flipaa_threshold_mode)-1) == NULL);
	CHECK(flipaa_isa_name((flipaa_isa)FLIPAA_ISA_COUNT) == NULL);
	/* unknown, empty, differently cased names leave *out alone */
	p = FLIPAA_PRESET_HIGH;
	CHECK_STATUS(flipaa_preset_from_name("Fast", &p), FLIPAA_ERROR_PRESET);
	CHECK_STATUS(flipaa_preset_from_name("", &p), FLIPAA_ERROR_PRESET);
	CHECK(p == FLIPAA_PRESET_HIGH);
	m = FLIPAA_THRESHOLD_FIXED;
	CHECK_STATUS(flipaa_threshold_mode_from_name("frames", &m), FLIPAA_ERROR_OPTION);
	CHECK(m == FLIPAA_THRESHOLD_FIXED);
	a = FLIPAA_ISA_SSE2;
	CHECK_STATUS(flipaa_isa_from_name("SSE4.1", &a), FLIPAA_ERROR_OPTION);
	CHECK(a == FLIPAA_ISA_SSE2);
	CHECK_STATUS(flipaa_preset_from_name(NULL, &p), FLIPAA_ERROR_NULL);
	CHECK_STATUS(flipaa_threshold_mode_from_name("frame", NULL), FLIPAA_ERROR_NULL);
	CHECK_STATUS(flipaa_isa_from_name(NULL, &a), FLIPAA_ERROR_NULL);
}

int main(void)
{
	names();
	traced_once();
	tiling_independence();
	partial_renders();
	store_given_back();
	halo();
	thresholds();
	nonfinite();
	cut_blocks();
	transmit_store();
	hot_pixel_frame();
	quadrants();
	tree();
	hybrid();
	bad_input();
	faults();
	counting();
	TU_DONE();
}
