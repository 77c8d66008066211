/*
 * frame.c - a frame's life: the allocator, creation and the threshold,
 * pass 1 of FRAME mode (presample) and its reduction to the threshold, and
 * the store given back as pass 2 renders it.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#define _DEFAULT_SOURCE 1 /* madvise and sysconf beside -std=c11 */
#include "flipaa_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
/* Linux: MADV_DONTNEED frees a private anonymous page at once (it reads
 * as zeros if touched again, which the render pass never does) */
#include <sys/mman.h>
#include <unistd.h>
#define FA_GIVE_BACK 1
#endif

/* ------------------------------------------------------------------------- */
/* Memory                                                                    */
/* ------------------------------------------------------------------------- */
void *fa_alloc(const flipaa_config *cfg, size_t size)
{
	if (size == 0)
		size = 1;
	if (cfg->allocator.alloc)
		return cfg->allocator.alloc(cfg->allocator.opaque, size);
	return malloc(size);
}

void fa_free(const flipaa_config *cfg, void *p)
{
	if (!p)
		return;
	if (cfg->allocator.free)
		cfg->allocator.free(cfg->allocator.opaque, p);
	else
		free(p);
}

/* ------------------------------------------------------------------------- */
/* Frames                                                                    */
/* ------------------------------------------------------------------------- */
static double clamp_threshold(const flipaa_frame *f, double t)
{
	if (t < f->cfg.threshold_floor)
		t = f->cfg.threshold_floor;
	if (t > f->cfg.threshold_cap)
		t = f->cfg.threshold_cap;
	return t;
}

/* Fix the threshold (gradient units) and its integer forms.  The integer
 * threshold is rounded to the nearest unit: a gradient exactly equal to the
 * threshold is not refined ("exceeds" is strict). */
static void set_threshold(flipaa_frame *f, double t)
{
	double escalate = t * f->cfg.escalate_scale;
	if (escalate > 4.0)
		escalate = 4.0;
	f->threshold = t;
	f->refine_above = (uint64_t)floor(t * FA_ENC_ONE + 0.5);
	f->escalate_above = (uint64_t)floor(escalate * FA_ENC_ONE + 0.5);
	f->threshold_known = 1;
}

/* ------------------------------------------------------------------------- */
/* The store given back as the render pass goes                              */
/* ------------------------------------------------------------------------- */
/* Only the frame's own malloc'd store is given back (a caller's allocator
 * may not hand out pages that can be); a frame without rows_left keeps its
 * store whole, which changes no pixel. */
static void release_init(flipaa_frame *f)
{
#if FA_GIVE_BACK
	int r, rows = f->win.y1 - f->win.y0;
	if (f->cfg.allocator.alloc)
		return;
	f->rows_left = (atomic_int *)malloc((size_t)rows * sizeof *f->rows_left);
	if (!f->rows_left)
		return;
	for (r = 0; r < rows; r++)
		atomic_init(&f->rows_left[r], f->win.x1 - f->win.x0);
	for (r = 0; r < FA_CLASSES; r++)
		f->released[r] = f->store.cls[r].base;
	atomic_init(&f->rows_done, 0);
	atomic_flag_clear(&f->release_busy);
#else
	(void)f;
#endif
}

#if FA_GIVE_BACK
/* Give back the whole pages inside [lo, hi). */
static void give_back(const void *lo, const void *hi)
{
	const uintptr_t page = (uintptr_t)sysconf(_SC_PAGESIZE);
	uintptr_t a = ((uintptr_t)lo + page - 1) & ~(page - 1), b = (uintptr_t)hi & ~(page - 1);
	if (b > a)
		(void)madvise((void *)a, (size_t)(b - a), MADV_DONTNEED);
}

/* Give back what window row y (the first not fully rendered) and every row
 * after it do not read: per class, the indices below the lowest that row
 * reads (every class is kept in image rows, so later rows read higher
 * ones), and the decision rows above it.  The lowest index of a class in a
 * row is at one of its first two pixels (the patterns are mirrored by
 * parity); rows y and y + 1 together have every class their pattern has. */
static void give_back_before(flipaa_frame *f, int y)
{
	const fa_store *st = &f->store;
	const float *t;
	const int halo = fa_halo_on(&f->cfg);
	size_t need[FA_CLASSES];
	int c, dx, dy;
	for (c = 0; c < FA_CLASSES; c++)
		need[c] = SIZE_MAX;
	/* FLIPAA_FLAG_HALO: row y also reads the V samples of row y - 1 (so
	 * start there) and the H sample left of its first pixel's (one index
	 * lower, where the store has that position) */
	for (dy = halo && y > f->win.y0 ? -1 : 0; dy < 2 && y + dy < f->win.y1; dy++)
		for (dx = 0; dx < 2 && f->win.x0 + dx < f->win.x1; dx++) {
			fa_ref refs[4];
			int k = fa_pixel_refs(f->cfg.primary, f->win.x0 + dx, y + dy, refs), s;
			for (s = 0; s < k; s++) {
				size_t i = fa_store_index(st, &refs[s]);
				if (i < need[refs[s].cls])
					need[refs[s].cls] = i;
			}
		}
	if (halo && need[FA_CLASS_H] != SIZE_MAX)
		need[FA_CLASS_H] -= (size_t)(f->win.x0 - st->cls[FA_CLASS_H].pos0);
	t = fa_store_tarray(st);
	for (c = 0; c < FA_CLASSES; c++) {
		if (need[c] == SIZE_MAX || need[c] <= f->released[c])
			continue;
		give_back(st->s + f->released[c], st->s + need[c]);
		if (t)
			give_back(t + f->released[c], t + need[c]);
		f->released[c] = need[c];
	}
	{
		/* FLIPAA_FLAG_HALO: row y also reads the decisions of row y - 1 */
		size_t row = (size_t)(f->win.x1 - f->win.x0),
		       upto = (size_t)(y - f->win.y0 - (halo && y > f->win.y0)) * row;
		if (upto > f->released[FA_CLASSES]) {
			give_back(f->decision + f->released[FA_CLASSES], f->decision + upto);
			f->released[FA_CLASSES] = upto;
		}
	}
}
#endif

void fa_rows_rendered(flipaa_frame *f, const flipaa_rect *tile)
{
#if FA_GIVE_BACK
	int j, done, rows = f->win.y1 - f->win.y0, tw = tile->x1 - tile->x0;
	if (!f->rows_left)
		return;
	for (j = tile->y0; j < tile->y1; j++)
		atomic_fetch_sub(&f->rows_left[j - f->win.y0], tw);
	/* one thread at a time advances; one that finds it busy leaves its
	 * rows to the next call (or to the frame's end) */
	if (atomic_flag_test_and_set(&f->release_busy))
		return;
	done = atomic_load(&f->rows_done);
	while (done < rows && atomic_load(&f->rows_left[done]) == 0)
		done++;
	if (done > atomic_load(&f->rows_done) && done < rows)
		give_back_before(f, f->win.y0 + done);
	atomic_store(&f->rows_done, done);
	atomic_flag_clear(&f->release_busy);
#else
	(void)f;
	(void)tile;
#endif
}

flipaa_status flipaa_frame_create(const flipaa_config *cfg, int width, int height,
                                  const flipaa_rect *window, flipaa_frame **out)
{
	flipaa_status st;
	flipaa_frame *f;
	flipaa_rect whole;
	const fa_kernels *k;
	if (!out)
		return FLIPAA_ERROR_NULL;
	*out = NULL;
	st = flipaa_config_check(cfg);
	if (st != FLIPAA_OK)
		return st;
	if (width < 1 || height < 1 || width > FLIPAA_MAX_DIM || height > FLIPAA_MAX_DIM)
		return FLIPAA_ERROR_SIZE;
	whole.x0 = 0; whole.y0 = 0; whole.x1 = width; whole.y1 = height;
	if (window && (!fa_rect_valid(window) || !fa_rect_inside(window, &whole)))
		return FLIPAA_ERROR_RECT;
	k = fa_select_kernels(cfg->isa);
	if (!k)
		return FLIPAA_ERROR_ISA;

	f = (flipaa_frame *)fa_alloc(cfg, sizeof *f);
	if (!f)
		return FLIPAA_ERROR_NOMEM;
	memset(f, 0, sizeof *f);
	atomic_init(&f->store.t, NULL);
	atomic_init(&f->store.nonfinite, 0);
	f->cfg = *cfg;
	f->width = width;
	f->height = height;
	f->win = window ? *window : whole;
	f->k = k;
	if (fa_encoder_init(cfg, &f->enc) != FLIPAA_OK) {
		fa_free(cfg, f);
		return FLIPAA_ERROR_NOMEM;
	}
	atomic_init(&f->grad_sum, 0);
	atomic_init(&f->grad_count, 0);
	f->refiner = fa_select_refiner(cfg);
	f->halo = fa_halo_on(cfg);
	{
		int par;
		for (par = 0; par < 4; par++)
			flipaa_primary_points(cfg->primary, par & 1, par >> 1, f->prim_u[par], f->prim_v[par]);
	}
	if ((cfg->flags & FLIPAA_FLAG_QUADRANTS) || fa_halo_on(cfg)) {
		int par;
		for (par = 0; par < 4; par++)
			fa_quadrant_layout(cfg, par & 1, par >> 1, &f->quad[par]);
	}

	if (cfg->threshold_mode == FLIPAA_THRESHOLD_FRAME) {
		size_t samples, pixels = (size_t)(f->win.x1 - f->win.x0) * (size_t)(f->win.y1 - f->win.y0);
		fa_store_ranges(cfg->primary, &f->win, fa_halo_on(cfg) ? &whole : NULL, &f->store);
		/* one block: the samples, then a byte per pixel of the window and
		 * a float, so the resolve's 16-byte load of the last sample stays
		 * inside it */
		if (!fa_mul_size(f->store.count, sizeof(fa_stored), &samples) || samples > SIZE_MAX - pixels - sizeof(float)) {
			fa_encoder_free(cfg, &f->enc);
			fa_free(cfg, f);
			return FLIPAA_ERROR_NOMEM;
		}
		f->store.s = (fa_stored *)fa_alloc(cfg, samples + pixels + sizeof(float));
		if (!f->store.s) {
			fa_encoder_free(cfg, &f->enc);
			fa_free(cfg, f);
			return FLIPAA_ERROR_NOMEM;
		}
		memset(f->store.s, 0, samples + pixels + sizeof(float));
		f->decision = (uint8_t *)f->store.s + samples;
		release_init(f);
		if (fa_signals_on(cfg)) {
			/* count * sizeof(fa_aux) < count * sizeof(fa_stored): no overflow */
			f->store.aux = (fa_aux *)fa_alloc(cfg, f->store.count * sizeof(fa_aux));
			if (!f->store.aux) {
				fa_free(cfg, f->store.s);
				fa_encoder_free(cfg, &f->enc);
				fa_free(cfg, f);
				return FLIPAA_ERROR_NOMEM;
			}
			memset(f->store.aux, 0, f->store.count * sizeof(fa_aux));
		}
	} else if (cfg->threshold_mode == FLIPAA_THRESHOLD_FIXED) {
		set_threshold(f, cfg->threshold_fixed);
	} else {
		/* PREVIOUS: until a previous mean is given, the first frame uses
		 * threshold_fixed (clamped like every other mean-based value) */
		set_threshold(f, clamp_threshold(f, cfg->threshold_fixed));
	}
	*out = f;
	return FLIPAA_OK;
}

void flipaa_frame_destroy(flipaa_frame *frame)
{
	flipaa_config cfg;
	if (!frame)
		return;
	cfg = frame->cfg;
	fa_free(&cfg, frame->store.s);
	/* a frame's transmit array is its own (fa_store_need_t); only a tile's
	 * store borrows scratch for it */
	fa_free(&cfg, (void *)fa_store_tarray(&frame->store));
	free(frame->rows_left);
	fa_encoder_free(&cfg, &frame->enc);
	fa_free(&cfg, frame->store.aux);
	fa_free(&cfg, frame);
}

size_t flipaa_frame_bytes(const flipaa_frame *frame)
{
	if (!frame)
		return 0;
	return sizeof *frame + frame->enc.bytes + (frame->store.s ? frame->store.count * sizeof(fa_stored) +
	                        (size_t)(frame->win.x1 - frame->win.x0) * (size_t)(frame->win.y1 - frame->win.y0) +
	                        sizeof(float) : 0) +
	       (fa_store_tarray(&frame->store) ? frame->store.count * sizeof(float) : 0) +
	       (frame->store.aux ? frame->store.count * sizeof(fa_aux) : 0);
}

uint64_t flipaa_frame_primary_samples(const flipaa_frame *frame)
{
	return frame && frame->store.s ? (uint64_t)frame->store.count : 0;
}

flipaa_isa flipaa_frame_isa(const flipaa_frame *frame)
{
	return frame ? frame->k->isa : FLIPAA_ISA_SCALAR;
}

flipaa_status flipaa_frame_threshold(const flipaa_frame *frame, double *threshold)
{
	if (!frame || !threshold)
		return FLIPAA_ERROR_NULL;
	if (!frame->threshold_known)
		return FLIPAA_ERROR_STATE;
	*threshold = frame->threshold;
	return FLIPAA_OK;
}

flipaa_status flipaa_frame_set_previous_mean(flipaa_frame *frame, double mean)
{
	if (!frame)
		return FLIPAA_ERROR_NULL;
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_PREVIOUS)
		return FLIPAA_ERROR_STATE;
	if (!fa_in_range(mean, 0.0, 4.0))
		return FLIPAA_ERROR_THRESHOLD;
	set_threshold(frame, clamp_threshold(frame, frame->cfg.threshold_scale * mean));
	return FLIPAA_OK;
}

flipaa_status flipaa_frame_mean(const flipaa_frame *frame, double *mean)
{
	uint64_t sum, count;
	if (!frame || !mean)
		return FLIPAA_ERROR_NULL;
	sum = atomic_load(&((flipaa_frame *)frame)->grad_sum);
	count = atomic_load(&((flipaa_frame *)frame)->grad_count);
	if (count == 0)
		return FLIPAA_ERROR_STATE;
	*mean = ((double)sum / (double)count) / FA_ENC_ONE;
	return FLIPAA_OK;
}

flipaa_status flipaa_presample(flipaa_frame *frame, const flipaa_rect *tile,
                               flipaa_trace_fn trace, void *user, flipaa_stats *stats)
{
	flipaa_stats local;
	fa_tracer tr;
	flipaa_status st;
	if (!frame || !tile || !trace)
		return FLIPAA_ERROR_NULL;
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || frame->presample_done)
		return FLIPAA_ERROR_STATE;
	if (!fa_rect_valid(tile) || !fa_rect_inside(tile, &frame->win))
		return FLIPAA_ERROR_RECT;
	memset(&local, 0, sizeof local);
	fa_tracer_init(&tr, trace, user, &local);
	st = fa_trace_store(frame, &frame->store, tile, &tr);
	if (stats)
		flipaa_stats_add(stats, &local);
	return st;
}

flipaa_status flipaa_frame_finish_presample(flipaa_frame *frame)
{
	fa_scratch_size size;
	fa_scratch sc;
	fa_rowbuf *rb = &sc.rb;
	uint64_t sum = 0, count = 0;
	int j, p, pairs;
	double mean;
	flipaa_status status;
	if (!frame)
		return FLIPAA_ERROR_NULL;
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || frame->presample_done)
		return FLIPAA_ERROR_STATE;
	memset(&size, 0, sizeof size);
	size.row = (size_t)(frame->win.x1 - frame->win.x0);
	status = fa_scratch_alloc(&frame->cfg, &size, &sc);
	if (status != FLIPAA_OK)
		return status;
	pairs = fa_primary_pairs(frame->cfg.primary);
	/* exact integer sum: the same bits for any tiling or thread count; each
	 * pixel's gradient bucket kept for the decisions (fa_decide_frame) */
	for (j = frame->win.y0; j < frame->win.y1; j++) {
		uint8_t *bucket = frame->decision + (size_t)(j - frame->win.y0) * (size_t)rb->n;
		/* in locals: the byte stores may alias the row buffer's fields */
		const uint8_t *bad;
		const uint32_t *gmax, *gsum;
		int n;
		fa_row_gradients(frame, &frame->store, frame->win.x0, j, rb);
		bad = rb->bad;
		gmax = rb->gmax;
		gsum = rb->gsum;
		n = rb->n;
		if (fa_store_all_finite(&frame->store)) {
			/* nothing bad: the common case in a loop of its own */
			for (p = 0; p < n; p++) {
				bucket[p] = fa_grad_bucket(gmax[p]);
				sum += gsum[p];
			}
			count += (uint64_t)pairs * (uint64_t)n;
			continue;
		}
		for (p = 0; p < n; p++) {
			if (bad[p]) {
				bucket[p] = FA_BUCKET_BAD;
				continue;
			}
			bucket[p] = fa_grad_bucket(gmax[p]);
			sum += gsum[p];
			count += (uint64_t)pairs;
		}
	}
	fa_scratch_free(&frame->cfg, &sc);
	atomic_store(&frame->grad_sum, sum);
	atomic_store(&frame->grad_count, count);
	if (frame->totals_given) {
		sum = frame->given_sum;
		count = frame->given_count;
	}
	mean = count ? ((double)sum / (double)count) / FA_ENC_ONE : 0.0;
	set_threshold(frame, clamp_threshold(frame, frame->cfg.threshold_scale * mean));
	fa_decide_frame(frame);
	frame->presample_done = 1;
	return FLIPAA_OK;
}
