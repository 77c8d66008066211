/*
 * flipaa-bench.c - per-stage throughput of the kernel (make bench).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 *   flipaa-bench [--runs N] [--sizes 1024,4096] [--preset NAME] [--tile N]
 *   flipaa-bench --count flat|checker [--sizes 512] [--preset NAME] [--tile N]
 *
 * For each image size and ISA (scalar, SSE2, SSE4.1) a FRAME-mode frame is
 * rendered in tiles with a trivial trace callback, timing the three stages
 * separately.  Two callbacks: one flat colour (nothing refines: the fixed
 * cost of every pixel) and a 16-pixel checker (pixels along its edges refine
 * and escalate, so the per-sample cost of refinement shows):
 *
 *   schedule         flipaa_presample over every tile (packets + encoding)
 *   gradient         flipaa_frame_finish_presample (encoding, gradients,
 *                    threshold, the window's decisions)
 *   decide+resolve   flipaa_render_tile over every tile (gathering,
 *                    refinement packets, box resolve)
 *
 * Each figure is the median of N runs, in Mpixel/s of thread CPU time (the
 * machine may be shared; CPU time is steadier than wall time).  The kernels alone
 * (fa_gradients_* and fa_resolve_* on one row of 1024 pixels) are timed
 * too, to separate the SIMD code from the scalar work around it.  The last
 * lines, "overhead_ns_per_pixel[_checker]=...", are the whole kernel time per
 * pixel of the widest ISA at the first size, read by overhead.sh.  The callback's
 * own (tiny) cost is included, so it is an upper bound.  Nothing here
 * asserts a time.
 *
 * --count renders one frame with that callback (the first size, default
 * 512x512; 64-pixel tiles; the default ISA) and nothing else, for counting
 * its instructions under valgrind (stages-ir.sh): counts do not move
 * between runs as the times on a shared machine do.
 */
#include "flipaa_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cmp_double);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* the trivial tracer: one flat colour (nothing refines) */
static int trace_flat(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		a->r[l] = 0.5f;
		a->g[l] = 0.25f;
		a->b[l] = 0.75f;
		a->f[l] = 0.0f;
		a->t[l] = 0.0f;
	}
	return 0;
}

/* a cheap tracer with edges: a 16-pixel checker of two colours */
static int trace_checker(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		int c = (((int)(a->x[l] + 1024.5) >> 4) ^ ((int)(a->y[l] + 1024.5) >> 4)) & 1;
		float v = c ? 0.9f : 0.1f;
		a->r[l] = v;
		a->g[l] = v;
		a->b[l] = 1.0f - v;
		a->f[l] = 0.0f;
		a->t[l] = 0.0f;
	}
	return 0;
}

typedef struct stage_times {
	double sched, grad, res;
	flipaa_stats stats;
} stage_times;

static int run_frame(const flipaa_config *cfg, int w, int h, int tile, float *buf, stage_times *t,
                     flipaa_trace_fn trace)
{
	flipaa_frame *f;
	flipaa_status st;
	int x, y;
	double t0;
	memset(t, 0, sizeof *t);
	st = flipaa_frame_create(cfg, w, h, NULL, &f);
	if (st != FLIPAA_OK) {
		fprintf(stderr, "flipaa_frame_create: %s\n", flipaa_status_string(st));
		return -1;
	}
	t0 = now_s();
	for (y = 0; y < h; y += tile)
		for (x = 0; x < w; x += tile) {
			flipaa_rect r = { x, y, x + tile < w ? x + tile : w, y + tile < h ? y + tile : h };
			if (flipaa_presample(f, &r, trace, NULL, &t->stats) != FLIPAA_OK)
				goto fail;
		}
	t->sched = now_s() - t0;
	t0 = now_s();
	if (flipaa_frame_finish_presample(f) != FLIPAA_OK)
		goto fail;
	t->grad = now_s() - t0;
	t0 = now_s();
	for (y = 0; y < h; y += tile)
		for (x = 0; x < w; x += tile) {
			flipaa_rect r = { x, y, x + tile < w ? x + tile : w, y + tile < h ? y + tile : h };
			if (flipaa_render_tile(f, &r, trace, NULL, buf, (size_t)tile * 5, NULL, 0, &t->stats) != FLIPAA_OK)
				goto fail;
		}
	t->res = now_s() - t0;
	flipaa_frame_destroy(f);
	return 0;
fail:
	fprintf(stderr, "tile call failed\n");
	flipaa_frame_destroy(f);
	return -1;
}

/* ---- the kernels alone ---------------------------------------------------- */
typedef struct kernel_set {
	const char *name;
	flipaa_isa isa;
	void (*grad)(const fa_grad_job *);
	void (*res)(const fa_resolve_job *);
} kernel_set;

static const kernel_set kernel_sets[] = {
	{ "scalar", FLIPAA_ISA_SCALAR, fa_gradients_scalar, fa_resolve_scalar },
#ifdef FLIPAA_HAVE_X86
	{ "sse2", FLIPAA_ISA_SSE2, fa_gradients_sse2, fa_resolve_sse2 },
	{ "sse41", FLIPAA_ISA_SSE41, fa_gradients_sse41, fa_resolve_sse41 },
#endif
};
#define NSETS ((int)(sizeof kernel_sets / sizeof kernel_sets[0]))

static volatile uint32_t sink;

/* Mpixel/s of the gradient and resolve kernels on rows of n pixels */
static void kernel_only(const kernel_set *ks, int k, int runs, double *grad_mps, double *res_mps)
{
	enum { N = 1024, REPS = 2000 };
	uint16_t *e = (uint16_t *)malloc(16 * N * sizeof *e);
	uint32_t *gmax = (uint32_t *)malloc(N * sizeof *gmax), *gsum = (uint32_t *)malloc(N * sizeof *gsum);
	float *c = (float *)malloc(4 * FA_CH * N * sizeof *c), *rsum = (float *)malloc((FA_CH + 1) * N * sizeof *rsum);
	float *out = (float *)malloc(5 * N * sizeof *out), *pw = (float *)malloc(N * sizeof *pw);
	size_t *idx = (size_t *)malloc(4 * N * sizeof *idx);
	double tg[32], tr[32];
	int i, r, rep;
	fa_grad_job gj;
	fa_resolve_job rj;
	uint32_t seed = 12345;
	if (!e || !gmax || !gsum || !c || !rsum || !out || !pw || !idx) {
		fprintf(stderr, "out of memory\n");
		exit(99);
	}
	for (i = 0; i < 16 * N; i++) {
		seed = seed * 1664525u + 1013904223u;
		e[i] = (uint16_t)(seed >> 16);
	}
	for (i = 0; i < 4 * FA_CH * N; i++)
		c[i] = (float)(i % 97) / 97.0f;
	for (i = 0; i < FA_CH * N; i++)
		rsum[i] = (i % 5 == 0) ? 1.5f : 0.0f;
	/* slot s of pixel p is the store record s * N + p (3 floats, as in
	 * a frame store without transmits; c has room past the last) */
	for (i = 0; i < 4 * N; i++)
		idx[i] = (size_t)i;
	for (i = 0; i < N; i++) {
		rsum[FA_CH * N + i] = (float)(k + (i % 3 == 0 ? 4 : 0));
		pw[i] = i % 3 == 0 ? 0.5f : 1.0f;
	}
	gj.n = N; gj.k = k; gj.stride = N; gj.nch = 4; gj.e = e; gj.gmax = gmax; gj.gsum = gsum;
	rj.n = N; rj.k = k; rj.rec = 3; rj.c = c; rj.idx = idx; rj.rsum = rsum; rj.count = rsum + FA_CH * N; rj.pw = pw;
	rj.out = out;
	if (runs > 32)
		runs = 32;
	for (r = 0; r < runs; r++) {
		double t0 = now_s();
		for (rep = 0; rep < REPS; rep++) {
			ks->grad(&gj);
			sink += gmax[rep % N];
		}
		tg[r] = now_s() - t0;
		t0 = now_s();
		for (rep = 0; rep < REPS; rep++) {
			ks->res(&rj);
			sink += (uint32_t)out[rep % N];
		}
		tr[r] = now_s() - t0;
	}
	*grad_mps = (double)N * REPS / median(tg, runs) / 1e6;
	*res_mps = (double)N * REPS / median(tr, runs) / 1e6;
	free(e); free(gmax); free(gsum); free(c); free(rsum); free(out); free(pw); free(idx);
}

static int cpu_ok(flipaa_isa isa)
{
	flipaa_config cfg;
	flipaa_frame *f;
	flipaa_config_preset(&cfg, FLIPAA_PRESET_FAST);
	cfg.isa = isa;
	cfg.threshold_mode = FLIPAA_THRESHOLD_FIXED;
	if (flipaa_frame_create(&cfg, 1, 1, NULL, &f) != FLIPAA_OK)
		return 0;
	flipaa_frame_destroy(f);
	return 1;
}

int main(int argc, char **argv)
{
	int sc, runs = 5, tile_arg = 0, tile, nsizes = 0, sizes[8], a, si, ki;
	const char *sizes_arg = NULL, *preset_name = "fast", *count = NULL;
	flipaa_preset preset;
	flipaa_config cfg;
	float *buf;
	double overhead_one = -1.0, overhead_ns[2] = { -1.0, -1.0 }, base_gr[8] = { 0 };
	for (a = 1; a < argc; a++) {
		if (!strcmp(argv[a], "--runs") && a + 1 < argc) runs = atoi(argv[++a]);
		else if (!strcmp(argv[a], "--sizes") && a + 1 < argc) sizes_arg = argv[++a];
		else if (!strcmp(argv[a], "--preset") && a + 1 < argc) preset_name = argv[++a];
		else if (!strcmp(argv[a], "--tile") && a + 1 < argc) tile_arg = atoi(argv[++a]);
		else if (!strcmp(argv[a], "--count") && a + 1 < argc) count = argv[++a];
		else {
			fprintf(stderr, "usage: %s [--runs N] [--sizes 1024,4096] [--preset NAME] [--tile N]\n"
			                "       %s --count flat|checker [--sizes 512] [--preset NAME] [--tile N]\n",
			        argv[0], argv[0]);
			return 2;
		}
	}
	if (count && strcmp(count, "flat") && strcmp(count, "checker")) {
		fprintf(stderr, "flipaa-bench: --count takes flat or checker, not '%s'\n", count);
		return 2;
	}
	if (!sizes_arg)
		sizes_arg = count ? "512" : "1024,4096";
	if (runs < 1) runs = 1;
	if (runs > 64) runs = 64;
	if (tile_arg < 0) tile_arg = 0;
	{
		const char *p = sizes_arg;
		while (*p && nsizes < 8) {
			int v = atoi(p);
			if (v > 0 && v <= FLIPAA_MAX_DIM) sizes[nsizes++] = v;
			p = strchr(p, ',');
			if (!p) break;
			p++;
		}
	}
	if (flipaa_preset_from_name(preset_name, &preset) != FLIPAA_OK) {
		fprintf(stderr, "unknown preset %s\n", preset_name);
		return 2;
	}
	buf = (float *)malloc((size_t)FLIPAA_MAX_DIM * 64 * 5 * sizeof *buf);
	if (!buf)
		return 99;
	if (count) {
		stage_times t;
		int w = nsizes > 0 ? sizes[0] : 512;
		tile = tile_arg ? tile_arg : 64;
		if (tile > w)
			tile = w;
		if ((size_t)tile * tile > (size_t)FLIPAA_MAX_DIM * 64) /* the output buffer's size */
			tile = 64;
		flipaa_config_preset(&cfg, preset);
		cfg.threshold_mode = FLIPAA_THRESHOLD_FRAME;
		if (run_frame(&cfg, w, w, tile, buf, &t, strcmp(count, "flat") ? trace_checker : trace_flat) != 0)
			return 99;
		printf("flipaa-bench --count %s: preset %s, %dx%d, tiles %d, refined %llu, escalated %llu\n", count,
		       preset_name, w, w, tile, (unsigned long long)t.stats.pixels_refined,
		       (unsigned long long)t.stats.pixels_escalated);
		free(buf);
		return 0;
	}

	printf("flipaa %s bench: preset %s, FRAME mode, median of %d runs\n",
	       FLIPAA_VERSION_STRING, preset_name, runs);
	printf("tiles: %s\n", tile_arg ? "as given by --tile" : "64x64 up to 1024x1024, else size/4 (16 tiles)");
	printf("Mpixel/s per stage (higher is better); ns/px = all three stages per pixel\n");
	for (sc = 0; sc < 2; sc++) {
	printf("\n%s\n", sc == 0 ? "Flat colour callback (no pixel refines: the fixed cost of every pixel)"
	                          : "16-px checker callback (pixels along its edges refine and escalate)");
	printf("%-10s %-5s %-7s %10s %10s %15s %9s %9s %8s\n", "size", "tile", "isa", "schedule", "gradient", "decide+resolve",
	       "ns/px", "refined%", "gr+res x");
	for (si = 0; si < nsizes; si++) {
		int w = sizes[si], h = sizes[si];
		double px = (double)w * h;
		/* 64x64 (POV-Ray-like) up to 1024x1024; bigger frames in 4x4 tiles,
		 * because the schedule stage's cost grows with tiles x frame size
		 * (see the tile table) and would take minutes per run */
		tile = tile_arg ? tile_arg : (w <= 1024 ? 64 : w / 4);
		if (tile > 64 && (size_t)tile * tile > (size_t)FLIPAA_MAX_DIM * 64) tile = 64;
		for (ki = 0; ki < NSETS; ki++) {
			double ts[64], tg[64], tr[64], tot[64], ms, mg, mr, mt, refined = 0.0;
			int r;
			if (!cpu_ok(kernel_sets[ki].isa)) {
				printf("%-10s %-5s %-7s (not available on this CPU)\n", "", "", kernel_sets[ki].name);
				continue;
			}
			flipaa_config_preset(&cfg, preset);
			cfg.threshold_mode = FLIPAA_THRESHOLD_FRAME;
			cfg.isa = kernel_sets[ki].isa;
			for (r = 0; r < runs; r++) {
				stage_times t;
				if (run_frame(&cfg, w, h, tile, buf, &t, sc ? trace_checker : trace_flat) != 0)
					return 99;
				ts[r] = t.sched; tg[r] = t.grad; tr[r] = t.res; tot[r] = t.sched + t.grad + t.res;
				refined = 100.0 * (double)t.stats.pixels_refined / px;
			}
			ms = median(ts, runs); mg = median(tg, runs); mr = median(tr, runs); mt = median(tot, runs);
			if (ki == 0)
				base_gr[si] = mg + mr;
			{
				char sz[32], ts_[16];
				snprintf(sz, sizeof sz, "%dx%d", w, h);
				snprintf(ts_, sizeof ts_, "%d", tile);
				printf("%-10s %-5s %-7s %10.1f %10.1f %15.1f %9.2f %9.2f %8.2f\n", ki == 0 ? sz : "", ki == 0 ? ts_ : "",
				       kernel_sets[ki].name,
				       px / ms / 1e6, px / mg / 1e6, px / mr / 1e6, 1e9 * mt / px, refined, base_gr[si] / (mg + mr));
			}
			fflush(stdout);
			/* the default ISA (widest) at the first size is the overhead figure */
			if (si == 0)
				overhead_ns[sc] = 1e9 * mt / px;
		}
	}
	}
	printf("\n'gr+res x' = speed-up of gradient + decide/resolve time over scalar.\n");

	/* how the schedule stage scales with the number of tiles */
	if (nsizes > 0) {
		static const int tiles[] = { 32, 64, 128, 256, 1024 };
		int w = sizes[0], q;
		printf("\nSchedule (presample) vs tile size at %dx%d, default ISA (Mpixel/s, median of %d runs):\n", w, w, runs);
		printf("%-6s %8s %10s\n", "tile", "tiles", "schedule");
		flipaa_config_preset(&cfg, preset);
		cfg.threshold_mode = FLIPAA_THRESHOLD_FRAME;
		for (q = 0; q < (int)(sizeof tiles / sizeof tiles[0]); q++) {
			double ts[64];
			int r, t = tiles[q] < w ? tiles[q] : w;
			if ((size_t)t * t > (size_t)FLIPAA_MAX_DIM * 64)
				continue;
			for (r = 0; r < runs; r++) {
				stage_times st;
				if (run_frame(&cfg, w, w, t, buf, &st, trace_flat) != 0)
					return 99;
				ts[r] = st.sched;
			}
			printf("%-6d %8d %10.1f\n", t, ((w + t - 1) / t) * ((w + t - 1) / t), (double)w * w / median(ts, runs) / 1e6);
			if (t == w)
				break;
		}
	}

	printf("\nKernels alone, rows of 1024 pixels (Mpixel/s, median of %d runs):\n", runs);
	printf("%-7s %14s %14s %14s %14s\n", "isa", "grad FLIPTRI", "grad FLIPQUAD", "resolve k=3", "resolve k=4");
	{
		double g3[NSETS], g4[NSETS], r3[NSETS], r4[NSETS];
		for (ki = 0; ki < NSETS; ki++) {
			if (!cpu_ok(kernel_sets[ki].isa))
				continue;
			kernel_only(&kernel_sets[ki], 3, runs, &g3[ki], &r3[ki]);
			kernel_only(&kernel_sets[ki], 4, runs, &g4[ki], &r4[ki]);
			printf("%-7s %9.0f x%-4.1f %9.0f x%-4.1f %9.0f x%-4.1f %9.0f x%-4.1f\n", kernel_sets[ki].name,
			       g3[ki], g3[ki] / g3[0], g4[ki], g4[ki] / g4[0], r3[ki], r3[ki] / r3[0], r4[ki], r4[ki] / r4[0]);
		}
	}
	/* the same frame as one tile: the kernel's cost without the schedule
	 * stage's per-tile scan of the whole frame store */
	if (nsizes > 0) {
		double tt[64];
		int r, w = sizes[0];
		flipaa_config_preset(&cfg, preset);
		cfg.threshold_mode = FLIPAA_THRESHOLD_FRAME;
		for (r = 0; r < runs; r++) {
			stage_times st;
			if ((size_t)w * w > (size_t)FLIPAA_MAX_DIM * 64 || run_frame(&cfg, w, w, w, buf, &st, trace_flat) != 0)
				break;
			tt[r] = st.sched + st.grad + st.res;
		}
		if (r == runs) {
			overhead_one = 1e9 * median(tt, runs) / ((double)w * w);
			printf("\nWhole %dx%d frame as one tile, default ISA, flat callback: %.2f ns/px\n", w, w, overhead_one);
		}
	}
	printf("\noverhead_ns_per_pixel=%.3f\n", overhead_ns[0]);
	if (overhead_one > 0)
		printf("overhead_ns_per_pixel_one_tile=%.3f\n", overhead_one);
	printf("overhead_ns_per_pixel_checker=%.3f\n", overhead_ns[1]);
	free(buf);
	return 0;
}
