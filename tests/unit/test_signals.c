/*
 * test_signals.c - the first-hit signals (FLIPAA_FLAGS_SIGNALS): an edge
 * between two objects of one colour is refined only with object edges on;
 * a busy texture under one light is refined less with the texture-aware
 * gradient while the shadow edge across it is still refined; neither
 * changes anything when off, and images stay independent of the tiling.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "testutil.h"

#define W 48
#define H 32

/* Whether any packet carried signal pointers, and whether a non-primary
 * one did (it must not). */
static int saw_signals, saw_signals_off_primary;

static void note_signals(const flipaa_trace_args *a)
{
	if (a->object || a->texture) {
		saw_signals = 1;
		if (a->kind != FLIPAA_RAYS_PRIMARY)
			saw_signals_off_primary = 1;
	}
}

/* Two objects of the same grey meet at x = 20.3; right of x = 40.3 the
 * ray hits nothing (the same grey background).  Colours alone see no
 * edge. */
static int same_colour(const flipaa_trace_args *a)
{
	int l;
	note_signals(a);
	for (l = 0; l < 4; l++) {
		if (!a->valid[l])
			continue;
		a->r[l] = a->g[l] = a->b[l] = 0.5f;
		a->f[l] = a->t[l] = 0.0f;
		if (a->object)
			a->object[l] = a->x[l] < 20.3 ? 1u : (a->x[l] < 40.3 ? 2u : 0u);
		if (a->texture)
			a->texture[l] = 0.5f;
	}
	return 0;
}

/* A busy pigment (a checker of 0.6 px cells, 0.2 and 1.0): colour =
 * pigment x light, reported texture intensity = pigment.
 *   busy_texture  one grey object lit by 0.8, in shadow (light 0.1) below
 *                 y = 16.4;
 *   lit_texture   a tinted one under a light that varies smoothly and
 *                 everywhere, two objects split at x = 23.7: the
 *                 texture-aware gradients spread over a range of values,
 *                 so some pixels fall in the frame threshold's own bucket
 *                 (decided by its gradient computed again). */
static int textured(const flipaa_trace_args *a, int lit)
{
	int l;
	note_signals(a);
	for (l = 0; l < 4; l++) {
		double p, light;
		if (!a->valid[l])
			continue;
		p = ((int)floor(a->x[l] / 0.6) + (int)floor(a->y[l] / 0.6)) % 2 ? 1.0 : 0.2;
		if (lit)
			light = 0.2 + 0.3 * (1.0 + sin(0.05 * a->x[l] * a->y[l] + 0.3 * a->x[l]));
		else
			light = a->y[l] < 16.4 ? 0.8 : 0.1;
		a->r[l] = (float)(p * light);
		a->g[l] = (float)(p * light * (lit ? 0.8 : 1.0));
		a->b[l] = (float)(p * light * (lit ? 0.6 : 1.0));
		a->f[l] = a->t[l] = 0.0f;
		if (a->object)
			a->object[l] = lit ? (a->x[l] < 23.7 ? 3u : 4u) : 7u;
		if (a->texture)
			a->texture[l] = (float)p;
	}
	return 0;
}

static int busy_texture(const flipaa_trace_args *a)
{
	return textured(a, 0);
}

static int lit_texture(const flipaa_trace_args *a)
{
	return textured(a, 1);
}

/* The threshold of the last frame-mode render. */
static double frame_threshold;

/* Render the whole image in tiles of tw x th, frame or fixed mode. */
static void render(const flipaa_config *cfg, flipaa_trace_fn fn, int tw, int th,
                   float *img, uint8_t *counts, flipaa_stats *stats)
{
	flipaa_frame *fr = NULL;
	int x, y;
	memset(stats, 0, sizeof *stats);
	CHECK_STATUS(flipaa_frame_create(cfg, W, H, NULL, &fr), FLIPAA_OK);
	if (!fr)
		return;
	if (cfg->threshold_mode == FLIPAA_THRESHOLD_FRAME) {
		for (y = 0; y < H; y += th)
			for (x = 0; x < W; x += tw) {
				flipaa_rect t = { x, y, x + tw < W ? x + tw : W, y + th < H ? y + th : H };
				CHECK_STATUS(flipaa_presample(fr, &t, fn, NULL, stats), FLIPAA_OK);
			}
		CHECK_STATUS(flipaa_frame_finish_presample(fr), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_threshold(fr, &frame_threshold), FLIPAA_OK);
	}
	for (y = 0; y < H; y += th)
		for (x = 0; x < W; x += tw) {
			flipaa_rect t = { x, y, x + tw < W ? x + tw : W, y + th < H ? y + th : H };
			CHECK_STATUS(flipaa_render_tile(fr, &t, fn, NULL, img + ((size_t)y * W + x) * 5, W * 5,
			                                counts + (size_t)y * W + x, W, stats), FLIPAA_OK);
		}
	flipaa_frame_destroy(fr);
}

static void config(flipaa_config *cfg, flipaa_threshold_mode mode, unsigned flags)
{
	CHECK_STATUS(flipaa_config_preset(cfg, FLIPAA_PRESET_FAST), FLIPAA_OK);
	cfg->threshold_mode = mode;
	cfg->threshold_fixed = 0.1;
	cfg->flags |= flags;
}

static void object_edges(flipaa_threshold_mode mode)
{
	static float img[W * H * 5], img2[W * H * 5];
	static uint8_t counts[W * H], counts2[W * H];
	flipaa_config cfg;
	flipaa_stats off, on, on2;
	int y, x;

	saw_signals = saw_signals_off_primary = 0;
	config(&cfg, mode, 0);
	render(&cfg, same_colour, 16, 16, img, counts, &off);
	CHECK(off.pixels_refined == 0);
	CHECK(!saw_signals);   /* off: the callback gets no signal pointers */

	config(&cfg, mode, FLIPAA_FLAG_OBJECT_EDGES);
	render(&cfg, same_colour, 16, 16, img, counts, &on);
	CHECK(saw_signals && !saw_signals_off_primary);
	CHECK(on.pixels_object_edge > 0);
	/* the pixels of the two columns the edges cross (20 and 40) and their
	 * 2x2 block mates are refined, the others are not */
	for (y = 0; y < H; y++)
		for (x = 0; x < W; x++) {
			int edge = (x >> 1) == 10 || (x >> 1) == 20;
			if (edge != (counts[y * W + x] > 3)) {
				fprintf(stderr, "object edges, mode %d: pixel (%d, %d) has %d samples\n",
				        (int)mode, x, y, counts[y * W + x]);
				CHECK(0);
				y = H;
				break;
			}
		}
	/* the pixels whose own samples straddle an edge: columns 20 and 40 */
	CHECK(on.pixels_object_edge == 2 * H);
	CHECK(on.pixels_refined == 4 * H);
	/* every sample is the same grey, so is every pixel */
	for (x = 0; x < W * H * 5; x += 5)
		if (img[x] != 0.5f) {
			CHECK(img[x] == 0.5f);
			break;
		}
	/* independent of the tiling */
	render(&cfg, same_colour, 5, 7, img2, counts2, &on2);
	CHECK(memcmp(img, img2, sizeof img) == 0);
	CHECK(memcmp(counts, counts2, sizeof counts) == 0);
	CHECK(on2.pixels_object_edge == on.pixels_object_edge);
}

static void texture_gradient(flipaa_threshold_mode mode)
{
	static float img[W * H * 5], img2[W * H * 5];
	static uint8_t counts[W * H], counts2[W * H];
	flipaa_config cfg;
	flipaa_stats off, on, on2;
	int x, lit_refined = 0, edge_refined = 0;

	config(&cfg, mode, 0);
	render(&cfg, busy_texture, 16, 16, img, counts, &off);
	config(&cfg, mode, FLIPAA_FLAG_TEXTURE_GRADIENT);
	render(&cfg, busy_texture, 16, 16, img, counts, &on);
	fprintf(stderr, "texture gradient, mode %d: refined %llu of %d pixels off, %llu on (quiet %llu)\n",
	        (int)mode, (unsigned long long)off.pixels_refined, W * H,
	        (unsigned long long)on.pixels_refined, (unsigned long long)on.pixels_texture_quiet);
	/* the busy texture alone refines (nearly) every pixel without the
	 * option, (nearly) none with it */
	CHECK(off.pixels_refined > (uint64_t)(W * H) / 2);
	CHECK(on.pixels_texture_quiet > 0);
	/* rows 4..11 are lit texture only; row 16 holds the shadow edge */
	for (x = 0; x < W; x++) {
		int y;
		for (y = 4; y < 12; y++)
			lit_refined += counts[y * W + x] > 3;
		edge_refined += counts[16 * W + x] > 3;
	}
	CHECK(lit_refined == 0);
	CHECK(edge_refined == W);
	render(&cfg, busy_texture, 5, 7, img2, counts2, &on2);
	CHECK(memcmp(img, img2, sizeof img) == 0);
	CHECK(memcmp(counts, counts2, sizeof counts) == 0);
}

/* Frame mode decides once from the presample reduction's gradient buckets
 * (only the threshold's bucket computed again), fixed mode per tile from
 * the gradients: with the signals both must be what the option means, so
 * a fixed render at the frame's threshold decides and draws alike. */
static void frame_as_fixed(unsigned flags)
{
	static float img[W * H * 5], img2[W * H * 5];
	static uint8_t counts[W * H], counts2[W * H];
	flipaa_config cfg;
	flipaa_stats fs, xs;
	config(&cfg, FLIPAA_THRESHOLD_FRAME, flags);
	render(&cfg, lit_texture, 16, 16, img, counts, &fs);
	config(&cfg, FLIPAA_THRESHOLD_FIXED, flags);
	cfg.threshold_fixed = frame_threshold;
	render(&cfg, lit_texture, 7, 5, img2, counts2, &xs);
	fprintf(stderr, "flags 0x%x at threshold %.6f: frame refined %llu (object %llu, quiet %llu), "
	        "fixed %llu (object %llu, quiet %llu)\n", flags, frame_threshold,
	        (unsigned long long)fs.pixels_refined, (unsigned long long)fs.pixels_object_edge,
	        (unsigned long long)fs.pixels_texture_quiet, (unsigned long long)xs.pixels_refined,
	        (unsigned long long)xs.pixels_object_edge, (unsigned long long)xs.pixels_texture_quiet);
	CHECK(fs.pixels_refined > 0 && fs.pixels_refined < (uint64_t)(W * H));
	CHECK(fs.pixels_refined == xs.pixels_refined);
	CHECK(fs.pixels_object_edge == xs.pixels_object_edge);
	CHECK(fs.pixels_texture_quiet == xs.pixels_texture_quiet);
	CHECK(memcmp(counts, counts2, sizeof counts) == 0);
	CHECK(memcmp(img, img2, sizeof img) == 0);
}

/* Files that cannot carry the signals refuse them. */
static void handoff_refused(void)
{
	flipaa_config cfg;
	flipaa_frame *fr = NULL;
	flipaa_rect all = { 0, 0, W, H };
	char msg[256];
	config(&cfg, FLIPAA_THRESHOLD_FRAME, FLIPAA_FLAG_TEXTURE_GRADIENT);
	CHECK_STATUS(flipaa_frame_create(&cfg, W, H, NULL, &fr), FLIPAA_OK);
	CHECK_STATUS(flipaa_frame_finish_presample_stats(fr, "t", "/nonexistent", msg, sizeof msg), FLIPAA_ERROR_OPTION);
	CHECK_STATUS(flipaa_samples_load(fr, "t", "/nonexistent", msg, sizeof msg), FLIPAA_ERROR_OPTION);
	CHECK_STATUS(flipaa_presample(fr, &all, busy_texture, NULL, NULL), FLIPAA_OK);
	CHECK_STATUS(flipaa_frame_finish_presample(fr), FLIPAA_OK);
	CHECK_STATUS(flipaa_stats_save(fr, "t", "/nonexistent/x", msg, sizeof msg), FLIPAA_ERROR_OPTION);
	CHECK_STATUS(flipaa_samples_save(fr, "t", "/nonexistent/x", msg, sizeof msg), FLIPAA_ERROR_OPTION);
	CHECK(strstr(msg, "first-hit signals") != NULL);
	/* signals cost frame store only when asked for */
	{
		flipaa_frame *plain = NULL;
		cfg.flags &= ~FLIPAA_FLAGS_SIGNALS;
		CHECK_STATUS(flipaa_frame_create(&cfg, W, H, NULL, &plain), FLIPAA_OK);
		CHECK(flipaa_frame_bytes(fr) - flipaa_frame_bytes(plain) ==
		      flipaa_unique_primary_samples(FLIPAA_PRIMARY_FLIPTRI, &all) * FLIPAA_SIGNAL_BYTES);
		flipaa_frame_destroy(plain);
	}
	flipaa_frame_destroy(fr);
}

int main(void)
{
	object_edges(FLIPAA_THRESHOLD_FRAME);
	object_edges(FLIPAA_THRESHOLD_FIXED);
	texture_gradient(FLIPAA_THRESHOLD_FRAME);
	texture_gradient(FLIPAA_THRESHOLD_FIXED);
	frame_as_fixed(FLIPAA_FLAG_TEXTURE_GRADIENT);
	frame_as_fixed(FLIPAA_FLAG_OBJECT_EDGES);
	frame_as_fixed(FLIPAA_FLAGS_SIGNALS);
	handoff_refused();
	TU_DONE();
}
