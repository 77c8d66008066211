/*
 * testutil.h - small helpers shared by the kernel's unit tests.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * Exit codes follow automake: 0 pass, 77 skip, 99 hard error; a failed
 * check exits 1 after printing where it failed.
 */
#ifndef FLIPAA_TESTUTIL_H
#define FLIPAA_TESTUTIL_H

/* the tests check the pattern helpers too */
#define FLIPAA_EXPERIMENTAL_API 1
#include "flipaa.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int tu_failures;

#define CHECK(cond) do { \
	if (!(cond)) { \
		fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
		tu_failures++; \
	} \
} while (0)

#define CHECK_STATUS(expr, want) do { \
	flipaa_status tu_s = (expr); \
	if (tu_s != (want)) { \
		fprintf(stderr, "%s:%d: %s returned %d (%s), wanted %d (%s)\n", __FILE__, __LINE__, \
		        #expr, (int)tu_s, flipaa_status_string(tu_s), (int)(want), flipaa_status_string(want)); \
		tu_failures++; \
	} \
} while (0)

#define TU_DONE() do { \
	if (tu_failures) { fprintf(stderr, "%d check(s) failed\n", tu_failures); return 1; } \
	return 0; \
} while (0)

/* A painted test scene: edges, a ramp, texture-like noise and, when
 * `specials` is set, NaN, +-Inf, 1e30, negatives and denormals at a few
 * hashed positions.  A pure function of the position, so any tiling or
 * order must give the same image. */
typedef struct tu_scene {
	int specials;
	double scale;        /* feature size in pixels */
} tu_scene;

static inline uint32_t tu_hash(double x, double y)
{
	uint64_t a, b, h;
	memcpy(&a, &x, sizeof a);
	memcpy(&b, &y, sizeof b);
	h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
	h ^= h >> 29;
	h *= 0xBF58476D1CE4E5B9ull;
	h ^= h >> 32;
	return (uint32_t)h;
}

static inline void tu_paint(const tu_scene *sc, double x, double y, float c[5])
{
	double s = sc->scale > 0 ? sc->scale : 7.0;
	double d = sqrt((x - 3.1 * s) * (x - 3.1 * s) + (y - 2.3 * s) * (y - 2.3 * s));
	double edge = d < 2.0 * s ? 1.0 : 0.1;
	double stripes = fmod(floor((x + 0.37 * y) / (0.45 * s)), 2.0) == 0.0 ? 0.8 : 0.2;
	double ramp = fmod(x * 0.013 + y * 0.007, 1.0);
	uint32_t h = tu_hash(x, y);
	c[0] = (float)(0.6 * edge + 0.4 * ramp);
	c[1] = (float)(y > 3.0 * s + 0.3 * x ? stripes : 0.5 * ramp);
	c[2] = (float)((h & 0xff) / 1024.0 + 0.1);
	c[3] = 0.0f;
	c[4] = (float)(x < 1.5 * s ? 0.5 : 0.0);
	if (sc->specials) {
		switch (h % 61) {
		case 0: c[0] = NAN; break;
		case 1: c[1] = INFINITY; break;
		case 2: c[2] = -INFINITY; break;
		case 3: c[0] = 1e30f; break;
		case 4: c[1] = -0.75f; break;
		case 5: c[2] = 1e-40f; break;  /* denormal */
		case 6: c[0] = -0.0f; break;
		default: break;
		}
	}
}

static inline int tu_trace(const flipaa_trace_args *a)
{
	const tu_scene *sc = (const tu_scene *)a->user;
	int l;
	for (l = 0; l < 4; l++) {
		float c[5];
		if (!a->valid[l])
			continue;
		tu_paint(sc, a->x[l], a->y[l], c);
		a->r[l] = c[0]; a->g[l] = c[1]; a->b[l] = c[2]; a->f[l] = c[3]; a->t[l] = c[4];
	}
	return 0;
}

/* Render a whole frame in tiles of tw x th (frame or one-pass mode) into
 * img (5 floats per pixel, full image size) and counts (full image). */
/* Answer every active lane of a packet with the grey grey(user, x, y)
 * (filter and transmit 0): the body of the tests' single-channel scenes. */
static inline int tu_trace_grey(const flipaa_trace_args *a, float (*grey)(const void *user, double x, double y))
{
	int l;
	for (l = 0; l < 4; l++) {
		float v;
		if (!a->valid[l])
			continue;
		v = grey(a->user, a->x[l], a->y[l]);
		a->r[l] = a->g[l] = a->b[l] = v;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

static inline flipaa_status tu_render(const flipaa_config *cfg, int w, int h, const flipaa_rect *win,
                               int tw, int th, flipaa_trace_fn fn, void *user,
                               float *img, uint8_t *counts, flipaa_stats *stats, double *threshold)
{
	flipaa_frame *f;
	flipaa_rect wr = win ? *win : (flipaa_rect){ 0, 0, w, h };
	flipaa_status st = flipaa_frame_create(cfg, w, h, win, &f);
	int x, y;
	if (st != FLIPAA_OK)
		return st;
	if (cfg->threshold_mode == FLIPAA_THRESHOLD_FRAME) {
		for (y = wr.y0; y < wr.y1; y += th)
			for (x = wr.x0; x < wr.x1; x += tw) {
				flipaa_rect t = { x, y, x + tw < wr.x1 ? x + tw : wr.x1, y + th < wr.y1 ? y + th : wr.y1 };
				st = flipaa_presample(f, &t, fn, user, stats);
				if (st != FLIPAA_OK)
					goto out;
			}
		st = flipaa_frame_finish_presample(f);
		if (st != FLIPAA_OK)
			goto out;
	}
	for (y = wr.y0; y < wr.y1; y += th)
		for (x = wr.x0; x < wr.x1; x += tw) {
			flipaa_rect t = { x, y, x + tw < wr.x1 ? x + tw : wr.x1, y + th < wr.y1 ? y + th : wr.y1 };
			st = flipaa_render_tile(f, &t, fn, user, img + ((size_t)y * w + x) * 5, (size_t)w * 5,
			                        counts ? counts + (size_t)y * w + x : NULL, (size_t)w, stats);
			if (st != FLIPAA_OK)
				goto out;
		}
	if (threshold)
		flipaa_frame_threshold(f, threshold);
out:
	flipaa_frame_destroy(f);
	return st;
}

#endif /* FLIPAA_TESTUTIL_H */
