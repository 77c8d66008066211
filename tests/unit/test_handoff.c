/*
 * test_handoff.c - presample statistics files: a frame rendered in strips
 * or columns, each with the merged statistics of all pieces, is the frame
 * rendered whole, bit for bit; damaged, mismatched and incomplete files
 * are refused with a message.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "testutil.h"

#include <unistd.h>

#define W 90
#define H 70

static char dir[] = "/tmp/flipaa-handoff.XXXXXX";

static const char *tmp_path(const char *name)
{
	static char buf[8][256];
	static int next;
	char *p = buf[next++ & 7];
	snprintf(p, 256, "%s/%s", dir, name);
	return p;
}

/* Presample window `win` of a frame and write its statistics. */
static flipaa_status presample_window(const flipaa_config *cfg, const flipaa_rect *win, tu_scene *sc,
                                      const char *tag, const char *path, char *msg, size_t n)
{
	flipaa_frame *f;
	flipaa_status st = flipaa_frame_create(cfg, W, H, win, &f);
	if (st != FLIPAA_OK)
		return st;
	st = flipaa_presample(f, win, tu_trace, sc, NULL);
	if (st == FLIPAA_OK)
		st = flipaa_frame_finish_presample(f);
	if (st == FLIPAA_OK)
		st = flipaa_stats_save(f, tag, path, msg, n);
	flipaa_frame_destroy(f);
	return st;
}

/* Render window `win` (tiles of 16x8) with the threshold from `stats`
 * into img (full image), or with its own presample if stats is NULL. */
static flipaa_status render_window(const flipaa_config *cfg, const flipaa_rect *win, tu_scene *sc,
                                   const char *tag, const char *stats, float *img, double *threshold,
                                   char *msg, size_t n)
{
	flipaa_frame *f;
	flipaa_status st = flipaa_frame_create(cfg, W, H, win, &f);
	int x, y;
	if (st != FLIPAA_OK)
		return st;
	for (y = win->y0; y < win->y1 && st == FLIPAA_OK; y += 8)
		for (x = win->x0; x < win->x1 && st == FLIPAA_OK; x += 16) {
			flipaa_rect t = { x, y, x + 16 < win->x1 ? x + 16 : win->x1, y + 8 < win->y1 ? y + 8 : win->y1 };
			st = flipaa_presample(f, &t, tu_trace, sc, NULL);
		}
	if (st == FLIPAA_OK)
		st = stats ? flipaa_frame_finish_presample_stats(f, tag, stats, msg, n) : flipaa_frame_finish_presample(f);
	for (y = win->y0; y < win->y1 && st == FLIPAA_OK; y += 8)
		for (x = win->x0; x < win->x1 && st == FLIPAA_OK; x += 16) {
			flipaa_rect t = { x, y, x + 16 < win->x1 ? x + 16 : win->x1, y + 8 < win->y1 ? y + 8 : win->y1 };
			st = flipaa_render_tile(f, &t, tu_trace, sc, img + ((size_t)y * W + x) * 5, (size_t)W * 5, NULL, 0, NULL);
		}
	if (st == FLIPAA_OK)
		st = flipaa_frame_threshold(f, threshold);
	flipaa_frame_destroy(f);
	return st;
}

/* Cut the image into n pieces along y (rows) or x, at even positions;
 * edges[0..n]. */
static void cut(int n, int len, int *edges)
{
	int k;
	for (k = 0; k <= n; k++)
		edges[k] = k == n ? len : (len * k / n) & ~1;
}

static flipaa_rect piece(int rows, const int *edges, int k)
{
	flipaa_rect r = { 0, 0, W, H };
	if (rows) {
		r.y0 = edges[k];
		r.y1 = edges[k + 1];
	} else {
		r.x0 = edges[k];
		r.x1 = edges[k + 1];
	}
	return r;
}

static int split_matches(flipaa_preset preset, int rows, int n, int *own_differs)
{
	flipaa_config cfg;
	tu_scene sc = { 0, 6.0 };
	flipaa_rect whole = { 0, 0, W, H };
	float *ref = calloc((size_t)W * H * 5, sizeof(float));
	float *img = calloc((size_t)W * H * 5, sizeof(float));
	double tref, t, town;
	int edges[8], k, ok = 1;
	const char *paths[7];
	char msg[1024] = "";
	flipaa_config_preset(&cfg, preset);
	CHECK_STATUS(render_window(&cfg, &whole, &sc, "scene", NULL, ref, &tref, msg, sizeof msg), FLIPAA_OK);
	cut(n, rows ? H : W, edges);
	for (k = 0; k < n; k++) {
		flipaa_rect r = piece(rows, edges, k);
		char name[32];
		snprintf(name, sizeof name, "piece%d.stats", k);
		paths[k] = strdup(tmp_path(name));
		CHECK_STATUS(presample_window(&cfg, &r, &sc, "scene", paths[k], msg, sizeof msg), FLIPAA_OK);
	}
	CHECK_STATUS(flipaa_stats_merge(paths, n, tmp_path("all.stats"), msg, sizeof msg), FLIPAA_OK);
	for (k = 0; k < n; k++) {
		flipaa_rect r = piece(rows, edges, k);
		float *own = calloc((size_t)W * H * 5, sizeof(float));
		CHECK_STATUS(render_window(&cfg, &r, &sc, "scene", tmp_path("all.stats"), img, &t, msg, sizeof msg),
		             FLIPAA_OK);
		if (memcmp(&t, &tref, sizeof t) != 0) {
			fprintf(stderr, "preset %d, %d %s: piece %d threshold %.17g, whole frame %.17g (%s)\n", preset, n,
			        rows ? "strips" : "columns", k, t, tref, msg);
			ok = 0;
		}
		CHECK_STATUS(render_window(&cfg, &r, &sc, "scene", NULL, own, &town, msg, sizeof msg), FLIPAA_OK);
		if (town != tref)
			(*own_differs)++;
		free(own);
		free((void *)paths[k]);
	}
	if (memcmp(img, ref, (size_t)W * H * 5 * sizeof(float)) != 0) {
		fprintf(stderr, "preset %d, %d %s: stitched image differs from the whole frame\n", preset, n,
		        rows ? "strips" : "columns");
		ok = 0;
	}
	free(ref);
	free(img);
	return ok;
}

/* Read a file (up to size - 1 bytes) into buf as a string and find `what`
 * in it; a file without it is a failure of the test, reported for `who`. */
static char *read_and_find(const char *src, char *buf, size_t size, const char *what, const char *who)
{
	FILE *fp = fopen(src, "rb");
	size_t n = fread(buf, 1, size - 1, fp);
	char *p;
	fclose(fp);
	buf[n] = 0;
	p = strstr(buf, what);
	if (!p) {
		fprintf(stderr, "%s: '%s' not in %s\n", who, what, src);
		tu_failures++;
	}
	return p;
}

/* Replace the first occurrence of `from` in a file by `to`. */
static void edit_file(const char *src, const char *dst, const char *from, const char *to)
{
	char buf[8192], out[8192];
	char *p = read_and_find(src, buf, sizeof buf, from, "edit_file");
	FILE *fp;
	if (!p)
		return;
	snprintf(out, sizeof out, "%.*s%s%s", (int)(p - buf), buf, to, p + strlen(from));
	fp = fopen(dst, "wb");
	fwrite(out, 1, strlen(out), fp);
	fclose(fp);
}

/* Copy a file up to the first occurrence of `at`: a file cut short. */
static void truncate_file(const char *src, const char *dst, const char *at)
{
	char buf[8192];
	char *p = read_and_find(src, buf, sizeof buf, at, "truncate_file");
	FILE *fp;
	if (!p)
		return;
	fp = fopen(dst, "wb");
	fwrite(buf, 1, (size_t)(p - buf), fp);
	fclose(fp);
}

/* `expr` fails with `want` and a message holding `word`. */
#define CHECK_REFUSED(expr, want, word) do { \
	msg[0] = 0; \
	CHECK_STATUS(expr, want); \
	if (!strstr(msg, word)) { \
		fprintf(stderr, "%s:%d: message '%s' does not say '%s'\n", __FILE__, __LINE__, msg, word); \
		tu_failures++; \
	} \
} while (0)

static void refusals(void)
{
	flipaa_config cfg, other;
	tu_scene sc = { 0, 6.0 }, sc2 = { 0, 5.0 };
	flipaa_rect top = { 0, 0, W, 36 }, bottom = { 0, 36, W, H }, odd = { 0, 0, W, 35 };
	float *img = calloc((size_t)W * H * 5, sizeof(float));
	double t;
	char msg[1024];
	const char *both[2], *twice[2], *mixed[2];
	flipaa_frame *f;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
	CHECK_STATUS(presample_window(&cfg, &top, &sc, "scene", tmp_path("top.stats"), msg, sizeof msg), FLIPAA_OK);
	CHECK_STATUS(presample_window(&cfg, &bottom, &sc, "scene", tmp_path("bottom.stats"), msg, sizeof msg), FLIPAA_OK);
	both[0] = tmp_path("top.stats");
	both[1] = tmp_path("bottom.stats");
	CHECK_STATUS(flipaa_stats_merge(both, 2, tmp_path("both.stats"), msg, sizeof msg), FLIPAA_OK);

	/* a strip given twice */
	twice[0] = tmp_path("top.stats");
	twice[1] = tmp_path("top.stats");
	CHECK_REFUSED(flipaa_stats_merge(twice, 2, tmp_path("x.stats"), msg, sizeof msg), FLIPAA_ERROR_STATS, "overlaps");
	/* other settings: another preset, another gamma, another tag */
	other = cfg;
	other.gamma = 2.2;
	CHECK_STATUS(presample_window(&other, &bottom, &sc, "scene", tmp_path("gamma.stats"), msg, sizeof msg), FLIPAA_OK);
	mixed[0] = tmp_path("top.stats");
	mixed[1] = tmp_path("gamma.stats");
	CHECK_REFUSED(flipaa_stats_merge(mixed, 2, tmp_path("x.stats"), msg, sizeof msg), FLIPAA_ERROR_STATS, "gamma");
	CHECK_REFUSED(render_window(&other, &top, &sc, "scene", tmp_path("both.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "gamma");
	flipaa_config_preset(&other, FLIPAA_PRESET_HIGH);
	CHECK_REFUSED(render_window(&other, &top, &sc, "scene", tmp_path("both.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "threshold floor");
	CHECK_REFUSED(render_window(&cfg, &top, &sc, "frame 2", tmp_path("both.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "tag");
	/* another image size: the same windows exist in a 90x80 image too */
	CHECK_STATUS(flipaa_frame_create(&cfg, W, H + 10, &top, &f), FLIPAA_OK);
	CHECK_STATUS(flipaa_presample(f, &top, tu_trace, &sc, NULL), FLIPAA_OK);
	CHECK_REFUSED(flipaa_frame_finish_presample_stats(f, "scene", tmp_path("both.stats"), msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "image size");
	flipaa_frame_destroy(f);
	/* a strip missing: the threshold would be of part of the frame */
	CHECK_REFUSED(render_window(&cfg, &bottom, &sc, "scene", tmp_path("top.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "not all of this render's window");
	{
		flipaa_rect a = { 0, 0, 30, 36 }, b = { 60, 0, W, 36 };
		const char *gap[2];
		CHECK_STATUS(presample_window(&cfg, &a, &sc, "scene", tmp_path("a.stats"), msg, sizeof msg), FLIPAA_OK);
		CHECK_STATUS(presample_window(&cfg, &b, &sc, "scene", tmp_path("b.stats"), msg, sizeof msg), FLIPAA_OK);
		gap[0] = tmp_path("a.stats");
		gap[1] = tmp_path("b.stats");
		CHECK_STATUS(flipaa_stats_merge(gap, 2, tmp_path("gap.stats"), msg, sizeof msg), FLIPAA_OK);
		CHECK_REFUSED(render_window(&cfg, &a, &sc, "scene", tmp_path("gap.stats"), img, &t, msg, sizeof msg),
		              FLIPAA_ERROR_STATS, "holes");
	}
	/* a window cutting 2x2 blocks */
	CHECK_REFUSED(render_window(&cfg, &odd, &sc, "scene", tmp_path("both.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "2x2");
	/* another scene behind the same settings and tag */
	CHECK_REFUSED(render_window(&cfg, &top, &sc2, "scene", tmp_path("both.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "this render measured");
	/* damaged files: a changed digit, cut short, another version, junk */
	edit_file(tmp_path("both.stats"), tmp_path("digit.stats"), "window 0 36 90 70 ", "window 0 36 90 70 1");
	CHECK_REFUSED(render_window(&cfg, &top, &sc, "scene", tmp_path("digit.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "check sum");
	truncate_file(tmp_path("both.stats"), tmp_path("short.stats"), "window 0 36");
	CHECK_REFUSED(render_window(&cfg, &top, &sc, "scene", tmp_path("short.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "window 2 of 2 missing");
	edit_file(tmp_path("both.stats"), tmp_path("v2.stats"), "stats 1\n", "stats 2\n");
	CHECK_REFUSED(render_window(&cfg, &top, &sc, "scene", tmp_path("v2.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "version 2");
	edit_file(tmp_path("both.stats"), tmp_path("form.stats"), "image 90", "image 090");
	CHECK_REFUSED(render_window(&cfg, &top, &sc, "scene", tmp_path("form.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "form");
	edit_file(tmp_path("both.stats"), tmp_path("junk.stats"), "flipaa-presample-stats", "P6");
	CHECK_REFUSED(render_window(&cfg, &top, &sc, "scene", tmp_path("junk.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "not a presample statistics file");
	CHECK_REFUSED(render_window(&cfg, &top, &sc, "scene", tmp_path("none.stats"), img, &t, msg, sizeof msg),
	              FLIPAA_ERROR_IO, "cannot open");
	CHECK_REFUSED(presample_window(&cfg, &top, &sc, "scene", "/nonexistent-dir/x.stats", msg, sizeof msg),
	              FLIPAA_ERROR_IO, "cannot write");
	/* a tag with a newline cannot be written */
	CHECK_REFUSED(presample_window(&cfg, &top, &sc, "two\nlines", tmp_path("x.stats"), msg, sizeof msg),
	              FLIPAA_ERROR_STATS, "control");
	/* out of order */
	CHECK_STATUS(flipaa_frame_create(&cfg, W, H, &top, &f), FLIPAA_OK);
	CHECK_REFUSED(flipaa_stats_save(f, "scene", tmp_path("x.stats"), msg, sizeof msg), FLIPAA_ERROR_STATE, "after");
	flipaa_frame_destroy(f);
	free(img);
}

/* Counts primary rays. */
typedef struct counting {
	tu_scene sc;
	long primary;
} counting;

static int count_trace(const flipaa_trace_args *a)
{
	counting *c = (counting *)a->user;
	if (a->kind == FLIPAA_RAYS_PRIMARY)
		c->primary += a->active;
	return tu_trace(&(flipaa_trace_args){ a->valid, a->x, a->y, a->r, a->g, a->b, a->f, a->t, a->kind, a->active, &c->sc });
}

/* The samples of a presample-only run, loaded by the render of the same
 * strip: the image of the whole frame without tracing a primary ray. */
static void samples_files(void)
{
	flipaa_config cfg;
	tu_scene sc = { 0, 6.0 };
	flipaa_rect whole = { 0, 0, W, H }, top = { 0, 0, W, 36 }, bottom = { 0, 36, W, H }, other = { 0, 0, W, 34 };
	float *ref = calloc((size_t)W * H * 5, sizeof(float));
	float *img = calloc((size_t)W * H * 5, sizeof(float));
	const char *both[2];
	char msg[1024];
	double t;
	flipaa_frame *f;
	int k, x, y;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
	CHECK_STATUS(render_window(&cfg, &whole, &sc, "scene", NULL, ref, &t, msg, sizeof msg), FLIPAA_OK);
	for (k = 0; k < 2; k++) {
		const flipaa_rect *r = k ? &bottom : &top;
		CHECK_STATUS(flipaa_frame_create(&cfg, W, H, r, &f), FLIPAA_OK);
		CHECK_STATUS(flipaa_presample(f, r, tu_trace, &sc, NULL), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_OK);
		CHECK_STATUS(flipaa_stats_save(f, "scene", tmp_path(k ? "s1.stats" : "s0.stats"), msg, sizeof msg), FLIPAA_OK);
		CHECK_STATUS(flipaa_samples_save(f, "scene", tmp_path(k ? "s1.samples" : "s0.samples"), msg, sizeof msg),
		             FLIPAA_OK);
		flipaa_frame_destroy(f);
	}
	both[0] = tmp_path("s0.stats");
	both[1] = tmp_path("s1.stats");
	CHECK_STATUS(flipaa_stats_merge(both, 2, tmp_path("s.stats"), msg, sizeof msg), FLIPAA_OK);
	for (k = 0; k < 2; k++) {
		const flipaa_rect *r = k ? &bottom : &top;
		counting c = { { 0, 6.0 }, 0 };
		CHECK_STATUS(flipaa_frame_create(&cfg, W, H, r, &f), FLIPAA_OK);
		CHECK_STATUS(flipaa_samples_load(f, "scene", tmp_path(k ? "s1.samples" : "s0.samples"), msg, sizeof msg),
		             FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_finish_presample_stats(f, "scene", tmp_path("s.stats"), msg, sizeof msg), FLIPAA_OK);
		for (y = r->y0; y < r->y1; y += 8)
			for (x = 0; x < W; x += 16) {
				flipaa_rect tl = { x, y, x + 16 < W ? x + 16 : W, y + 8 < r->y1 ? y + 8 : r->y1 };
				CHECK_STATUS(flipaa_render_tile(f, &tl, count_trace, &c, img + ((size_t)y * W + x) * 5,
				                                (size_t)W * 5, NULL, 0, NULL), FLIPAA_OK);
			}
		CHECK(c.primary == 0);
		flipaa_frame_destroy(f);
	}
	CHECK(memcmp(img, ref, (size_t)W * H * 5 * sizeof(float)) == 0);
	/* another window, another tag, damage */
	CHECK_STATUS(flipaa_frame_create(&cfg, W, H, &other, &f), FLIPAA_OK);
	CHECK_REFUSED(flipaa_samples_load(f, "scene", tmp_path("s0.samples"), msg, sizeof msg), FLIPAA_ERROR_STATS,
	              "expects 'window 0 0 90 34'");
	flipaa_frame_destroy(f);
	CHECK_STATUS(flipaa_frame_create(&cfg, W, H, &top, &f), FLIPAA_OK);
	CHECK_REFUSED(flipaa_samples_load(f, "frame 2", tmp_path("s0.samples"), msg, sizeof msg), FLIPAA_ERROR_STATS,
	              "expects 'tag frame 2'");
	{
		FILE *fp = fopen(tmp_path("s0.samples"), "r+b");
		int byte;
		fseek(fp, 400, SEEK_SET);
		byte = fgetc(fp);
		fseek(fp, 400, SEEK_SET);
		fputc(byte ^ 1, fp);
		fclose(fp);
	}
	CHECK_REFUSED(flipaa_samples_load(f, "scene", tmp_path("s0.samples"), msg, sizeof msg), FLIPAA_ERROR_STATS,
	              "check sum");
	truncate_file(tmp_path("s.stats"), tmp_path("s1.samples"), "window");
	CHECK_REFUSED(flipaa_samples_load(f, "scene", tmp_path("s1.samples"), msg, sizeof msg), FLIPAA_ERROR_STATS,
	              "not a presample samples file");
	CHECK_REFUSED(flipaa_samples_load(f, "scene", tmp_path("none.samples"), msg, sizeof msg), FLIPAA_ERROR_IO,
	              "cannot open");
	flipaa_frame_destroy(f);
	free(ref);
	free(img);
}

/* A flat frame with one primary sample that is not finite: H sample
 * (3, 3.5), shared by pixels (3, 3) and (3, 4). */
static int one_nan(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		int bad = a->kind == FLIPAA_RAYS_PRIMARY && a->x[l] == 3.0 && a->y[l] == 3.5;
		a->r[l] = bad ? NAN : 0.25f;
		a->g[l] = a->b[l] = 0.5f;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

/* A loaded samples file with a non-finite sample renders like the frame
 * that traced it: the load tells the store that a sample is not finite
 * (fa_store_all_finite), so the readers test them again. */
static void samples_nonfinite(void)
{
	enum { SW = 16, SH = 12 };
	flipaa_config cfg;
	flipaa_rect whole = { 0, 0, SW, SH };
	float ref[SW * SH * 5], img[SW * SH * 5];
	char msg[1024];
	flipaa_frame *f;
	int k, p;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
	for (k = 0; k < 2; k++) {
		float *out = k ? img : ref;
		CHECK_STATUS(flipaa_frame_create(&cfg, SW, SH, NULL, &f), FLIPAA_OK);
		if (k)
			CHECK_STATUS(flipaa_samples_load(f, "nan", tmp_path("nan.samples"), msg, sizeof msg), FLIPAA_OK);
		else
			CHECK_STATUS(flipaa_presample(f, &whole, one_nan, NULL, NULL), FLIPAA_OK);
		CHECK_STATUS(flipaa_frame_finish_presample(f), FLIPAA_OK);
		if (!k)
			CHECK_STATUS(flipaa_samples_save(f, "nan", tmp_path("nan.samples"), msg, sizeof msg), FLIPAA_OK);
		CHECK_STATUS(flipaa_render_tile(f, &whole, one_nan, NULL, out, (size_t)SW * 5, NULL, 0, NULL), FLIPAA_OK);
		flipaa_frame_destroy(f);
	}
	for (p = 0; p < SW * SH * 5; p++)
		CHECK(isfinite(img[p]));
	CHECK(memcmp(img, ref, sizeof img) == 0);
}

int main(void)
{
	static const flipaa_preset presets[] = { FLIPAA_PRESET_FAST, FLIPAA_PRESET_HIGH, FLIPAA_PRESET_PAPER_TRI,
	                                         FLIPAA_PRESET_PAPER_QUAD, FLIPAA_PRESET_TREE,
	                                         FLIPAA_PRESET_CORNERS, FLIPAA_PRESET_CORNERS_TREE,
	                                         FLIPAA_PRESET_HYBRID };
	static const int splits[] = { 2, 3, 7 };
	int p, s, rows, own_differs = 0, cases = 0;
	if (!mkdtemp(dir)) {
		perror("mkdtemp");
		return 99;
	}
	for (p = 0; p < (int)(sizeof presets / sizeof presets[0]); p++)
		for (rows = 0; rows < 2; rows++)
			for (s = 0; s < 3; s++) {
				CHECK(split_matches(presets[p], rows, splits[s], &own_differs));
				cases++;
			}
	/* the test means something only if pieces alone would differ */
	if (own_differs == 0) {
		fprintf(stderr, "no piece's own threshold differs from the whole frame's: the scene proves nothing\n");
		tu_failures++;
	}
	printf("%d splits pixel-identical to the whole frame; %d pieces alone would have another threshold\n",
	       cases, own_differs);
	refusals();
	samples_files();
	samples_nonfinite();
	{
		char cmd[300];
		snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
		if (system(cmd) != 0)
			fprintf(stderr, "could not remove %s\n", dir);
	}
	TU_DONE();
}
