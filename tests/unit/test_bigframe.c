/*
 * test_bigframe.c - the frame-mean gradient of a large frame (default
 * 8192x8192, 67 M pixels, 201 M gradient pairs) is exact.
 *
 * The kernel adds every pixel's encoded pair gradients as integers into a
 * uint64_t and divides once at the end (src/frame.c,
 * flipaa_frame_finish_presample).  Bound: a pair gradient is below 2^18
 * encoded units and a frame has at most 3 * FLIPAA_MAX_DIM^2 = 3 * 2^32
 * FLIPTRI pairs, so the sum stays below 2^52: no overflow, and its
 * conversion to double is exact.  The mean, (sum / count) / unit, is then
 * rounded twice, so its relative error is at most 2^-52 (2.2e-16) for
 * any frame size, tiling or thread count.
 *
 * The test paints a two-tone field (every primary sample one of two greys by
 * a hash of its position), so every differing pair has the same gradient
 * G and the exact mean is G * K / (3 * pixels), where K, the number of
 * differing pairs, is counted here independently from the pattern points
 * (flipaa_primary_points).  G comes from a small frame of the same field.
 * It checks the large frame's mean against that to 1e-14 (relative), and
 * that two tilings and thread counts give the same bits.  It also prints
 * what a single-precision running sum of the same gradients would give,
 * to show why the kernel does not use one.
 *
 * Slow (about 2 x 3 GB of frame store and tens of seconds): run by
 * `make check-slow`, not `make check`.  Usage: test_bigframe [SIZE]
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "testutil.h"

#include <pthread.h>
#include <stdatomic.h>

/* 0 or 1 for a primary sample at trace coordinates (x, y); the positions
 * are multiples of 1/4, so the key is exact */
static int two_tone(double x, double y)
{
	uint64_t h = (uint64_t)(llround(x * 4.0) + 16) * 0x9E3779B97F4A7C15ull ^
	             (uint64_t)(llround(y * 4.0) + 16) * 0xC2B2AE3D27D4EB4Full;
	h ^= h >> 31;
	h *= 0xBF58476D1CE4E5B9ull;
	h ^= h >> 29;
	return (int)(h & 1u);
}

static int trace_two_tone(const flipaa_trace_args *a)
{
	int l;
	for (l = 0; l < 4; l++) {
		float c = a->valid[l] && two_tone(a->x[l], a->y[l]) ? 0.9f : 0.2f;
		a->r[l] = a->g[l] = a->b[l] = c;
		a->f[l] = a->t[l] = 0.0f;
	}
	return 0;
}

/* differing pairs among the three primary samples of every pixel; if
 * naive is given, also the running single-precision sum of g x (each
 * pixel's differing pairs), row by row */
static uint64_t differing_pairs(int w, int h, float g, float *naive)
{
	uint64_t k = 0;
	int i, j, n, p, q;
	double u[4], v[4];
	for (j = 0; j < h; j++)
		for (i = 0; i < w; i++) {
			int c[4], kp = 0;
			n = flipaa_primary_points(FLIPAA_PRIMARY_FLIPTRI, i, j, u, v);
			if (n != 3) {
				tu_failures++;
				return 0;
			}
			for (p = 0; p < n; p++)
				c[p] = two_tone(i - 0.5 + u[p], j - 0.5 + v[p]);
			for (p = 0; p < n; p++)
				for (q = p + 1; q < n; q++)
					kp += c[p] != c[q];
			k += (uint64_t)kp;
			if (naive)
				*naive += g * (float)kp;
		}
	return k;
}

typedef struct job {
	flipaa_frame *f;
	int w, h, tw, th, ntx, nty;
	atomic_int next, errors;
} job;

static void *worker(void *arg)
{
	job *jb = (job *)arg;
	int n = jb->ntx * jb->nty, t;
	while ((t = atomic_fetch_add(&jb->next, 1)) < n) {
		int x = (t % jb->ntx) * jb->tw, y = (t / jb->ntx) * jb->th;
		flipaa_rect r = { x, y, x + jb->tw < jb->w ? x + jb->tw : jb->w, y + jb->th < jb->h ? y + jb->th : jb->h };
		if (flipaa_presample(jb->f, &r, trace_two_tone, NULL, NULL) != FLIPAA_OK)
			atomic_fetch_add(&jb->errors, 1);
	}
	return NULL;
}

/* presample the frame with tw x th tiles on `threads` threads; the mean */
static double frame_mean(int w, int h, int tw, int th, int threads)
{
	flipaa_config cfg;
	job jb;
	pthread_t tid[4];
	double mean = -1.0;
	int t;
	memset(&jb, 0, sizeof jb);
	CHECK_STATUS(flipaa_config_preset(&cfg, FLIPAA_PRESET_PAPER_TRI), FLIPAA_OK);
	cfg.threshold_mode = FLIPAA_THRESHOLD_FRAME;
	if (flipaa_frame_create(&cfg, w, h, NULL, &jb.f) != FLIPAA_OK) {
		fprintf(stderr, "cannot create a %dx%d frame (%.1f GB of frame store)\n", w, h,
		        40.0 * w * h / 1e9);
		exit(99);
	}
	jb.w = w; jb.h = h; jb.tw = tw; jb.th = th;
	jb.ntx = (w + tw - 1) / tw; jb.nty = (h + th - 1) / th;
	atomic_init(&jb.next, 0);
	atomic_init(&jb.errors, 0);
	for (t = 0; t < threads; t++)
		pthread_create(&tid[t], NULL, worker, &jb);
	for (t = 0; t < threads; t++)
		pthread_join(tid[t], NULL);
	CHECK(atomic_load(&jb.errors) == 0);
	CHECK_STATUS(flipaa_frame_finish_presample(jb.f), FLIPAA_OK);
	CHECK_STATUS(flipaa_frame_mean(jb.f, &mean), FLIPAA_OK);
	flipaa_frame_destroy(jb.f);
	return mean;
}

int main(int argc, char **argv)
{
	int size = argc > 1 ? atoi(argv[1]) : 8192;
	uint64_t k_small, k_big, pairs;
	double g, want, m1, m2, rel;
	float naive = 0.0f;

	if (size < 64 || size > 16384) {
		fprintf(stderr, "usage: test_bigframe [SIZE], SIZE in 64..16384\n");
		return 99;
	}
	/* G, the gradient of one differing pair, from a 64x64 frame */
	k_small = differing_pairs(64, 64, 0.0f, NULL);
	CHECK(k_small > 0);
	g = frame_mean(64, 64, 16, 16, 1) * (3.0 * 64 * 64) / (double)k_small;

	k_big = differing_pairs(size, size, (float)g, &naive);
	pairs = 3ull * (uint64_t)size * (uint64_t)size;
	want = g * (double)k_big / (double)pairs;
	m1 = frame_mean(size, size, 256, 256, 2);
	m2 = frame_mean(size, size, size, 61, 1);
	rel = fabs(m1 - want) / want;
	printf("%dx%d: %llu of %llu pairs differ; pair gradient %.17g\n", size, size,
	       (unsigned long long)k_big, (unsigned long long)pairs, g);
	printf("mean: kernel %.17g (256x256 tiles, 2 threads), %.17g (%dx61 strips, 1 thread)\n",
	       m1, m2, size);
	printf("      exact  %.17g, relative error %.3g (bound 2^-52 = 2.2e-16, checked at 1e-14)\n",
	       want, rel);
	CHECK(rel <= 1e-14);
	CHECK(memcmp(&m1, &m2, sizeof m1) == 0);

	/* the same gradients added up in single precision (differing_pairs) */
	printf("      a float running sum would give %.9g (relative error %.3g)\n",
	       (double)naive / (double)pairs, fabs((double)naive / (double)pairs - want) / want);
	TU_DONE();
}
