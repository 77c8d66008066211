/*
 * refine_tree.c - hierarchical refinement of one pixel (FLIPAA_REFINE_TREE).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * A refined pixel is divided into quadrants, and a cell whose four corner
 * samples still differ by more than the subdivision threshold into four
 * again, down to cells of 1/2^depth px: the recursion of POV-Ray's method 2,
 * started from FLIPTRI or from the pixel's corners (CORNERS, method 2's own
 * start).  Every point is a corner of a dyadic lattice named
 * by global coordinates (flipaa_impl.h), so a corner or edge point is the
 * same point for both cells, both pixels and both tiles that have it: a tile
 * call traces each point once, and a cell that an edge does not cross costs
 * nothing beyond its corners.  The primary samples are points of the
 * lattice (FLIPTRI's three: edge midpoints and one corner of the
 * half-pixel level; CORNERS' four: the pixel's corners) and are taken from
 * the store, not traced again.
 *
 * A pixel's colour is the trapezoid rule over its leaf cells: each leaf
 * contributes the mean of its four corners, weighted by its area (the box
 * filter over the cells).  Every point's value depends only on its position,
 * and every decision only on the pixel's own points, so the image is
 * independent of tiling, tile order and threads; only the ray count grows
 * where a point on a tile border is traced by both tiles.
 */
#include "flipaa_impl.h"

#include <string.h>

#define FA_TREE_MAX_DEPTH FLIPAA_TREE_MAX_DEPTH

typedef struct fa_tree_entry {
	uint64_t key;    /* 0 = empty */
	fa_sample s;
} fa_tree_entry;

/* The points one tile call has traced (open addressing, grows): the
 * strategy's per-call state. */
typedef struct fa_tree_cache {
	const flipaa_config *cfg;
	fa_tree_entry *e;
	size_t cap, used;
} fa_tree_cache;

/* Points a pixel can have: (FA_TREE_RES + 1)^2 at full depth. */
#define FA_TREE_SIDE (FA_TREE_RES + 1)
#define FA_TREE_POINTS (FA_TREE_SIDE * FA_TREE_SIDE)
/* Cells of one level: 4^FA_TREE_MAX_DEPTH at the deepest. */
#define FA_TREE_CELLS (FA_TREE_RES * FA_TREE_RES)

static flipaa_status tree_begin(const flipaa_frame *fr, void **call)
{
	fa_tree_cache *c = (fa_tree_cache *)fa_alloc(&fr->cfg, sizeof *c);
	if (!c)
		return FLIPAA_ERROR_NOMEM;
	c->cfg = &fr->cfg;
	c->e = NULL;
	c->cap = 0;
	c->used = 0;
	*call = c;
	return FLIPAA_OK;
}

static void tree_end(const flipaa_frame *fr, void *call)
{
	fa_tree_cache *c = (fa_tree_cache *)call;
	fa_free(&fr->cfg, c->e);
	fa_free(&fr->cfg, c);
}

/* Lattice coordinates are below FLIPAA_MAX_DIM * FA_TREE_RES + 1 < 2^21. */
static uint64_t point_key(int X, int Y)
{
	return ((uint64_t)(uint32_t)X << 21 | (uint64_t)(uint32_t)Y) + 1u;
}

static size_t key_slot(uint64_t key, size_t cap)
{
	uint64_t h = key * 0x9E3779B97F4A7C15ull;
	return (size_t)(h >> 17) & (cap - 1);
}

static fa_tree_entry *cache_find(const fa_tree_cache *c, uint64_t key)
{
	size_t s;
	if (c->cap == 0)
		return NULL;
	for (s = key_slot(key, c->cap);; s = (s + 1) & (c->cap - 1)) {
		if (c->e[s].key == key)
			return &c->e[s];
		if (c->e[s].key == 0)
			return NULL;
	}
}

/* Make room for `more` insertions at a load of at most one half. */
static flipaa_status cache_reserve(const flipaa_config *cfg, fa_tree_cache *c, size_t more)
{
	size_t cap = c->cap ? c->cap : 1024, k;
	fa_tree_entry *e;
	while ((c->used + more) * 2 > cap) {
		if (cap > SIZE_MAX / 2 / sizeof *e)
			return FLIPAA_ERROR_NOMEM;
		cap *= 2;
	}
	if (cap == c->cap)
		return FLIPAA_OK;
	e = (fa_tree_entry *)fa_alloc(cfg, cap * sizeof *e);
	if (!e)
		return FLIPAA_ERROR_NOMEM;
	memset(e, 0, cap * sizeof *e);
	for (k = 0; k < c->cap; k++) {
		size_t s;
		if (c->e[k].key == 0)
			continue;
		for (s = key_slot(c->e[k].key, cap); e[s].key != 0; s = (s + 1) & (cap - 1))
			;
		e[s] = c->e[k];
	}
	fa_free(cfg, c->e);
	c->e = e;
	c->cap = cap;
	return FLIPAA_OK;
}

/* Insert a key known to be absent (room reserved). */
static fa_tree_entry *cache_insert(fa_tree_cache *c, uint64_t key)
{
	size_t s;
	for (s = key_slot(key, c->cap); c->e[s].key != 0; s = (s + 1) & (c->cap - 1))
		;
	c->e[s].key = key;
	c->used++;
	return &c->e[s];
}

/* The level a lattice point first appears at (1 = half-pixel points). */
static int point_level(int X, int Y)
{
	int l;
	for (l = 1; l < FA_TREE_MAX_DEPTH; l++) {
		int step = FA_TREE_RES >> l;
		if (X % step == 0 && Y % step == 0)
			return l;
	}
	return FA_TREE_MAX_DEPTH;
}

/* The pixel's request list: points it needs that no call traced yet. */
typedef struct tree_batch {
	int n;
	int X[FA_TREE_POINTS], Y[FA_TREE_POINTS];
} tree_batch;

/* The pixel's own view: which lattice points (local 0..FA_TREE_RES) it has
 * and a copy of their samples, so that the cells' tests and sums read an
 * array instead of the call's hash table (each point is read by up to four
 * cells on two passes a level). */
typedef struct tree_pixel {
	int X0, Y0;                       /* lattice coordinates of its corner */
	int npts;
	uint8_t have[FA_TREE_POINTS];
	fa_sample s[FA_TREE_POINTS];      /* valid where have[], once traced */
} tree_pixel;

/* Note local point (x, y) of the pixel: its sample from the call's cache,
 * or queued for tracing if new (trace_batch fills it in). */
static void want_point(const fa_tree_cache *c, tree_pixel *px, tree_batch *b, int x, int y)
{
	int k = y * FA_TREE_SIDE + x;
	const fa_tree_entry *e;
	if (px->have[k])
		return;
	px->have[k] = 1;
	px->npts++;
	e = cache_find(c, point_key(px->X0 + x, px->Y0 + y));
	if (e) {
		px->s[k] = e->s;
		return;
	}
	/* new to the call; the batch is this pixel's and have[] lets each of
	 * its points in once, so it is not in the batch yet */
	b->X[b->n] = px->X0 + x;
	b->Y[b->n] = px->Y0 + y;
	b->n++;
}

/* Trace the pixel's queued points in packets of four, jittered by their
 * global name within a quarter of their own level's spacing either way,
 * into the call's cache and the pixel's copies. */
static flipaa_status trace_batch(const flipaa_frame *fr, fa_tree_cache *c, const fa_tracer *tr,
                                 tree_batch *b, tree_pixel *px, unsigned kind)
{
	const double inv = 1.0 / FA_TREE_RES;
	flipaa_status st;
	int base, l;
	if (b->n == 0)
		return FLIPAA_OK;
	st = cache_reserve(&fr->cfg, c, (size_t)b->n);
	if (st != FLIPAA_OK)
		return st;
	for (base = 0; base < b->n; base += 4) {
		fa_packet p;
		for (l = 0; l < 4; l++) {
			int q = base + l;
			p.valid[l] = 0;
			p.x[l] = p.y[l] = 0.0;
			if (q >= b->n)
				continue;
			p.valid[l] = -1;
			p.x[l] = b->X[q] * inv - 0.5;
			p.y[l] = b->Y[q] * inv - 0.5;
			if (fr->cfg.jitter > 0.0) {
				/* points on the image's own border stay on it */
				double a = fr->cfg.jitter * 0.5 / (double)(1 << point_level(b->X[q], b->Y[q]));
				if (b->X[q] > 0 && b->X[q] < fr->width * FA_TREE_RES)
					p.x[l] += a * (fa_jitter_hash(b->X[q], b->Y[q], 3, 0, 0) - 0.5);
				if (b->Y[q] > 0 && b->Y[q] < fr->height * FA_TREE_RES)
					p.y[l] += a * (fa_jitter_hash(b->X[q], b->Y[q], 3, 0, 1) - 0.5);
			}
		}
		if (fa_trace_packet(tr, &p, kind))
			return FLIPAA_ERROR_ABORTED;
		for (l = 0; l < 4 && base + l < b->n; l++) {
			const int X = b->X[base + l], Y = b->Y[base + l];
			fa_tree_entry *e = cache_insert(c, point_key(X, Y));
			fa_fill_sample(fr, &e->s, &p, l);
			if (e->s.bad)
				tr->stats->nonfinite_samples++;
			px->s[(Y - px->Y0) * FA_TREE_SIDE + (X - px->X0)] = e->s;
		}
	}
	b->n = 0;
	return FLIPAA_OK;
}

typedef struct tree_cell {
	uint8_t x, y;   /* local lattice coordinates of the top-left corner */
	uint8_t split;
} tree_cell;

static const fa_sample *point_at(const tree_pixel *px, int x, int y)
{
	return &px->s[y * FA_TREE_SIDE + x];
}

/* The running result of a pixel. */
typedef struct fa_tree_result {
	float sum[FA_CH]; /* weighted sum of the pixel's good points */
	float weight;     /* the sum of their weights */
	int deepest;      /* deepest level a cell reached (1..depth) */
} fa_tree_result;

static flipaa_status refine_tree(const flipaa_frame *fr, const fa_tracer *tr, void *call,
                                 const fa_pixel *pix, fa_refined *out)
{
	const flipaa_config *cfg = &fr->cfg;
	fa_tree_cache *c = (fa_tree_cache *)call;
	const int i = pix->i, j = pix->j;
	const fa_sample *const *prim = pix->prim;
	fa_tree_result r, *res = &r;
	const int depth = cfg->tree_depth;
	tree_pixel px;
	tree_batch b;
	tree_cell cur[FA_TREE_CELLS], next[FA_TREE_CELLS];
	int ncur, nnext, level, s, ch;
	flipaa_status st;

	memset(res, 0, sizeof *res);
	memset(px.have, 0, sizeof px.have);
	px.X0 = i * FA_TREE_RES;
	px.Y0 = j * FA_TREE_RES;
	px.npts = 0;
	b.n = 0;

	/* the primary samples: points of the half-pixel level (FLIPTRI's)
	 * or the pixel's corners (CORNERS'), from the store */
	st = cache_reserve(cfg, c, 4);
	if (st != FLIPAA_OK)
		return st;
	{
		fa_ref refs[4];
		int k = fa_pixel_refs(cfg->primary, i, j, refs);
		for (s = 0; s < k; s++) {
			double x, y;
			uint64_t key;
			fa_sample_position(cfg->primary, &refs[s], &x, &y);
			key = point_key((int)((x + 0.5) * FA_TREE_RES), (int)((y + 0.5) * FA_TREE_RES));
			if (!cache_find(c, key))
				cache_insert(c, key)->s = *prim[s];
		}
	}

	/* level 1: the 3 x 3 points of the quadrants */
	{
		const int h = FA_TREE_RES / 2;
		int x, y;
		for (y = 0; y <= FA_TREE_RES; y += h)
			for (x = 0; x <= FA_TREE_RES; x += h)
				want_point(c, &px, &b, x, y);
		st = trace_batch(fr, c, tr, &b, &px, FLIPAA_RAYS_REFINE);
		if (st != FLIPAA_OK)
			return st;
		ncur = 0;
		for (y = 0; y < FA_TREE_RES; y += h)
			for (x = 0; x < FA_TREE_RES; x += h) {
				cur[ncur].x = (uint8_t)x;
				cur[ncur].y = (uint8_t)y;
				cur[ncur].split = 0;
				ncur++;
			}
	}

	for (level = 1; level <= depth && ncur > 0; level++) {
		const int size = FA_TREE_RES >> level, h = size / 2;
		const float w = (float)(1 << 2 * (depth - level)); /* the cell's area */
		int q, nsplit = 0;
		res->deepest = level;
		/* which cells still differ */
		for (q = 0; q < ncur; q++) {
			const fa_sample *cn[4];
			uint32_t d = 0;
			int a, bb, bad = 0;
			cn[0] = point_at(&px, cur[q].x, cur[q].y);
			cn[1] = point_at(&px, cur[q].x + size, cur[q].y);
			cn[2] = point_at(&px, cur[q].x, cur[q].y + size);
			cn[3] = point_at(&px, cur[q].x + size, cur[q].y + size);
			for (a = 0; a < 4; a++)
				bad |= cn[a]->bad;
			if (level < depth && !bad) {
				for (a = 0; a < 4; a++)
					for (bb = a + 1; bb < 4; bb++) {
						uint32_t v = fa_gradient(cn[a]->e, cn[bb]->e);
						d = v > d ? v : d;
					}
			}
			cur[q].split = (uint8_t)(level < depth && !bad && (uint64_t)d > fr->escalate_above);
		}
		/* FLIPAA_FLAG_NOISE: four siblings (the quadrants of the pixel or
		 * of a divided cell, consecutive in cur) whose nine corners do not
		 * fit one edge look like noise, which more rays only average */
		if (cfg->flags & FLIPAA_FLAG_NOISE) {
			for (q = 0; q + 3 < ncur; q += 4) {
				const fa_sample *nine[9];
				int a;
				if (!(cur[q].split | cur[q + 1].split | cur[q + 2].split | cur[q + 3].split))
					continue;
				for (a = 0; a < 9; a++)
					nine[a] = point_at(&px, cur[q].x + (a % 3) * size, cur[q].y + (a / 3) * size);
				if (fa_noise_like(nine, 9))
					cur[q].split = cur[q + 1].split = cur[q + 2].split = cur[q + 3].split = 0;
			}
		}
		/* leaves: the mean of the corners, by area */
		nnext = 0;
		for (q = 0; q < ncur; q++) {
			int a;
			if (cur[q].split) {
				nsplit++;
				continue;
			}
			for (a = 0; a < 4; a++) {
				const fa_sample *p = point_at(&px, cur[q].x + (a & 1) * size,
				                              cur[q].y + (a >> 1) * size);
				if (p->bad)
					continue;
				for (ch = 0; ch < FA_CH; ch++)
					res->sum[ch] = res->sum[ch] + w * p->c[ch];
				res->weight = res->weight + w;
			}
		}
		if (nsplit == 0)
			break;
		/* divide: edge midpoints and centre of each dividing cell */
		for (q = 0; q < ncur; q++) {
			int x = cur[q].x, y = cur[q].y, a;
			if (!cur[q].split)
				continue;
			want_point(c, &px, &b, x + h, y);
			want_point(c, &px, &b, x, y + h);
			want_point(c, &px, &b, x + h, y + h);
			want_point(c, &px, &b, x + size, y + h);
			want_point(c, &px, &b, x + h, y + size);
			for (a = 0; a < 4; a++) {
				next[nnext].x = (uint8_t)(x + (a & 1) * h);
				next[nnext].y = (uint8_t)(y + (a >> 1) * h);
				next[nnext].split = 0;
				nnext++;
			}
		}
		st = trace_batch(fr, c, tr, &b, &px, FLIPAA_RAYS_ESCALATE);
		if (st != FLIPAA_OK)
			return st;
		memcpy(cur, next, (size_t)nnext * sizeof *cur);
		ncur = nnext;
	}
	for (ch = 0; ch < FA_CH; ch++)
		out->sum[ch] = res->sum[ch];
	out->weight = res->weight;
	out->samples = px.npts;
	out->escalated = res->deepest > 1;
	out->own_primaries = 1;
	return FLIPAA_OK;
}

const fa_refiner fa_refiner_tree = { "tree", refine_tree, tree_begin, tree_end };
