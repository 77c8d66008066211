/*
 * flipaa.c - configuration, frames, the two passes and tile rendering.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------- */
/* Status strings                                                            */
/* ------------------------------------------------------------------------- */
const char *flipaa_status_string(flipaa_status status)
{
	switch (status) {
	case FLIPAA_OK:              return "no error";
	case FLIPAA_ERROR_NULL:      return "a required pointer argument is NULL";
	case FLIPAA_ERROR_SIZE:      return "image width and height must be 1..65536";
	case FLIPAA_ERROR_RECT:      return "rectangle is empty or not inside the image/window";
	case FLIPAA_ERROR_PRESET:    return "unknown preset (valid: paper-tri, paper-quad, fast, high)";
	case FLIPAA_ERROR_THRESHOLD: return "threshold settings out of range (threshold, floor, cap 0..4; scales >0..1000; no NaN)";
	case FLIPAA_ERROR_GAMMA:     return "gamma must be 0.1..10";
	case FLIPAA_ERROR_JITTER:    return "jitter must be 0..1";
	case FLIPAA_ERROR_OPTION:    return "unknown pattern, refinement, metric, mode, flag or allocator combination";
	case FLIPAA_ERROR_NOMEM:     return "out of memory";
	case FLIPAA_ERROR_STATE:     return "call out of order for the frame's threshold mode";
	case FLIPAA_ERROR_ABORTED:   return "aborted by the trace callback";
	case FLIPAA_ERROR_STRIDE:    return "output stride smaller than the tile";
	case FLIPAA_ERROR_ISA:       return "requested instruction set is not available";
	}
	return "unknown status";
}

/* ------------------------------------------------------------------------- */
/* Presets and configuration                                                 */
/* ------------------------------------------------------------------------- */
static const char *const preset_names[FLIPAA_PRESET_COUNT] = {
	"paper-tri", "paper-quad", "fast", "high"
};

const char *flipaa_preset_name(flipaa_preset preset)
{
	if ((unsigned)preset >= FLIPAA_PRESET_COUNT)
		return NULL;
	return preset_names[preset];
}

flipaa_status flipaa_preset_from_name(const char *name, flipaa_preset *preset)
{
	int p;
	if (!name || !preset)
		return FLIPAA_ERROR_NULL;
	for (p = 0; p < FLIPAA_PRESET_COUNT; p++) {
		if (strcmp(name, preset_names[p]) == 0) {
			*preset = (flipaa_preset)p;
			return FLIPAA_OK;
		}
	}
	return FLIPAA_ERROR_PRESET;
}

flipaa_status flipaa_config_preset(flipaa_config *cfg, flipaa_preset preset)
{
	if (!cfg)
		return FLIPAA_ERROR_NULL;
	if ((unsigned)preset >= FLIPAA_PRESET_COUNT)
		return FLIPAA_ERROR_PRESET;
	memset(cfg, 0, sizeof *cfg);
	/* common: the paper's frame-mean threshold on POV-Ray's own distance
	 * (sum of channels) with POV-Ray's default Antialias_Gamma */
	cfg->threshold_mode = FLIPAA_THRESHOLD_FRAME;
	cfg->threshold_scale = 1.0;
	cfg->threshold_floor = 0.0;
	cfg->threshold_cap = 4.0;
	cfg->threshold_fixed = 0.3;
	cfg->escalate_scale = 1.0;
	cfg->primary_weight = 1.0;
	cfg->metric = FLIPAA_METRIC_SUM;
	cfg->use_transmit = 0;
	cfg->gamma = 2.5;
	cfg->jitter = 0.0;
	cfg->flags = 0;
	cfg->isa = FLIPAA_ISA_AUTO;
	switch (preset) {
	case FLIPAA_PRESET_PAPER_TRI:
		cfg->primary = FLIPAA_PRIMARY_FLIPTRI;
		cfg->refine = FLIPAA_REFINE_RGSS4;
		cfg->escalate = FLIPAA_REFINE_NONE;
		break;
	case FLIPAA_PRESET_PAPER_QUAD:
		cfg->primary = FLIPAA_PRIMARY_FLIPQUAD;
		cfg->refine = FLIPAA_REFINE_NROOKS16;
		cfg->escalate = FLIPAA_REFINE_NONE;
		break;
	case FLIPAA_PRESET_FAST:
	case FLIPAA_PRESET_HIGH:
		/* Tuned on dense-field playback of nine Debian example scenes and
		 * confirmed in POV-Ray on the corpus (README, "How the presets were
		 * chosen"): decisions per aligned 2x2 block catch what one pixel's
		 * three samples miss; twice the frame mean with a visible floor
		 * (6/255 summed over r, g, b) keeps flat and noisy frames from
		 * refining; border-sitting primary samples count half in refined
		 * pixels; 16 N-rooks samples more where a refined pixel's samples
		 * still differ (the strongest edges, where the error is). */
		cfg->primary = FLIPAA_PRIMARY_FLIPTRI;
		cfg->refine = FLIPAA_REFINE_RGSS4;
		cfg->escalate = FLIPAA_REFINE_NROOKS16;
		cfg->threshold_scale = 2.0;
		cfg->threshold_floor = 6.0 / 255.0;
		cfg->primary_weight = 0.5;
		cfg->flags = FLIPAA_FLAG_BLOCK2X2;
		if (preset == FLIPAA_PRESET_FAST) {
			/* fast: only the quadrants that two nearby samples differing
			 * by over 3 x the threshold run through.  Against whole-pixel
			 * escalation at 4 x the seven samples' range: +1.1 dB median
			 * on the example scenes at 320x240 at the same rays/px, won on
			 * two reflection scenes; about even per ray elsewhere (README) */
			cfg->flags |= FLIPAA_FLAG_QUADRANTS;
			cfg->escalate_scale = 3.0;
		} else {
			/* high: whole pixels, already at twice the threshold over the
			 * seven samples' range (quadrants measured no better here);
			 * floor 3/255 */
			cfg->escalate_scale = 2.0;
			cfg->threshold_floor = 3.0 / 255.0;
		}
		break;
	}
	return FLIPAA_OK;
}

static int in_range(double v, double lo, double hi)
{
	return v >= lo && v <= hi; /* false for NaN */
}

flipaa_status flipaa_config_check(const flipaa_config *cfg)
{
	if (!cfg)
		return FLIPAA_ERROR_NULL;
	if ((unsigned)cfg->primary > FLIPAA_PRIMARY_FLIPQUAD ||
	    (unsigned)cfg->refine > FLIPAA_REFINE_NROOKS16 ||
	    (unsigned)cfg->escalate > FLIPAA_REFINE_NROOKS16 ||
	    (unsigned)cfg->threshold_mode > FLIPAA_THRESHOLD_FIXED ||
	    (unsigned)cfg->metric > FLIPAA_METRIC_LUMA ||
	    (unsigned)cfg->isa > FLIPAA_ISA_SSE41 ||
	    (cfg->flags & ~FLIPAA_FLAGS_ALL) != 0)
		return FLIPAA_ERROR_OPTION;
	/* escalation needs a first level and a different pattern */
	if (cfg->escalate != FLIPAA_REFINE_NONE &&
	    (cfg->refine == FLIPAA_REFINE_NONE || cfg->escalate == cfg->refine))
		return FLIPAA_ERROR_OPTION;
	if ((cfg->allocator.alloc == NULL) != (cfg->allocator.free == NULL))
		return FLIPAA_ERROR_OPTION;
	if (!(cfg->threshold_scale > 0.0 && cfg->threshold_scale <= 1000.0) ||
	    !(cfg->escalate_scale > 0.0 && cfg->escalate_scale <= 1000.0) ||
	    !in_range(cfg->threshold_floor, 0.0, 4.0) ||
	    !in_range(cfg->threshold_cap, 0.0, 4.0) ||
	    !in_range(cfg->threshold_fixed, 0.0, 4.0) ||
	    !in_range(cfg->refine_budget, 0.0, 1.0) ||
	    !in_range(cfg->primary_weight, 0.0, 1.0))
		return FLIPAA_ERROR_THRESHOLD;
	if (!in_range(cfg->gamma, 0.1, 10.0))
		return FLIPAA_ERROR_GAMMA;
	if (!in_range(cfg->jitter, 0.0, 1.0))
		return FLIPAA_ERROR_JITTER;
	return FLIPAA_OK;
}

void flipaa_stats_add(flipaa_stats *sum, const flipaa_stats *add)
{
	if (!sum || !add)
		return;
	sum->pixels += add->pixels;
	sum->primary_rays += add->primary_rays;
	sum->refine_rays += add->refine_rays;
	sum->escalate_rays += add->escalate_rays;
	sum->packets += add->packets;
	sum->active_lanes += add->active_lanes;
	sum->pixels_refined += add->pixels_refined;
	sum->pixels_escalated += add->pixels_escalated;
	sum->nonfinite_samples += add->nonfinite_samples;
}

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

/* size_t multiplication that reports overflow instead of wrapping */
static int mul_size(size_t a, size_t b, size_t *out)
{
	if (a != 0 && b > SIZE_MAX / a)
		return 0;
	*out = a * b;
	return 1;
}

/* ------------------------------------------------------------------------- */
/* Frames                                                                    */
/* ------------------------------------------------------------------------- */
static int rect_valid(const flipaa_rect *r)
{
	return r->x0 < r->x1 && r->y0 < r->y1;
}

static int rect_inside(const flipaa_rect *r, const flipaa_rect *outer)
{
	return r->x0 >= outer->x0 && r->y0 >= outer->y0 && r->x1 <= outer->x1 && r->y1 <= outer->y1;
}

static double clamp_threshold(const flipaa_frame *f, double t)
{
	if (t < f->cfg.threshold_floor)
		t = f->cfg.threshold_floor;
	if (t > f->cfg.threshold_cap)
		t = f->cfg.threshold_cap;
	return t;
}

/* Fix the threshold (metric units) and its integer forms.  The integer
 * threshold is rounded to the nearest unit: a gradient exactly equal to the
 * threshold is not refined ("exceeds" is strict). */
static void set_threshold(flipaa_frame *f, double t)
{
	double te;
	f->threshold = t;
	f->ti = (uint64_t)floor(t * f->unit + 0.5);
	te = t * f->cfg.escalate_scale;
	if (te > 4.0)
		te = 4.0;
	f->te = (uint64_t)floor(te * f->unit + 0.5);
	f->threshold_known = 1;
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
	if (window && (!rect_valid(window) || !rect_inside(window, &whole)))
		return FLIPAA_ERROR_RECT;
	k = fa_select_kernels(cfg->isa);
	if (!k)
		return FLIPAA_ERROR_ISA;

	f = (flipaa_frame *)fa_alloc(cfg, sizeof *f);
	if (!f)
		return FLIPAA_ERROR_NOMEM;
	memset(f, 0, sizeof *f);
	f->cfg = *cfg;
	f->width = width;
	f->height = height;
	f->win = window ? *window : whole;
	f->k = k;
	f->unit = cfg->metric == FLIPAA_METRIC_LUMA ? (double)FA_ENC_ONE * FA_LUMA_ONE : (double)FA_ENC_ONE;
	f->inv_gamma = (float)(1.0 / cfg->gamma);
	atomic_init(&f->grad_sum, 0);
	atomic_init(&f->grad_count, 0);
	if (cfg->flags & FLIPAA_FLAG_QUADRANTS) {
		int par;
		for (par = 0; par < 4; par++)
			fa_quadrant_layout(cfg, par & 1, par >> 1, &f->quad[par]);
	}

	if (cfg->threshold_mode == FLIPAA_THRESHOLD_FRAME) {
		size_t bytes;
		fa_store_ranges(cfg->primary, &f->win, &f->store);
		if (!mul_size(f->store.count, sizeof(fa_sample), &bytes)) {
			fa_free(cfg, f);
			return FLIPAA_ERROR_NOMEM;
		}
		f->store.s = (fa_sample *)fa_alloc(cfg, bytes);
		if (!f->store.s) {
			fa_free(cfg, f);
			return FLIPAA_ERROR_NOMEM;
		}
		memset(f->store.s, 0, bytes);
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
	fa_free(&cfg, frame);
}

size_t flipaa_frame_bytes(const flipaa_frame *frame)
{
	if (!frame)
		return 0;
	return sizeof *frame + (frame->store.s ? frame->store.count * sizeof(fa_sample) : 0);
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
	if (!in_range(mean, 0.0, 4.0))
		return FLIPAA_ERROR_THRESHOLD;
	frame->prev_mean = mean;
	frame->have_prev = 1;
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
	*mean = ((double)sum / (double)count) / frame->unit;
	return FLIPAA_OK;
}

static int imin(int a, int b) { return a < b ? a : b; }
static int imax(int a, int b) { return a > b ? a : b; }

/* ------------------------------------------------------------------------- */
/* Tracing into a store                                                      */
/* ------------------------------------------------------------------------- */
typedef struct fa_tracer {
	flipaa_trace_fn fn;
	void *user;
	flipaa_stats *stats;
} fa_tracer;

typedef struct fa_packet {
	_Alignas(16) int valid[4];
	double x[4], y[4];
	float r[4], g[4], b[4], f[4], t[4];
} fa_packet;

static int trace_packet(const fa_tracer *tr, fa_packet *p, unsigned kind)
{
	flipaa_trace_args a;
	int n = 0, l;
	for (l = 0; l < 4; l++)
		n += p->valid[l] != 0;
	if (n == 0)
		return 0;
	a.valid = p->valid;
	a.x = p->x;
	a.y = p->y;
	a.r = p->r;
	a.g = p->g;
	a.b = p->b;
	a.f = p->f;
	a.t = p->t;
	a.kind = kind;
	a.active = n;
	a.user = tr->user;
	tr->stats->packets++;
	tr->stats->active_lanes += (uint64_t)n;
	if (kind == FLIPAA_RAYS_PRIMARY)
		tr->stats->primary_rays += (uint64_t)n;
	else if (kind == FLIPAA_RAYS_REFINE)
		tr->stats->refine_rays += (uint64_t)n;
	else
		tr->stats->escalate_rays += (uint64_t)n;
	return tr->fn(&a);
}

static uint16_t encode_channel(float c, float inv_gamma)
{
	float e;
	if (!(c > 0.0f))
		return 0;
	if (c >= 1.0f)
		return (uint16_t)FA_ENC_ONE;
	e = inv_gamma == 1.0f ? c : powf(c, inv_gamma);
	return (uint16_t)(e * (float)FA_ENC_ONE + 0.5f);
}

static uint16_t encode_linear(float c)
{
	if (!(c > 0.0f))
		return 0;
	if (c >= 1.0f)
		return (uint16_t)FA_ENC_ONE;
	return (uint16_t)(c * (float)FA_ENC_ONE + 0.5f);
}

/* Store colour, encoded colour and the non-finite flag of one sample. */
static void fill_sample(const flipaa_frame *fr, fa_sample *s, float r, float g, float b, float f, float t)
{
	s->c[0] = r; s->c[1] = g; s->c[2] = b; s->c[3] = f; s->c[4] = t;
	s->bad = !(isfinite(r) && isfinite(g) && isfinite(b) && isfinite(f) && isfinite(t));
	if (s->bad) {
		s->e[0] = s->e[1] = s->e[2] = s->e[3] = 0;
		return;
	}
	s->e[0] = encode_channel(r, fr->inv_gamma);
	s->e[1] = encode_channel(g, fr->inv_gamma);
	s->e[2] = encode_channel(b, fr->inv_gamma);
	s->e[3] = fr->cfg.use_transmit ? encode_linear(t) : 0;
}

/* Which samples of `st` a call traces: frame mode traces the ones owned by
 * pixels of `own`; one-pass mode traces all of them (own == NULL). */
static flipaa_status trace_store(const flipaa_frame *fr, fa_store *st, const flipaa_rect *own,
                                 const fa_tracer *tr)
{
	int c;
	for (c = 0; c < FA_CLASSES; c++) {
		const fa_class_range *cr = &st->cls[c];
		int l0 = cr->line0, l1 = cr->line0 + cr->nlines - 1;
		int p0 = cr->pos0, p1 = cr->pos0 + cr->npos - 1;
		int lg0, lg1, pg0, pg1, lg, pg;
		if (cr->nlines <= 0 || cr->npos <= 0)
			continue;
		if (own) {
			/* only the lines and positions whose owner can lie in `own`
			 * (a superset by one line; the owner test below decides),
			 * so a tile's cost does not grow with the frame */
			int m = fr->cfg.primary == FLIPAA_PRIMARY_FLIPTRI ? 2 : 1;
			int ol0, ol1, op0, op1;
			if (c == FA_CLASS_H) {
				ol0 = own->y0 / m - 1; ol1 = own->y1 / m + 1; op0 = own->x0; op1 = own->x1 - 1;
			} else if (c == FA_CLASS_V) {
				ol0 = own->x0 / m - 1; ol1 = own->x1 / m + 1; op0 = own->y0; op1 = own->y1 - 1;
			} else {
				ol0 = own->y0 / 2 - 1; ol1 = own->y1 / 2 + 1; op0 = own->x0 / 2 - 1; op1 = own->x1 / 2 + 1;
			}
			l0 = imax(l0, ol0); l1 = imin(l1, ol1);
			p0 = imax(p0, op0); p1 = imin(p1, op1);
			if (l0 > l1 || p0 > p1)
				continue;
		}
		/* packets: 2x2 groups of (line, pos), aligned globally */
		lg0 = l0 >> 1;
		lg1 = l1 >> 1;
		pg0 = p0 >> 1;
		pg1 = p1 >> 1;
		for (lg = lg0; lg <= lg1; lg++) {
			for (pg = pg0; pg <= pg1; pg++) {
				fa_packet p;
				size_t idx[4];
				int l, any = 0;
				for (l = 0; l < 4; l++) {
					fa_ref r;
					r.cls = c;
					r.line = 2 * lg + (l >> 1);
					r.pos = 2 * pg + (l & 1);
					p.valid[l] = 0;
					p.x[l] = p.y[l] = 0.0;
					if (r.line < cr->line0 || r.line >= cr->line0 + cr->nlines ||
					    r.pos < cr->pos0 || r.pos >= cr->pos0 + cr->npos)
						continue;
					if (own) {
						int ox, oy;
						fa_sample_owner(fr->cfg.primary, &fr->win, &r, &ox, &oy);
						if (ox < own->x0 || ox >= own->x1 || oy < own->y0 || oy >= own->y1)
							continue;
					}
					p.valid[l] = -1;
					idx[l] = fa_store_index(st, &r);
					fa_sample_position(fr->cfg.primary, &r, &p.x[l], &p.y[l]);
					any = 1;
				}
				if (!any)
					continue;
				if (trace_packet(tr, &p, FLIPAA_RAYS_PRIMARY))
					return FLIPAA_ERROR_ABORTED;
				for (l = 0; l < 4; l++) {
					if (!p.valid[l])
						continue;
					fill_sample(fr, &st->s[idx[l]], p.r[l], p.g[l], p.b[l], p.f[l], p.t[l]);
					if (st->s[idx[l]].bad)
						tr->stats->nonfinite_samples++;
				}
			}
		}
	}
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
	if (!rect_valid(tile) || !rect_inside(tile, &frame->win))
		return FLIPAA_ERROR_RECT;
	memset(&local, 0, sizeof local);
	tr.fn = trace;
	tr.user = user;
	tr.stats = &local;
	st = trace_store(frame, &frame->store, tile, &tr);
	if (stats)
		flipaa_stats_add(stats, &local);
	return st;
}

/* ------------------------------------------------------------------------- */
/* Detection                                                                 */
/* ------------------------------------------------------------------------- */
/* Per-call scratch for a row of pixels. */
typedef struct fa_rowbuf {
	int n;
	uint16_t *e;      /* [4 slots][4 ch][n] */
	uint8_t *bad;     /* [n] any primary sample bad */
	uint32_t *gmax;   /* [n] */
	uint32_t *gsum;   /* [n] */
} fa_rowbuf;

/* Gradients of the pixels (x0..x0+n-1, j) from store st. */
static void row_gradients(const flipaa_frame *fr, const fa_store *st, int x0, int j, fa_rowbuf *rb)
{
	fa_grad_job job;
	int p, k = 0, s, ch, n = rb->n;
	for (p = 0; p < n; p++) {
		fa_ref refs[4];
		uint8_t bad = 0;
		k = fa_pixel_refs(fr->cfg.primary, x0 + p, j, refs);
		for (s = 0; s < k; s++) {
			const fa_sample *smp = &st->s[fa_store_index(st, &refs[s])];
			for (ch = 0; ch < 4; ch++)
				rb->e[(s * 4 + ch) * n + p] = smp->e[ch];
			bad |= smp->bad;
		}
		rb->bad[p] = bad;
	}
	job.n = n;
	job.k = k;
	job.stride = n;
	job.metric = fr->cfg.metric;
	job.e = rb->e;
	job.gmax = rb->gmax;
	job.gsum = rb->gsum;
	fr->k->gradients(&job);
}

/* NEIGHBOUR: the largest difference between a pixel's edge samples and the
 * neighbouring samples on the same edge lines (the next pixel's sample on
 * the same H line, the next row's sample on the same V line).  These catch
 * patterns that a pixel's own samples agree on by chance (moire). */
static uint32_t neighbour_gradient(const flipaa_frame *fr, const fa_store *st, int i, int j)
{
	fa_ref refs[4];
	int k = fa_pixel_refs(fr->cfg.primary, i, j, refs), s;
	uint32_t g = 0;
	for (s = 0; s < k; s++) {
		const fa_class_range *cr = &st->cls[refs[s].cls];
		const fa_sample *a;
		int d;
		if (refs[s].cls == FA_CLASS_C)
			continue;
		a = &st->s[fa_store_index(st, &refs[s])];
		for (d = -1; d <= 1; d += 2) {
			fa_ref q = refs[s];
			const fa_sample *b;
			uint32_t v;
			q.pos += d;
			if (q.pos < cr->pos0 || q.pos >= cr->pos0 + cr->npos)
				continue;
			b = &st->s[fa_store_index(st, &q)];
			if (a->bad || b->bad)
				continue;
			v = fa_metric_diff(fr->cfg.metric, a->e, b->e);
			if (v > g)
				g = v;
		}
	}
	return g;
}

/* ------------------------------------------------------------------------- */
/* Tile rendering                                                            */
/* ------------------------------------------------------------------------- */

/* Put refinement point s (u[s], v[s]) of pixel (i, j) at this level into
 * lane l of p, jittered by the sample's own hash (so the position does not
 * depend on which other samples share the packet). */
static void set_refine_lane(const flipaa_frame *fr, fa_packet *p, int l, int i, int j,
                            int level, int s, const double *u, const double *v, double stratum)
{
	double du = 0.0, dv = 0.0;
	if (fr->cfg.jitter > 0.0) {
		du = fr->cfg.jitter * stratum * (fa_jitter_hash(i, j, level, s, 0) - 0.5);
		dv = fr->cfg.jitter * stratum * (fa_jitter_hash(i, j, level, s, 1) - 0.5);
	}
	p->valid[l] = -1;
	p->x[l] = i - 0.5 + u[s] + du;
	p->y[l] = j - 0.5 + v[s] + dv;
}

/* Trace one refinement level of pixel (i, j); adds the packet sums to *acc
 * and the good samples' encoded values to the escalation range. */
static flipaa_status refine_pixel(const flipaa_frame *fr, const fa_tracer *tr, int i, int j,
                                  flipaa_refine pattern, int level, float acc[5], int *accn,
                                  int *have, uint16_t lo[4], uint16_t hi[4])
{
	double u[16], v[16], stratum;
	int n = fa_refine_points(pattern, i, j, u, v, &stratum), base, l, ch;
	unsigned kind = level == 1 ? FLIPAA_RAYS_REFINE : FLIPAA_RAYS_ESCALATE;
	for (base = 0; base < n; base += 4) {
		fa_packet p;
		float ps[5];
		for (l = 0; l < 4; l++)
			set_refine_lane(fr, &p, l, i, j, level, base + l, u, v, stratum);
		if (trace_packet(tr, &p, kind))
			return FLIPAA_ERROR_ABORTED;
		{
			fa_sample smp[4];
			float lane[4][5];
			for (l = 0; l < 4; l++) {
				fill_sample(fr, &smp[l], p.r[l], p.g[l], p.b[l], p.f[l], p.t[l]);
				for (ch = 0; ch < 5; ch++)
					lane[l][ch] = smp[l].bad ? 0.0f : smp[l].c[ch];
				if (smp[l].bad) {
					tr->stats->nonfinite_samples++;
					continue;
				}
				(*accn)++;
				for (ch = 0; ch < 4; ch++) {
					if (!*have || smp[l].e[ch] < lo[ch]) lo[ch] = smp[l].e[ch];
					if (!*have || smp[l].e[ch] > hi[ch]) hi[ch] = smp[l].e[ch];
				}
				*have = 1;
			}
			for (ch = 0; ch < 5; ch++)
				ps[ch] = (lane[0][ch] + lane[1][ch]) + (lane[2][ch] + lane[3][ch]);
		}
		for (ch = 0; ch < 5; ch++)
			acc[ch] = acc[ch] + ps[ch];
	}
	return FLIPAA_OK;
}

/* FLIPAA_FLAG_QUADRANTS: refine pixel (i, j) with the first level, then
 * escalate only the quadrants that a differing pair of nearby samples runs
 * through (fa_qlayout), tracing just those quadrants' escalation samples.
 * The refinement samples are combined as a stratified box filter: each
 * quadrant's samples are averaged and the quadrants weigh the same, so a
 * quadrant with more samples does not pull the pixel towards its colour.
 * *rsum gets m x the sum of the quadrant means and *rcount m x the number
 * of quadrants with a good sample, m being the largest quadrant count: with
 * every quadrant escalated (or none) that is exactly the plain sum and
 * count of all samples.  Returns the status; *nsamples = good refinement
 * samples, *escalated = nonzero if any quadrant was escalated. */
static flipaa_status refine_by_quadrant(const flipaa_frame *fr, const fa_tracer *tr, int i, int j,
                                        const fa_sample *const prim[4], int k,
                                        float rsum[5], float *rcount, int *nsamples,
                                        int *escalated)
{
	const flipaa_config *cfg = &fr->cfg;
	const fa_qlayout *lay = &fr->quad[(i & 1) | ((j & 1) << 1)];
	double u[16], v[16], stratum;
	fa_sample s1[16];
	float qsum[4][5];
	int qn[4] = { 0, 0, 0, 0 };
	int n1 = 0, n2, s, l, ch, q, m, level;
	unsigned esc = 0;

	memset(qsum, 0, sizeof qsum);
	*nsamples = 0;
	*escalated = 0;
	for (level = 1; level <= 2; level++) {
		flipaa_refine pattern = level == 1 ? cfg->refine : cfg->escalate;
		int pick[16], npick = 0, base;
		if (level == 2) {
			/* which quadrants an edge runs through */
			const fa_sample *all[FA_QSLOTS];
			int p;
			if (pattern == FLIPAA_REFINE_NONE)
				break;
			for (s = 0; s < k; s++)
				all[s] = prim[s];
			for (s = 0; s < n1; s++)
				all[k + s] = &s1[s];
			for (p = 0; p < lay->npairs; p++) {
				const fa_sample *a = all[lay->pair[p].a], *b = all[lay->pair[p].b];
				if (a->bad || b->bad || (esc | lay->pair[p].mask) == esc)
					continue;
				if ((uint64_t)fa_metric_diff(cfg->metric, a->e, b->e) > fr->te)
					esc |= lay->pair[p].mask;
			}
			/* three flagged quadrants escalate the whole pixel: a lone
			 * unflagged quadrant's one sample would otherwise weigh as
			 * much as five, which measured worse on moire (README) */
			if (esc == 7 || esc == 11 || esc == 13 || esc == 14)
				esc = 15;
			if (!esc)
				break;
			*escalated = 1;
		}
		n2 = fa_refine_points(pattern, i, j, u, v, &stratum);
		for (s = 0; s < n2; s++)
			if (level == 1 || (esc >> lay->quad2[s]) & 1u)
				pick[npick++] = s;
		if (level == 1)
			n1 = n2;
		for (base = 0; base < npick; base += 4) {
			fa_packet p;
			for (l = 0; l < 4; l++) {
				if (base + l < npick) {
					set_refine_lane(fr, &p, l, i, j, level, pick[base + l], u, v, stratum);
				} else {
					p.valid[l] = 0;
					p.x[l] = p.y[l] = 0.0;
				}
			}
			if (trace_packet(tr, &p, level == 1 ? FLIPAA_RAYS_REFINE : FLIPAA_RAYS_ESCALATE))
				return FLIPAA_ERROR_ABORTED;
			for (l = 0; l < 4 && base + l < npick; l++) {
				fa_sample tmp, *smp = level == 1 ? &s1[pick[base + l]] : &tmp;
				s = pick[base + l];
				fill_sample(fr, smp, p.r[l], p.g[l], p.b[l], p.f[l], p.t[l]);
				if (smp->bad) {
					tr->stats->nonfinite_samples++;
					continue;
				}
				q = level == 1 ? lay->quad1[s] : lay->quad2[s];
				for (ch = 0; ch < 5; ch++)
					qsum[q][ch] = qsum[q][ch] + smp->c[ch];
				qn[q]++;
				(*nsamples)++;
			}
		}
	}
	m = 0;
	for (q = 0; q < 4; q++)
		if (qn[q] > m)
			m = qn[q];
	for (ch = 0; ch < 5; ch++)
		rsum[ch] = 0.0f;
	*rcount = 0.0f;
	for (q = 0; q < 4; q++) {
		if (qn[q] == 0)
			continue;
		for (ch = 0; ch < 5; ch++)
			rsum[ch] = rsum[ch] + (qn[q] == m ? qsum[q][ch] : qsum[q][ch] * ((float)m / (float)qn[q]));
		*rcount = *rcount + (float)m;
	}
	return FLIPAA_OK;
}

/* The sample range of a refined pixel in metric units: the metric applied
 * to (hi - lo) per channel. */
static uint32_t range_metric(flipaa_metric m, const uint16_t lo[4], const uint16_t hi[4])
{
	uint16_t z[4] = { 0, 0, 0, 0 }, d[4];
	int ch;
	for (ch = 0; ch < 4; ch++)
		d[ch] = (uint16_t)(hi[ch] - lo[ch]);
	if (m == FLIPAA_METRIC_LUMA) {
		/* luma range is not the luma of the channel ranges; bound it by
		 * the channel ranges with the luma weights (never below the
		 * true range, so escalation errs towards more samples) */
		return (uint32_t)(FA_LUMA_R * d[0] + FA_LUMA_G * d[1] + FA_LUMA_B * d[2]) + FA_LUMA_ONE * d[3];
	}
	return fa_metric_diff(m, d, z);
}

typedef struct fa_scratch {
	fa_rowbuf rb;
	uint8_t *exceed;     /* [decision rect] */
	float *pc;           /* [4 slots][5 ch][n] primary colours */
	float *rsum;         /* [5][n] */
	float *pw;           /* [n] primary weight */
	float *out;          /* [tile] staged output */
	uint8_t *counts;     /* [tile] staged sample counts */
	float *count;        /* [n] */
} fa_scratch;

flipaa_status flipaa_render_tile(flipaa_frame *frame, const flipaa_rect *tile,
                                 flipaa_trace_fn trace, void *user,
                                 float *out, size_t out_stride,
                                 uint8_t *counts, size_t counts_stride,
                                 flipaa_stats *stats)
{
	const flipaa_config *cfg;
	flipaa_stats local;
	fa_tracer tr;
	fa_store local_store, *st;
	flipaa_rect dec;          /* pixels whose decisions this tile needs */
	flipaa_rect need;         /* pixels whose primary samples it needs */
	fa_scratch sc;
	flipaa_status status = FLIPAA_OK;
	int tw, th, dw, dh, j, one_pass;
	uint64_t gsum = 0, gcount = 0;
	unsigned char *mem = NULL;
	size_t bytes, off;

	if (!frame || !tile || !trace || !out)
		return FLIPAA_ERROR_NULL;
	cfg = &frame->cfg;
	if (!rect_valid(tile) || !rect_inside(tile, &frame->win))
		return FLIPAA_ERROR_RECT;
	tw = tile->x1 - tile->x0;
	th = tile->y1 - tile->y0;
	if (out_stride < (size_t)tw * 5 || (counts && counts_stride < (size_t)tw))
		return FLIPAA_ERROR_STRIDE;
	one_pass = cfg->threshold_mode != FLIPAA_THRESHOLD_FRAME;
	if (!one_pass && !frame->presample_done)
		return FLIPAA_ERROR_STATE;

	/* Decisions per aligned 2x2 block need the block mates' gradients;
	 * NEIGHBOUR needs the next samples along each edge line.  One-pass
	 * modes look beyond the window (the image is the bound), so a partial
	 * render decides exactly like the full one; frame mode only has the
	 * window's samples. */
	{
		flipaa_rect bound = frame->win;
		if (one_pass) {
			bound.x0 = 0; bound.y0 = 0; bound.x1 = frame->width; bound.y1 = frame->height;
		}
		dec = *tile;
		if (cfg->flags & FLIPAA_FLAG_BLOCK2X2) {
			dec.x0 = imax(dec.x0 & ~1, bound.x0);
			dec.y0 = imax(dec.y0 & ~1, bound.y0);
			dec.x1 = imin((dec.x1 + 1) & ~1, bound.x1);
			dec.y1 = imin((dec.y1 + 1) & ~1, bound.y1);
		}
		need = dec;
		if (cfg->flags & FLIPAA_FLAG_NEIGHBOUR) {
			need.x0 = imax(need.x0 - 1, bound.x0);
			need.y0 = imax(need.y0 - 1, bound.y0);
			need.x1 = imin(need.x1 + 1, bound.x1);
			need.y1 = imin(need.y1 + 1, bound.y1);
		}
	}
	dw = dec.x1 - dec.x0;
	dh = dec.y1 - dec.y0;

	memset(&local, 0, sizeof local);
	tr.fn = trace;
	tr.user = user;
	tr.stats = &local;

	/* one allocation for all scratch (and the one-pass store) */
	{
		size_t n = (size_t)dw;
		size_t sz[10];
		int q;
		memset(&local_store, 0, sizeof local_store);
		if (one_pass)
			fa_store_ranges(cfg->primary, &need, &local_store);
		sz[0] = 16 * n * sizeof(uint16_t);
		sz[1] = n;
		sz[2] = n * sizeof(uint32_t);
		sz[3] = n * sizeof(uint32_t);
		sz[4] = (size_t)dw * (size_t)dh;
		sz[5] = 20 * n * sizeof(float);
		sz[6] = 7 * n * sizeof(float);
		sz[7] = one_pass ? local_store.count * sizeof(fa_sample) : 0;
		/* the tile's output is staged here and copied out only when the
		 * whole tile succeeded: an aborted call writes nothing */
		sz[8] = (size_t)tw * (size_t)th * 5 * sizeof(float);
		sz[9] = (size_t)tw * (size_t)th;
		bytes = 0;
		for (q = 0; q < 10; q++)
			bytes += (sz[q] + 15) & ~(size_t)15;
		mem = (unsigned char *)fa_alloc(cfg, bytes);
		if (!mem)
			return FLIPAA_ERROR_NOMEM;
		off = 0;
#define FA_TAKE(type, field, q) do { field = (type)(void *)(mem + off); off += (sz[q] + 15) & ~(size_t)15; } while (0)
		FA_TAKE(uint16_t *, sc.rb.e, 0);
		FA_TAKE(uint8_t *, sc.rb.bad, 1);
		FA_TAKE(uint32_t *, sc.rb.gmax, 2);
		FA_TAKE(uint32_t *, sc.rb.gsum, 3);
		FA_TAKE(uint8_t *, sc.exceed, 4);
		FA_TAKE(float *, sc.pc, 5);
		FA_TAKE(float *, sc.rsum, 6);
		local_store.s = NULL;
		if (one_pass)
			FA_TAKE(fa_sample *, local_store.s, 7);
		FA_TAKE(float *, sc.out, 8);
		FA_TAKE(uint8_t *, sc.counts, 9);
#undef FA_TAKE
		sc.count = sc.rsum + 5 * n;
		sc.pw = sc.count + n;
	}

	if (one_pass) {
		status = trace_store(frame, &local_store, NULL, &tr);
		if (status != FLIPAA_OK)
			goto done;
		st = &local_store;
	} else {
		st = &frame->store;
	}

	/* 1. decisions for the decision rectangle */
	for (j = dec.y0; j < dec.y1; j++) {
		int p;
		sc.rb.n = dw;
		row_gradients(frame, st, dec.x0, j, &sc.rb);
		for (p = 0; p < dw; p++) {
			int x = dec.x0 + p;
			uint32_t g = sc.rb.gmax[p];
			int in_tile = x >= tile->x0 && x < tile->x1 && j >= tile->y0 && j < tile->y1;
			if ((cfg->flags & FLIPAA_FLAG_NEIGHBOUR) && !sc.rb.bad[p]) {
				uint32_t gn = neighbour_gradient(frame, st, x, j);
				if (gn > g)
					g = gn;
			}
			sc.exceed[(size_t)(j - dec.y0) * dw + p] =
				(uint8_t)(sc.rb.bad[p] || (uint64_t)g > frame->ti);
			if (one_pass && in_tile && !sc.rb.bad[p]) {
				gsum += sc.rb.gsum[p];
				gcount += (uint64_t)(cfg->primary == FLIPAA_PRIMARY_FLIPTRI ? 3 : 6);
			}
		}
	}
	if (cfg->flags & FLIPAA_FLAG_BLOCK2X2) {
		/* OR over each aligned 2x2 block (blocks are whole inside dec) */
		int by, bx;
		for (by = dec.y0; by < dec.y1; by = (by | 1) + 1) {
			for (bx = dec.x0; bx < dec.x1; bx = (bx | 1) + 1) {
				int y2 = imin(by | 1, dec.y1 - 1), x2 = imin(bx | 1, dec.x1 - 1), yy, xx;
				uint8_t any = 0;
				for (yy = by; yy <= y2; yy++)
					for (xx = bx; xx <= x2; xx++)
						any |= sc.exceed[(size_t)(yy - dec.y0) * dw + (xx - dec.x0)] & 1;
				if (any)
					for (yy = by; yy <= y2; yy++)
						for (xx = bx; xx <= x2; xx++)
							sc.exceed[(size_t)(yy - dec.y0) * dw + (xx - dec.x0)] |= 2;
			}
		}
	}

	/* 2. refine and resolve the tile, row by row */
	for (j = tile->y0; j < tile->y1; j++) {
		fa_resolve_job job;
		int p, k = 0, s, ch;
		for (p = 0; p < tw; p++) {
			int x = tile->x0 + p;
			fa_ref refs[4];
			int good = 0, have = 0, accn = 0;
			uint16_t lo[4] = { 0, 0, 0, 0 }, hi[4] = { 0, 0, 0, 0 };
			float acc1[5] = { 0, 0, 0, 0, 0 }, acc2[5] = { 0, 0, 0, 0, 0 }, rcount = 0.0f;
			uint8_t ex = sc.exceed[(size_t)(j - dec.y0) * dw + (x - dec.x0)];
			k = fa_pixel_refs(cfg->primary, x, j, refs);
			const fa_sample *prim[4] = { NULL, NULL, NULL, NULL };
			for (s = 0; s < k; s++) {
				const fa_sample *smp = &st->s[fa_store_index(st, &refs[s])];
				prim[s] = smp;
				for (ch = 0; ch < 5; ch++)
					sc.pc[(s * 5 + ch) * tw + p] = smp->bad ? 0.0f : smp->c[ch];
				if (!smp->bad) {
					good++;
					for (ch = 0; ch < 4; ch++) {
						if (!have || smp->e[ch] < lo[ch]) lo[ch] = smp->e[ch];
						if (!have || smp->e[ch] > hi[ch]) hi[ch] = smp->e[ch];
					}
					have = 1;
				}
			}
			/* rcount: the weight of the refinement samples (their count,
			 * or with quadrants the stratified count) */
			if (ex && cfg->refine != FLIPAA_REFINE_NONE) {
				local.pixels_refined++;
				if (cfg->flags & FLIPAA_FLAG_QUADRANTS) {
					int escalated;
					status = refine_by_quadrant(frame, &tr, x, j, prim, k, acc1, &rcount, &accn, &escalated);
					if (status != FLIPAA_OK)
						goto done;
					if (escalated)
						local.pixels_escalated++;
				} else {
					status = refine_pixel(frame, &tr, x, j, cfg->refine, 1, acc1, &accn, &have, lo, hi);
					if (status != FLIPAA_OK)
						goto done;
					if (cfg->escalate != FLIPAA_REFINE_NONE && have &&
					    (uint64_t)range_metric(cfg->metric, lo, hi) > frame->te) {
						status = refine_pixel(frame, &tr, x, j, cfg->escalate, 2, acc2, &accn, &have, lo, hi);
						if (status != FLIPAA_OK)
							goto done;
						local.pixels_escalated++;
					}
					rcount = (float)accn;
				}
			}
			for (ch = 0; ch < 5; ch++)
				sc.rsum[ch * tw + p] = acc1[ch] + acc2[ch];
			if (accn > 0) {
				sc.pw[p] = (float)cfg->primary_weight;
				sc.count[p] = (float)good * sc.pw[p] + rcount;
			} else {
				sc.pw[p] = 1.0f;
				sc.count[p] = (float)good;
			}
			if (counts)
				sc.counts[(size_t)(j - tile->y0) * tw + p] = (uint8_t)(good + accn);
		}
		job.n = tw;
		job.k = k;
		job.stride = tw;
		job.c = sc.pc;
		job.rsum = sc.rsum;
		job.count = sc.count;
		job.pw = sc.pw;
		job.out = sc.out + (size_t)(j - tile->y0) * tw * 5;
		job.out_pixel_stride = 5;
		frame->k->resolve(&job);
	}
	for (j = 0; j < th; j++) {
		memcpy(out + (size_t)j * out_stride, sc.out + (size_t)j * tw * 5, (size_t)tw * 5 * sizeof(float));
		if (counts)
			memcpy(counts + (size_t)j * counts_stride, sc.counts + (size_t)j * tw, (size_t)tw);
	}
	local.pixels += (uint64_t)tw * (uint64_t)th;
	if (one_pass) {
		atomic_fetch_add(&frame->grad_sum, gsum);
		atomic_fetch_add(&frame->grad_count, gcount);
	}

done:
	fa_free(cfg, mem);
	if (stats)
		flipaa_stats_add(stats, &local);
	return status;
}

/* Budget histogram: FA_HIST_BINS bins of (gradient >> shift), the shift
 * chosen so the metric's largest gradient fits. */
#define FA_HIST_BINS 65536u
static int hist_shift(flipaa_metric m)
{
	return m == FLIPAA_METRIC_SUM ? 2 : (m == FLIPAA_METRIC_MAX ? 0 : 9);
}

flipaa_status flipaa_frame_finish_presample(flipaa_frame *frame)
{
	fa_rowbuf rb;
	unsigned char *mem;
	uint64_t *hist = NULL;
	size_t n;
	uint64_t sum = 0, count = 0, pixels = 0;
	int j, p, pairs, shift = hist_shift(frame ? frame->cfg.metric : FLIPAA_METRIC_SUM);
	double mean;
	if (!frame)
		return FLIPAA_ERROR_NULL;
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || frame->presample_done)
		return FLIPAA_ERROR_STATE;
	n = (size_t)(frame->win.x1 - frame->win.x0);
	mem = (unsigned char *)fa_alloc(&frame->cfg, n * (16 * sizeof(uint16_t) + 1 + 2 * sizeof(uint32_t)) + 64);
	if (!mem)
		return FLIPAA_ERROR_NOMEM;
	if (frame->cfg.refine_budget > 0.0) {
		hist = (uint64_t *)fa_alloc(&frame->cfg, FA_HIST_BINS * sizeof(uint64_t));
		if (!hist) {
			fa_free(&frame->cfg, mem);
			return FLIPAA_ERROR_NOMEM;
		}
		memset(hist, 0, FA_HIST_BINS * sizeof(uint64_t));
	}
	rb.n = (int)n;
	rb.gmax = (uint32_t *)(void *)mem;
	rb.gsum = rb.gmax + n;
	rb.e = (uint16_t *)(void *)(rb.gsum + n);
	rb.bad = (uint8_t *)(rb.e + 16 * n);
	pairs = frame->cfg.primary == FLIPAA_PRIMARY_FLIPTRI ? 3 : 6;
	/* exact integer sum: the same bits for any tiling or thread count */
	for (j = frame->win.y0; j < frame->win.y1; j++) {
		row_gradients(frame, &frame->store, frame->win.x0, j, &rb);
		for (p = 0; p < (int)n; p++) {
			if (rb.bad[p])
				continue;
			sum += rb.gsum[p];
			count += (uint64_t)pairs;
			if (hist) {
				uint32_t g = rb.gmax[p];
				if (frame->cfg.flags & FLIPAA_FLAG_NEIGHBOUR) {
					uint32_t gn = neighbour_gradient(frame, &frame->store, frame->win.x0 + p, j);
					g = gn > g ? gn : g;
				}
				g >>= shift;
				hist[g < FA_HIST_BINS ? g : FA_HIST_BINS - 1]++;
				pixels++;
			}
		}
	}
	fa_free(&frame->cfg, mem);
	atomic_store(&frame->grad_sum, sum);
	atomic_store(&frame->grad_count, count);
	mean = count ? ((double)sum / (double)count) / frame->unit : 0.0;
	if (hist) {
		/* walk down from the largest gradients until the budget is used
		 * up; the bin that crosses it is refined whole (ties cannot be
		 * split without looking at positions, and leaving a crowded top
		 * bin unrefined would refine nothing on a frame of hard edges) */
		uint64_t allowed = (uint64_t)floor(frame->cfg.refine_budget * (double)pixels);
		uint64_t above = 0;
		int64_t b = FA_HIST_BINS - 1;
		double t;
		while (b > 0 && above < allowed) {
			above += hist[b];
			b--;
		}
		fa_free(&frame->cfg, hist);
		/* refine the pixels above bin b */
		t = (double)((((uint64_t)b + 1) << shift) - 1) / frame->unit;
		set_threshold(frame, clamp_threshold(frame, t));
	} else {
		set_threshold(frame, clamp_threshold(frame, frame->cfg.threshold_scale * mean));
	}
	frame->presample_done = 1;
	return FLIPAA_OK;
}

/* ------------------------------------------------------------------------- */
/* Wider reconstruction                                                      */
/* ------------------------------------------------------------------------- */
flipaa_status flipaa_filter_image(flipaa_filter filter, int width, int height,
                                  const float *in, size_t in_stride,
                                  float *out, size_t out_stride)
{
	float w[3];
	int i, j, ch, dx, dy;
	if (!in || !out)
		return FLIPAA_ERROR_NULL;
	if (width < 1 || height < 1 || width > FLIPAA_MAX_DIM || height > FLIPAA_MAX_DIM)
		return FLIPAA_ERROR_SIZE;
	if (in_stride < (size_t)width * 5 || out_stride < (size_t)width * 5)
		return FLIPAA_ERROR_STRIDE;
	switch (filter) {
	case FLIPAA_FILTER_BOX:
		for (j = 0; j < height; j++)
			memcpy(out + (size_t)j * out_stride, in + (size_t)j * in_stride, (size_t)width * 5 * sizeof(float));
		return FLIPAA_OK;
	case FLIPAA_FILTER_TENT3:
		/* tent 1 - |d| / 1.5 at d = -1, 0, 1: 1/3, 1, 1/3, normalised */
		w[0] = w[2] = 0.2f;
		w[1] = 0.6f;
		break;
	case FLIPAA_FILTER_GAUSS3:
		/* exp(-d^2 / (2 * 0.25)) at d = -1, 0, 1, normalised */
		w[0] = w[2] = (float)(exp(-2.0) / (1.0 + 2.0 * exp(-2.0)));
		w[1] = (float)(1.0 / (1.0 + 2.0 * exp(-2.0)));
		break;
	default:
		return FLIPAA_ERROR_OPTION;
	}
	for (j = 0; j < height; j++)
		for (i = 0; i < width; i++)
			for (ch = 0; ch < 5; ch++) {
				/* fixed order: rows top to bottom, each left to right */
				float acc = 0.0f;
				for (dy = -1; dy <= 1; dy++) {
					int y = imin(imax(j + dy, 0), height - 1);
					float row = 0.0f;
					for (dx = -1; dx <= 1; dx++) {
						int x = imin(imax(i + dx, 0), width - 1);
						row = row + w[dx + 1] * in[(size_t)y * in_stride + (size_t)x * 5 + ch];
					}
					acc = acc + w[dy + 1] * row;
				}
				out[(size_t)j * out_stride + (size_t)i * 5 + ch] = acc;
			}
	return FLIPAA_OK;
}
