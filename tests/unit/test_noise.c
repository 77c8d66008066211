/*
 * test_noise.c - the noise test (FLIPAA_FLAG_NOISE) and the edge-directed
 * reconstruction (FLIPAA_FLAG_EDGE): noise refines less, an edge as much
 * as without the rule, and an edge's pixels come closer to their exact
 * coverage than the box filter gets them.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "testutil.h"

#define W 48
#define H 32

/* The edge: white where y < EDGE_A * x + EDGE_B, black elsewhere. */
#define EDGE_A 0.37
#define EDGE_B 9.3

/* shape 0: grey noise around 0.5, a hash of the exact position (every
 * sample its own value, as a jittered area light gives); shape 1: the
 * straight edge; 2: the edge with HDR white; 3: an edge on pixel borders. */
static float grey(const void *user, double x, double y)
{
	int shape = *(const int *)user;
	if (shape == 0)
		return 0.5f + 0.3f * ((float)(tu_hash(x, y) & 0xffff) / 65535.0f - 0.5f);
	if (shape == 2)  /* the edge in HDR: white varies from 2 to 6 */
		return y < EDGE_A * x + EDGE_B ? 2.0f + 4.0f * (float)(tu_hash(x, y) & 0xff) / 255.0f : 0.0f;
	if (shape == 3)  /* a horizontal edge on the pixel border y = 9.5 */
		return y < 9.5 ? 1.0f : 0.2f;
	return y < EDGE_A * x + EDGE_B ? 1.0f : 0.0f;
}

static int scene(const flipaa_trace_args *a)
{
	return tu_trace_grey(a, grey);
}

/* fast with a fixed threshold of 0.1 on linear colour: the noise's pair
 * differences (up to 3 x 0.3) exceed it about everywhere */
static void config(flipaa_config *cfg, flipaa_preset preset, unsigned extra)
{
	flipaa_config_preset(cfg, preset);
	cfg->gamma = 1.0;
	cfg->threshold_mode = FLIPAA_THRESHOLD_FIXED;
	cfg->threshold_fixed = 0.1;
	cfg->jitter = 1.0;
	cfg->flags |= extra;
}

static void render(const flipaa_config *cfg, int shape, float *img, uint8_t *counts, flipaa_stats *st)
{
	memset(st, 0, sizeof *st);
	CHECK_STATUS(tu_render(cfg, W, H, NULL, 16, 16, scene, &shape, img, counts, st, NULL), FLIPAA_OK);
}

/* ---- FLIPAA_FLAG_NOISE --------------------------------------------------- */
static void noise_rule(void)
{
	static const flipaa_preset presets[] = { FLIPAA_PRESET_FAST, FLIPAA_PRESET_HIGH, FLIPAA_PRESET_TREE };
	static float off[W * H * 5], on[W * H * 5];
	static uint8_t coff[W * H], con[W * H];
	int p;
	for (p = 0; p < 3; p++) {
		flipaa_config cfg;
		flipaa_stats s_off, s_on;
		/* noise: no 2x2 block spreads (only the pixels that exceed refine)
		 * and hardly a pixel escalates */
		config(&cfg, presets[p], 0);
		render(&cfg, 0, off, coff, &s_off);
		config(&cfg, presets[p], FLIPAA_FLAG_NOISE);
		render(&cfg, 0, on, con, &s_on);
		if (!(s_on.pixels_refined < s_off.pixels_refined &&
		      4 * s_on.pixels_escalated < s_off.pixels_escalated &&
		      2 * (s_on.refine_rays + s_on.escalate_rays) < s_off.refine_rays + s_off.escalate_rays)) {
			fprintf(stderr, "preset %d, noise: refined %llu -> %llu, escalated %llu -> %llu, "
			        "extra rays %llu -> %llu\n", (int)presets[p],
			        (unsigned long long)s_off.pixels_refined, (unsigned long long)s_on.pixels_refined,
			        (unsigned long long)s_off.pixels_escalated, (unsigned long long)s_on.pixels_escalated,
			        (unsigned long long)(s_off.refine_rays + s_off.escalate_rays),
			        (unsigned long long)(s_on.refine_rays + s_on.escalate_rays));
			tu_failures++;
		}
		/* the edge: refined and escalated exactly as without the rule */
		config(&cfg, presets[p], 0);
		render(&cfg, 1, off, coff, &s_off);
		config(&cfg, presets[p], FLIPAA_FLAG_NOISE);
		render(&cfg, 1, on, con, &s_on);
		CHECK(s_off.pixels_escalated > 0);
		if (memcmp(&s_on, &s_off, sizeof s_on) || memcmp(on, off, sizeof on) ||
		    memcmp(con, coff, sizeof con)) {
			fprintf(stderr, "preset %d, edge: the noise rule changed it (refined %llu -> %llu, "
			        "escalated %llu -> %llu)\n", (int)presets[p],
			        (unsigned long long)s_off.pixels_refined, (unsigned long long)s_on.pixels_refined,
			        (unsigned long long)s_off.pixels_escalated, (unsigned long long)s_on.pixels_escalated);
			tu_failures++;
		}
	}
}

/* ---- FLIPAA_FLAG_EDGE ---------------------------------------------------- */
/* The exact share of pixel (i, j) on the edge's white side, by a 64 x 64
 * midpoint rule (error below 1/64 of the edge's length in the pixel). */
static double coverage(int i, int j)
{
	int a, b, n = 0;
	for (b = 0; b < 64; b++)
		for (a = 0; a < 64; a++) {
			double x = i - 0.5 + (a + 0.5) / 64.0, y = j - 0.5 + (b + 0.5) / 64.0;
			n += y < EDGE_A * x + EDGE_B;
		}
	return n / 4096.0;
}

/* fast and high ship with the reconstruction on */
static int cfg_has_edge(flipaa_preset preset)
{
	flipaa_config cfg;
	flipaa_config_preset(&cfg, preset);
	return (cfg.flags & FLIPAA_FLAG_EDGE) != 0;
}

static void edge_reconstruction(flipaa_preset preset)
{
	static float box[W * H * 5], edge[W * H * 5];
	static uint8_t cbox[W * H], cedge[W * H];
	flipaa_config cfg;
	flipaa_stats s_box, s_edge;
	double err_box = 0, err_edge = 0;
	int i, j, changed = 0;
	CHECK(cfg_has_edge(preset));
	config(&cfg, preset, 0);
	cfg.flags &= ~FLIPAA_FLAG_EDGE;
	render(&cfg, 1, box, cbox, &s_box);
	config(&cfg, preset, FLIPAA_FLAG_EDGE);
	render(&cfg, 1, edge, cedge, &s_edge);
	/* a reconstruction: the same rays and sample counts */
	CHECK(memcmp(&s_box, &s_edge, sizeof s_box) == 0 && memcmp(cbox, cedge, sizeof cbox) == 0);
	for (j = 0; j < H; j++)
		for (i = 0; i < W; i++) {
			size_t k = ((size_t)j * W + i) * 5;
			double c = coverage(i, j);
			CHECK(edge[k] >= 0.0f && edge[k] <= 1.0f && edge[k] == edge[k + 1]);
			if (box[k] == edge[k])
				continue;
			err_box += fabs(box[k] - c);
			err_edge += fabs(edge[k] - c);
			changed++;
		}
	/* the escalated pixels along the edge are resolved from it, and come
	 * out closer to their coverage than the box filter gets them (summed
	 * error 0.64 x the box's with fast and with high when this test was written) */
	CHECK(changed > 0);
	if (!(err_edge < 0.8 * err_box)) {
		fprintf(stderr, "preset %d, edge: summed error %.4f with FLIPAA_FLAG_EDGE, %.4f with the box, "
		        "%d pixels changed\n", (int)preset, err_edge, err_box, changed);
		tu_failures++;
	}
	/* the box filter stays, bit for bit, where the samples do not fit one
	 * edge (noise), where the encoding cannot see the sides' colours (HDR:
	 * a side's mean would be no colour of it) and where the edge lies on
	 * the pixel border (one side seen only by border samples) */
	for (i = 0; i < 3; i++) {
		static const int shapes[3] = { 0, 2, 3 };
		config(&cfg, preset, 0);
		cfg.flags &= ~FLIPAA_FLAG_EDGE;
		render(&cfg, shapes[i], box, cbox, &s_box);
		if (shapes[i] == 3)
			CHECK(s_box.pixels_escalated > 0);
		config(&cfg, preset, FLIPAA_FLAG_EDGE);
		render(&cfg, shapes[i], edge, cedge, &s_edge);
		if (memcmp(box, edge, sizeof box)) {
			fprintf(stderr, "preset %d, shape %d: FLIPAA_FLAG_EDGE changed the image\n", (int)preset, shapes[i]);
			tu_failures++;
		}
	}
}

int main(void)
{
	noise_rule();
	edge_reconstruction(FLIPAA_PRESET_FAST);
	edge_reconstruction(FLIPAA_PRESET_HIGH);
	TU_DONE();
}
