/*
 * handoff.c - the presample statistics of a window, written to a file and
 * combined with those of other windows, so that a frame rendered in pieces
 * (on several machines) uses the threshold the whole frame computes.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * The frame threshold is scale x (sum of pair-wise gradients / number of
 * pairs), clamped, over the pixels of the window (frame.c).  Both are exact
 * integers and a pixel's gradients depend only on its own primary samples,
 * so the sums of disjoint windows add up to the sums of their union, bit
 * for bit.  A file carries the integers of one or more windows and the
 * settings that go into the threshold; everything else a render needs
 * (escalation, jitter, refinement) comes from the render's own settings.
 *
 * File format, version 1: text, one record per line, fields separated by
 * one space, every number written the only way this file writes it (decimal
 * integers, C99 hexadecimal floats as printf's %a gives them), so that a
 * file is valid exactly when writing back what was read gives the same
 * bytes:
 *
 *     flipaa-presample-stats 1
 *     image W H
 *     primary fliptri|flipquad|corners
 *     transmit 0|1
 *     gamma G            (flipaa_config.gamma, %a)
 *     scale S            (threshold_scale, %a)
 *     floor F            (threshold_floor, %a)
 *     cap C              (threshold_cap, %a)
 *     tag TEXT           (the caller's name of scene and frame, may be empty)
 *     windows N
 *     window X0 Y0 X1 Y1 SUM COUNT      (N lines, half-open rectangles)
 *     check HHHHHHHHHHHHHHHH            (FNV-1a 64 of every byte before it)
 */
#include "flipaa_impl.h"

#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FA_STATS_MAGIC "flipaa-presample-stats"
/* a file of FLIPAA_STATS_MAX_WINDOWS windows stays below this */
#define FA_STATS_MAX_BYTES ((size_t)FLIPAA_STATS_MAX_WINDOWS * 96 + 4096)

typedef struct fa_stats_window {
	flipaa_rect r;
	uint64_t sum, count;
} fa_stats_window;

typedef struct fa_stats_file {
	int width, height;
	flipaa_primary primary;
	int transmit;
	double gamma, scale, floor, cap;
	char tag[FLIPAA_STATS_TAG_MAX + 1];
	int nwin;
	fa_stats_window *win;
} fa_stats_file;

static const char *const primary_names[] = { "fliptri", "flipquad", "corners" };
#define FA_PRIMARY_NAMES ((int)(sizeof primary_names / sizeof primary_names[0]))
_Static_assert(FA_PRIMARY_NAMES == FLIPAA_PRIMARY_CORNERS + 1, "a name for every primary pattern");

static flipaa_status say(char *msg, size_t msg_size, flipaa_status st, const char *fmt, ...)
{
	va_list ap;
	if (msg && msg_size) {
		va_start(ap, fmt);
		vsnprintf(msg, msg_size, fmt, ap);
		va_end(ap);
	}
	return st;
}

static uint64_t fnv1a64(const char *p, size_t n)
{
	uint64_t h = 0xcbf29ce484222325ull;
	size_t i;
	for (i = 0; i < n; i++) {
		h ^= (unsigned char)p[i];
		h *= 0x100000001b3ull;
	}
	return h;
}

static int tag_valid(const char *tag)
{
	size_t n = strlen(tag);
	const unsigned char *p = (const unsigned char *)tag;
	if (n > FLIPAA_STATS_TAG_MAX)
		return 0;
	for (; *p; p++)
		if (*p < 0x20 || *p == 0x7f)
			return 0;
	return 1;
}

/* A growing text buffer. */
typedef struct fa_text {
	char *p;
	size_t n, cap;
	int failed;
} fa_text;

static void text_printf(fa_text *t, const char *fmt, ...)
{
	va_list ap;
	int len;
	if (t->failed)
		return;
	for (;;) {
		va_start(ap, fmt);
		len = vsnprintf(t->p ? t->p + t->n : NULL, t->p ? t->cap - t->n : 0, fmt, ap);
		va_end(ap);
		if (len < 0) {
			t->failed = 1;
			return;
		}
		if (t->p && t->n + (size_t)len < t->cap) {
			t->n += (size_t)len;
			return;
		}
		{
			size_t cap = (t->cap ? t->cap * 2 : 1024) + (size_t)len;
			char *q = (char *)realloc(t->p, cap);
			if (!q) {
				t->failed = 1;
				return;
			}
			t->p = q;
			t->cap = cap;
		}
	}
}

/* The canonical text of a file, with its check line. */
static int serialise(const fa_stats_file *f, fa_text *t)
{
	int w;
	memset(t, 0, sizeof *t);
	text_printf(t, "%s %d\n", FA_STATS_MAGIC, FLIPAA_STATS_VERSION);
	text_printf(t, "image %d %d\n", f->width, f->height);
	text_printf(t, "primary %s\n", primary_names[f->primary]);
	text_printf(t, "transmit %d\n", f->transmit);
	text_printf(t, "gamma %a\n", f->gamma);
	text_printf(t, "scale %a\n", f->scale);
	text_printf(t, "floor %a\n", f->floor);
	text_printf(t, "cap %a\n", f->cap);
	text_printf(t, "tag %s\n", f->tag);
	text_printf(t, "windows %d\n", f->nwin);
	for (w = 0; w < f->nwin; w++)
		text_printf(t, "window %d %d %d %d %" PRIu64 " %" PRIu64 "\n", f->win[w].r.x0, f->win[w].r.y0,
		            f->win[w].r.x1, f->win[w].r.y1, f->win[w].sum, f->win[w].count);
	if (!t->failed)
		text_printf(t, "check %016" PRIx64 "\n", fnv1a64(t->p, t->n));
	if (t->failed) {
		free(t->p);
		t->p = NULL;
		return 0;
	}
	return 1;
}

static void header_from_frame(const flipaa_frame *fr, fa_stats_file *f)
{
	memset(f, 0, sizeof *f);
	f->width = fr->width;
	f->height = fr->height;
	f->primary = fr->cfg.primary;
	f->transmit = fr->cfg.use_transmit ? 1 : 0;
	f->gamma = fr->cfg.gamma;
	f->scale = fr->cfg.threshold_scale;
	f->floor = fr->cfg.threshold_floor;
	f->cap = fr->cfg.threshold_cap;
}

/* Files are written to path.part and renamed when whole, so that a reader
 * never sees half a file.  part_open gives the open file and *tmp (free it
 * with part_close, which also closes, renames or removes). */
static FILE *part_open(const char *path, const char *what, char **tmp, flipaa_status *st,
                       char *msg, size_t msg_size)
{
	size_t n = strlen(path) + 16;
	FILE *fp;
	*tmp = (char *)malloc(n);
	if (!*tmp) {
		*st = say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
		return NULL;
	}
	snprintf(*tmp, n, "%s.part", path);
	fp = fopen(*tmp, "wb");
	if (!fp) {
		*st = say(msg, msg_size, FLIPAA_ERROR_IO, "cannot write %s '%s': %s", what, *tmp, strerror(errno));
		free(*tmp);
		*tmp = NULL;
	}
	return fp;
}

static flipaa_status part_close(FILE *fp, char *tmp, const char *path, const char *what, int ok,
                                char *msg, size_t msg_size)
{
	flipaa_status st = FLIPAA_OK;
	ok = (fclose(fp) == 0) && ok;
	if (!ok || rename(tmp, path) != 0) {
		st = say(msg, msg_size, FLIPAA_ERROR_IO, "cannot write %s '%s': %s", what, path, strerror(errno));
		remove(tmp);
	}
	free(tmp);
	return st;
}

static flipaa_status write_file(const char *path, const fa_text *t, char *msg, size_t msg_size)
{
	static const char what[] = "presample statistics file";
	flipaa_status st;
	char *tmp;
	FILE *fp = part_open(path, what, &tmp, &st, msg, msg_size);
	if (!fp)
		return st;
	return part_close(fp, tmp, path, what, fwrite(t->p, 1, t->n, fp) == t->n, msg, msg_size);
}

/* ---- reading ------------------------------------------------------------ */
static int parse_int(const char *s, const char **end, long long lo, long long hi, long long *v)
{
	char *e;
	if (*s < '0' || *s > '9')
		return 0;
	errno = 0;
	*v = strtoll(s, &e, 10);
	if (errno || *v < lo || *v > hi)
		return 0;
	*end = e;
	return 1;
}

static int parse_u64(const char *s, const char **end, uint64_t *v)
{
	char *e;
	if (*s < '0' || *s > '9')
		return 0;
	errno = 0;
	*v = strtoull(s, &e, 10);
	if (errno)
		return 0;
	*end = e;
	return 1;
}

/* The next line of buf at *pos, without its newline; 0 at the end. */
static int next_line(const char *buf, size_t len, size_t *pos, const char **line, size_t *n)
{
	const char *nl;
	if (*pos >= len)
		return 0;
	*line = buf + *pos;
	nl = (const char *)memchr(*line, '\n', len - *pos);
	if (!nl)
		return 0;
	*n = (size_t)(nl - *line);
	*pos += *n + 1;
	return 1;
}

/* "KEY value": the value after the key and one space, or NULL. */
static const char *after_key(const char *line, size_t n, const char *key)
{
	size_t k = strlen(key);
	if (n < k + 1 || memcmp(line, key, k) != 0 || line[k] != ' ')
		return NULL;
	return line + k + 1;
}

static int name_index(const char *v, size_t n, const char *const *names, int count)
{
	int i;
	for (i = 0; i < count; i++)
		if (strlen(names[i]) == n && memcmp(v, names[i], n) == 0)
			return i;
	return -1;
}

static int rects_overlap(const flipaa_rect *a, const flipaa_rect *b)
{
	return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 && b->y0 < a->y1;
}

/* Read and validate a file; on success f->win is allocated (free it). */
static flipaa_status read_stats(const char *path, fa_stats_file *f, char *msg, size_t msg_size)
{
	FILE *fp;
	char *buf = NULL, *body;
	size_t len = 0, pos = 0, n, cap = FA_STATS_MAX_BYTES + 1;
	const char *line, *v, *e;
	long long a[4];
	int w, pairs;
	flipaa_status st = FLIPAA_ERROR_STATS;
	fa_text again;
	char *rsn = NULL;   /* the reason a file is malformed */

	memset(f, 0, sizeof *f);
	if (!path)
		return say(msg, msg_size, FLIPAA_ERROR_NULL, "no presample statistics file given");
	fp = fopen(path, "rb");
	if (!fp)
		return say(msg, msg_size, FLIPAA_ERROR_IO, "cannot open presample statistics file '%s': %s",
		           path, strerror(errno));
	buf = (char *)malloc(cap);
	if (!buf) {
		fclose(fp);
		return say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
	}
	len = fread(buf, 1, cap, fp);
	if (ferror(fp)) {
		fclose(fp);
		free(buf);
		return say(msg, msg_size, FLIPAA_ERROR_IO, "cannot read presample statistics file '%s'", path);
	}
	fclose(fp);
	if (len > FA_STATS_MAX_BYTES) {
		free(buf);
		return say(msg, msg_size, FLIPAA_ERROR_STATS,
		           "'%s' is not a presample statistics file (larger than %zu bytes)", path, FA_STATS_MAX_BYTES);
	}
	body = buf;

#define BAD(...) do { rsn = (char *)malloc(512); if (rsn) snprintf(rsn, 512, __VA_ARGS__); goto bad; } while (0)
	if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, FA_STATS_MAGIC)))
		BAD("not a presample statistics file (no '%s' line)", FA_STATS_MAGIC);
	if (!parse_int(v, &e, 0, 1000000, &a[0]) || e != line + n)
		BAD("bad format version line");
	if (a[0] != FLIPAA_STATS_VERSION)
		BAD("format version %lld, this libflipaa reads version %d", a[0], FLIPAA_STATS_VERSION);
	if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, "image")) ||
	    !parse_int(v, &e, 1, FLIPAA_MAX_DIM, &a[0]) || *e != ' ' ||
	    !parse_int(e + 1, &e, 1, FLIPAA_MAX_DIM, &a[1]) || e != line + n)
		BAD("bad 'image W H' line (1..%d each)", FLIPAA_MAX_DIM);
	f->width = (int)a[0];
	f->height = (int)a[1];
	if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, "primary")) ||
	    (w = name_index(v, (size_t)(line + n - v), primary_names, FA_PRIMARY_NAMES)) < 0)
		BAD("bad 'primary' line (fliptri, flipquad or corners)");
	f->primary = (flipaa_primary)w;
	if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, "transmit")) ||
	    !parse_int(v, &e, 0, 1, &a[0]) || e != line + n)
		BAD("bad 'transmit' line (0 or 1)");
	f->transmit = (int)a[0];
	{
		static const char *const keys[4] = { "gamma", "scale", "floor", "cap" };
		double *dst[4];
		int k;
		dst[0] = &f->gamma; dst[1] = &f->scale; dst[2] = &f->floor; dst[3] = &f->cap;
		for (k = 0; k < 4; k++) {
			char *fe;
			if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, keys[k])) ||
			    v[0] != '0' || v[1] != 'x')
				BAD("bad '%s' line (a hexadecimal float)", keys[k]);
			*dst[k] = strtod(v, &fe);
			if (fe != line + n)
				BAD("bad '%s' line (a hexadecimal float)", keys[k]);
		}
	}
	if (!next_line(body, len, &pos, &line, &n) || !after_key(line, n, "tag"))
		BAD("bad 'tag' line");
	if (n - 4 > FLIPAA_STATS_TAG_MAX)
		BAD("tag longer than %d bytes", FLIPAA_STATS_TAG_MAX);
	memcpy(f->tag, line + 4, n - 4);
	f->tag[n - 4] = 0;
	if (!tag_valid(f->tag))
		BAD("tag holds control characters");
	if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, "windows")) ||
	    !parse_int(v, &e, 1, FLIPAA_STATS_MAX_WINDOWS, &a[0]) || e != line + n)
		BAD("bad 'windows N' line (1..%d)", FLIPAA_STATS_MAX_WINDOWS);
	f->nwin = (int)a[0];
	f->win = (fa_stats_window *)calloc((size_t)f->nwin, sizeof *f->win);
	if (!f->win) {
		st = say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
		goto out;
	}
	pairs = fa_primary_pairs(f->primary);
	for (w = 0; w < f->nwin; w++) {
		fa_stats_window *sw = &f->win[w];
		uint64_t area, maxdiff;
		int k;
		if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, "window")))
			BAD("window %d of %d missing (file cut short?)", w + 1, f->nwin);
		e = v - 1;
		for (k = 0; k < 4; k++)
			if (*e != ' ' || !parse_int(e + 1, &e, 0, FLIPAA_MAX_DIM, &a[k]))
				BAD("bad line for window %d ('window X0 Y0 X1 Y1 SUM COUNT')", w + 1);
		if (*e != ' ' || !parse_u64(e + 1, &e, &sw->sum) || *e != ' ' || !parse_u64(e + 1, &e, &sw->count) ||
		    e != line + n)
			BAD("bad line for window %d ('window X0 Y0 X1 Y1 SUM COUNT')", w + 1);
		sw->r.x0 = (int)a[0]; sw->r.y0 = (int)a[1]; sw->r.x1 = (int)a[2]; sw->r.y1 = (int)a[3];
		if (sw->r.x0 >= sw->r.x1 || sw->r.y0 >= sw->r.y1 || sw->r.x1 > f->width || sw->r.y1 > f->height)
			BAD("window %d (%d,%d)-(%d,%d) is empty or outside the %dx%d image", w + 1,
			    sw->r.x0, sw->r.y0, sw->r.x1, sw->r.y1, f->width, f->height);
		area = (uint64_t)(sw->r.x1 - sw->r.x0) * (uint64_t)(sw->r.y1 - sw->r.y0);
		/* a pair differs by at most 4 channels of FA_ENC_ONE */
		maxdiff = 4ull * FA_ENC_ONE;
		if (sw->count > area * (uint64_t)pairs || sw->count % (uint64_t)pairs != 0 || sw->sum > sw->count * maxdiff)
			BAD("window %d: %" PRIu64 " pairs summing to %" PRIu64 " cannot come from %" PRIu64 " pixels",
			    w + 1, sw->count, sw->sum, area);
		for (k = 0; k < w; k++)
			if (rects_overlap(&sw->r, &f->win[k].r))
				BAD("windows %d and %d overlap", k + 1, w + 1);
	}
	if (!next_line(body, len, &pos, &line, &n) || !(v = after_key(line, n, "check")) || pos != len)
		BAD("no 'check' line at the end (file cut short or extended?)");
	/* the canonical form: every field is what writing it gives, and the
	 * check sum matches (this also catches a changed digit) */
	if (!serialise(f, &again)) {
		st = say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
		goto out;
	}
	if (again.n != len || memcmp(again.p, body, len) != 0) {
		size_t cut = (size_t)(v - body);
		int same_body = again.n >= cut && memcmp(again.p, body, cut) == 0;
		free(again.p);
		if (same_body)
			BAD("check sum does not match the contents (the file was changed or damaged)");
		BAD("numbers not in the form this format writes them");
	}
	free(again.p);
	st = FLIPAA_OK;
	goto out;
bad:
	st = say(msg, msg_size, FLIPAA_ERROR_STATS, "presample statistics file '%s': %s", path,
	         rsn ? rsn : "malformed");
	free(rsn);
#undef BAD
out:
	free(buf);
	if (st != FLIPAA_OK) {
		free(f->win);
		f->win = NULL;
	}
	return st;
}

static void describe_double(char *buf, size_t n, double v)
{
	snprintf(buf, n, "%.17g", v);
}

/* The first setting in which two headers differ, or 0. */
static int header_differs(const fa_stats_file *a, const fa_stats_file *b, char *what, size_t n)
{
	char x[40], y[40];
	if (a->width != b->width || a->height != b->height) {
		snprintf(what, n, "image size %dx%d against %dx%d", a->width, a->height, b->width, b->height);
		return 1;
	}
	if (a->primary != b->primary) {
		snprintf(what, n, "primary pattern %s against %s (another preset)", primary_names[a->primary],
		         primary_names[b->primary]);
		return 1;
	}
	if (a->transmit != b->transmit) {
		snprintf(what, n, "transmit %d against %d (Output_Alpha)", a->transmit, b->transmit);
		return 1;
	}
#define DIFF(field, label) \
	if (a->field != b->field) { \
		describe_double(x, sizeof x, a->field); \
		describe_double(y, sizeof y, b->field); \
		snprintf(what, n, label " %s against %s", x, y); \
		return 1; \
	}
	DIFF(gamma, "detection gamma")
	DIFF(scale, "threshold scale (another preset)")
	DIFF(floor, "threshold floor (another preset)")
	DIFF(cap, "threshold cap (+A)")
#undef DIFF
	if (strcmp(a->tag, b->tag) != 0) {
		snprintf(what, n, "tag '%s' against '%s' (another scene or frame)", a->tag, b->tag);
		return 1;
	}
	return 0;
}

/* ---- public ------------------------------------------------------------- */
flipaa_status flipaa_stats_save(const flipaa_frame *frame, const char *tag, const char *path,
                                char *msg, size_t msg_size)
{
	fa_stats_file f;
	fa_stats_window w;
	fa_text t;
	flipaa_status st;
	if (!frame || !path)
		return say(msg, msg_size, FLIPAA_ERROR_NULL, "no frame or file name");
	if (!tag)
		tag = "";
	if (frame->cfg.flags & FLIPAA_FLAG_TEXTURE_GRADIENT)
		return say(msg, msg_size, FLIPAA_ERROR_OPTION,
		           "presample statistics files do not describe texture-aware gradients");
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || !frame->presample_done)
		return say(msg, msg_size, FLIPAA_ERROR_STATE,
		           "presample statistics exist only after the presample pass of the frame threshold mode");
	if (!tag_valid(tag))
		return say(msg, msg_size, FLIPAA_ERROR_STATS, "tag longer than %d bytes or holding control characters",
		           FLIPAA_STATS_TAG_MAX);
	header_from_frame(frame, &f);
	strcpy(f.tag, tag);
	w.r = frame->win;
	w.sum = atomic_load(&((flipaa_frame *)frame)->grad_sum);
	w.count = atomic_load(&((flipaa_frame *)frame)->grad_count);
	f.nwin = 1;
	f.win = &w;
	if (!serialise(&f, &t))
		return say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
	st = write_file(path, &t, msg, msg_size);
	free(t.p);
	return st;
}

flipaa_status flipaa_stats_merge(const char *const *paths, int npaths, const char *out_path,
                                 char *msg, size_t msg_size)
{
	fa_stats_file all, one;
	fa_text t;
	flipaa_status st = FLIPAA_OK;
	int i, w, k, total = 0;
	if (!paths || !out_path)
		return say(msg, msg_size, FLIPAA_ERROR_NULL, "no input or output file name");
	if (npaths < 1)
		return say(msg, msg_size, FLIPAA_ERROR_STATS, "no presample statistics files to merge");
	memset(&all, 0, sizeof all);
	for (i = 0; i < npaths; i++) {
		st = read_stats(paths[i], &one, msg, msg_size);
		if (st != FLIPAA_OK)
			goto out;
		if (i == 0) {
			all = one;
			all.win = NULL;
			all.nwin = 0;
		} else {
			char what[700];
			if (header_differs(&all, &one, what, sizeof what)) {
				st = say(msg, msg_size, FLIPAA_ERROR_STATS, "'%s' and '%s' are not of the same frame: %s",
				         paths[0], paths[i], what);
				free(one.win);
				goto out;
			}
		}
		if (total + one.nwin > FLIPAA_STATS_MAX_WINDOWS) {
			st = say(msg, msg_size, FLIPAA_ERROR_STATS, "more than %d windows", FLIPAA_STATS_MAX_WINDOWS);
			free(one.win);
			goto out;
		}
		{
			fa_stats_window *nw = (fa_stats_window *)realloc(all.win, (size_t)(total + one.nwin) * sizeof *nw);
			if (!nw) {
				free(one.win);
				st = say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
				goto out;
			}
			all.win = nw;
		}
		for (w = 0; w < one.nwin; w++) {
			for (k = 0; k < total; k++)
				if (rects_overlap(&one.win[w].r, &all.win[k].r)) {
					st = say(msg, msg_size, FLIPAA_ERROR_STATS,
					         "'%s' has window (%d,%d)-(%d,%d), which overlaps one of an earlier file "
					         "(the same strip given twice?)", paths[i], one.win[w].r.x0, one.win[w].r.y0,
					         one.win[w].r.x1, one.win[w].r.y1);
					free(one.win);
					goto out;
				}
			all.win[total++] = one.win[w];
		}
		all.nwin = total;
		free(one.win);
	}
	if (!serialise(&all, &t)) {
		st = say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
		goto out;
	}
	if (strcmp(out_path, "-") == 0) {
		if (fwrite(t.p, 1, t.n, stdout) != t.n || fflush(stdout) != 0)
			st = say(msg, msg_size, FLIPAA_ERROR_IO, "cannot write to standard output");
	} else {
		st = write_file(out_path, &t, msg, msg_size);
	}
	free(t.p);
out:
	free(all.win);
	return st;
}

flipaa_status flipaa_frame_finish_presample_stats(flipaa_frame *frame, const char *tag, const char *path,
                                                  char *msg, size_t msg_size)
{
	fa_stats_file f, mine;
	flipaa_rect box;
	uint64_t sum = 0, count = 0, area = 0, in_sum = 0, in_count = 0, in_area = 0, own_sum, own_count;
	const flipaa_rect *win;
	char what[700];
	flipaa_status st;
	int w;
	if (!frame)
		return say(msg, msg_size, FLIPAA_ERROR_NULL, "no frame");
	if (!tag)
		tag = "";
	if (frame->cfg.flags & FLIPAA_FLAG_TEXTURE_GRADIENT)
		return say(msg, msg_size, FLIPAA_ERROR_OPTION,
		           "presample statistics files do not describe texture-aware gradients");
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || frame->presample_done)
		return say(msg, msg_size, FLIPAA_ERROR_STATE,
		           "the threshold from presample statistics replaces the end of the frame mode's presample pass");
	st = read_stats(path, &f, msg, msg_size);
	if (st != FLIPAA_OK)
		return st;
	header_from_frame(frame, &mine);
	if (!tag_valid(tag) || strlen(tag) > FLIPAA_STATS_TAG_MAX) {
		st = say(msg, msg_size, FLIPAA_ERROR_STATS, "tag longer than %d bytes or holding control characters",
		         FLIPAA_STATS_TAG_MAX);
		goto out;
	}
	strcpy(mine.tag, tag);
	if (header_differs(&f, &mine, what, sizeof what)) {
		st = say(msg, msg_size, FLIPAA_ERROR_STATS, "presample statistics file '%s' is not of this frame: "
		         "file against render: %s", path, what);
		goto out;
	}
	/* the windows must tile one rectangle: they are disjoint (read_stats),
	 * so their areas add up to that of their bounding box exactly then */
	win = &frame->win;
	box = f.win[0].r;
	for (w = 0; w < f.nwin; w++) {
		const flipaa_rect *r = &f.win[w].r;
		uint64_t a = (uint64_t)(r->x1 - r->x0) * (uint64_t)(r->y1 - r->y0);
		if (r->x0 < box.x0) box.x0 = r->x0;
		if (r->y0 < box.y0) box.y0 = r->y0;
		if (r->x1 > box.x1) box.x1 = r->x1;
		if (r->y1 > box.y1) box.y1 = r->y1;
		sum += f.win[w].sum;
		count += f.win[w].count;
		area += a;
		if (r->x0 >= win->x0 && r->y0 >= win->y0 && r->x1 <= win->x1 && r->y1 <= win->y1) {
			in_sum += f.win[w].sum;
			in_count += f.win[w].count;
			in_area += a;
		}
	}
	if (area != (uint64_t)(box.x1 - box.x0) * (uint64_t)(box.y1 - box.y0)) {
		st = say(msg, msg_size, FLIPAA_ERROR_STATS, "presample statistics file '%s': its %d windows leave holes "
		         "in (%d,%d)-(%d,%d) (a strip's file missing from the merge?)", path, f.nwin,
		         box.x0, box.y0, box.x1, box.y1);
		goto out;
	}
	if (win->x0 < box.x0 || win->y0 < box.y0 || win->x1 > box.x1 || win->y1 > box.y1) {
		st = say(msg, msg_size, FLIPAA_ERROR_STATS, "presample statistics file '%s' covers (%d,%d)-(%d,%d), "
		         "not all of this render's window (%d,%d)-(%d,%d)", path, box.x0, box.y0, box.x1, box.y1,
		         win->x0, win->y0, win->x1, win->y1);
		goto out;
	}
	if ((frame->cfg.flags & FLIPAA_FLAG_BLOCK2X2) &&
	    (((win->x0 & 1) && win->x0 != box.x0) || ((win->y0 & 1) && win->y0 != box.y0) ||
	     ((win->x1 & 1) && win->x1 != box.x1) || ((win->y1 & 1) && win->y1 != box.y1))) {
		st = say(msg, msg_size, FLIPAA_ERROR_STATS, "window (%d,%d)-(%d,%d) cuts 2x2 pixel blocks: a piece of "
		         "(%d,%d)-(%d,%d) must start and end on even rows and columns (or its edges) to decide "
		         "like the whole", win->x0, win->y0, win->x1, win->y1, box.x0, box.y0, box.x1, box.y1);
		goto out;
	}
	frame->totals_given = 1;
	frame->given_sum = sum;
	frame->given_count = count;
	st = flipaa_frame_finish_presample(frame);
	frame->totals_given = 0;
	if (st != FLIPAA_OK) {
		say(msg, msg_size, st, "%s", flipaa_status_string(st));
		goto out;
	}
	/* the windows of the file inside this one must give what this
	 * presample measured: otherwise the file is of another scene */
	own_sum = atomic_load(&frame->grad_sum);
	own_count = atomic_load(&frame->grad_count);
	if (in_area == (uint64_t)(win->x1 - win->x0) * (uint64_t)(win->y1 - win->y0) &&
	    (in_sum != own_sum || in_count != own_count)) {
		frame->presample_done = 0;
		frame->threshold_known = 0;
		st = say(msg, msg_size, FLIPAA_ERROR_STATS, "presample statistics file '%s' says window (%d,%d)-(%d,%d) "
		         "has %" PRIu64 " pairs summing to %" PRIu64 ", this render measured %" PRIu64 " summing to %"
		         PRIu64 " (another scene, frame or POV-Ray build?)", path, win->x0, win->y0, win->x1, win->y1,
		         in_count, in_sum, own_count, own_sum);
	}
out:
	free(f.win);
	return st;
}

/* ---- the samples of a presample pass ------------------------------------ */
/* A presample-only run keeps its window's primary samples in a file and the
 * render of the same window reads them instead of tracing them again.  The
 * file is the frame store's samples in order (FA_SAMPLES_RECORD bytes each:
 * the linear r, g, b and transmit, native byte order) after a text header
 * naming what the
 * encoded colours and the store's layout depend on:
 *
 *     flipaa-presample-samples 1
 *     image W H
 *     window X0 Y0 X1 Y1
 *     primary fliptri|flipquad|corners
 *     transmit 0|1
 *     gamma G
 *     tag TEXT
 *     layout rows                        (every class in image rows)
 *     records N 16 little|big
 *     <N records>
 *     check HHHHHHHHHHHHHHHH            (FNV-1a 64 of everything before it)
 */
#define FA_SAMPLES_MAGIC "flipaa-presample-samples"
/* a record of the file: r, g, b and transmit (the store keeps transmit
 * apart, and only when some sample's is not 0) */
#define FA_SAMPLES_RECORD 16
/* records composed or split per step of writing or reading */
#define FA_SAMPLES_CHUNK 1024

static int little_endian(void)
{
	const uint16_t one = 1;
	return *(const unsigned char *)&one == 1;
}

static int samples_header(const flipaa_frame *fr, const char *tag, fa_text *t)
{
	memset(t, 0, sizeof *t);
	text_printf(t, "%s %d\n", FA_SAMPLES_MAGIC, FLIPAA_STATS_VERSION);
	text_printf(t, "image %d %d\n", fr->width, fr->height);
	text_printf(t, "window %d %d %d %d\n", fr->win.x0, fr->win.y0, fr->win.x1, fr->win.y1);
	text_printf(t, "primary %s\n", primary_names[fr->cfg.primary]);
	text_printf(t, "transmit %d\n", fr->cfg.use_transmit ? 1 : 0);
	text_printf(t, "gamma %a\n", fr->cfg.gamma);
	text_printf(t, "tag %s\n", tag);
	text_printf(t, "layout rows\n");
	text_printf(t, "records %zu %d %s\n", fr->store.count, FA_SAMPLES_RECORD, little_endian() ? "little" : "big");
	if (t->failed) {
		free(t->p);
		t->p = NULL;
		return 0;
	}
	return 1;
}

static uint64_t fnv1a64_more(uint64_t h, const void *p, size_t n)
{
	const unsigned char *c = (const unsigned char *)p;
	size_t i;
	for (i = 0; i < n; i++) {
		h ^= c[i];
		h *= 0x100000001b3ull;
	}
	return h;
}

flipaa_status flipaa_samples_save(const flipaa_frame *frame, const char *tag, const char *path,
                                  char *msg, size_t msg_size)
{
	static const char what[] = "presample samples file";
	fa_text t;
	FILE *fp;
	char *tmp;
	size_t bytes, i, n = 0;
	uint64_t h;
	flipaa_status st;
	int ok;
	_Static_assert(sizeof(float[4]) == FA_SAMPLES_RECORD, "a record is r, g, b, transmit");
	if (!frame || !path)
		return say(msg, msg_size, FLIPAA_ERROR_NULL, "no frame or file name");
	if (!tag)
		tag = "";
	if (fa_signals_on(&frame->cfg))
		return say(msg, msg_size, FLIPAA_ERROR_OPTION,
		           "presample samples files hold no first-hit signals (object edges, texture gradient)");
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || !frame->store.s)
		return say(msg, msg_size, FLIPAA_ERROR_STATE, "presample samples exist only in the frame threshold mode");
	if (!tag_valid(tag))
		return say(msg, msg_size, FLIPAA_ERROR_STATS, "tag longer than %d bytes or holding control characters",
		           FLIPAA_STATS_TAG_MAX);
	if (!samples_header(frame, tag, &t))
		return say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
	fp = part_open(path, what, &tmp, &st, msg, msg_size);
	if (!fp) {
		free(t.p);
		return st;
	}
	h = fnv1a64(t.p, t.n);
	ok = fwrite(t.p, 1, t.n, fp) == t.n;
	for (i = 0; ok && i < frame->store.count; i += n) {
		float rec[FA_SAMPLES_CHUNK][4];
		size_t r;
		n = frame->store.count - i < FA_SAMPLES_CHUNK ? frame->store.count - i : FA_SAMPLES_CHUNK;
		for (r = 0; r < n; r++) {
			memcpy(rec[r], frame->store.s[i + r].c, sizeof frame->store.s[i + r].c);
			rec[r][3] = fa_store_t(&frame->store, i + r);
		}
		bytes = n * sizeof rec[0];
		h = fnv1a64_more(h, rec, bytes);
		ok = fwrite(rec, 1, bytes, fp) == bytes;
	}
	ok = ok && fprintf(fp, "check %016" PRIx64 "\n", h) > 0;
	free(t.p);
	return part_close(fp, tmp, path, what, ok, msg, msg_size);
}

flipaa_status flipaa_samples_load(flipaa_frame *frame, const char *tag, const char *path,
                                  char *msg, size_t msg_size)
{
	fa_text t;
	FILE *fp;
	char *head = NULL, check[64];
	size_t bytes, got, i = 0, n = 0;
	uint64_t h;
	flipaa_status st = FLIPAA_OK;
	if (!frame || !path)
		return say(msg, msg_size, FLIPAA_ERROR_NULL, "no frame or file name");
	if (!tag)
		tag = "";
	if (fa_signals_on(&frame->cfg))
		return say(msg, msg_size, FLIPAA_ERROR_OPTION,
		           "presample samples files hold no first-hit signals (object edges, texture gradient)");
	if (frame->cfg.threshold_mode != FLIPAA_THRESHOLD_FRAME || frame->presample_done)
		return say(msg, msg_size, FLIPAA_ERROR_STATE,
		           "presample samples replace the presample pass of the frame threshold mode");
	if (!tag_valid(tag))
		return say(msg, msg_size, FLIPAA_ERROR_STATS, "tag longer than %d bytes or holding control characters",
		           FLIPAA_STATS_TAG_MAX);
	if (!samples_header(frame, tag, &t))
		return say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
	fp = fopen(path, "rb");
	if (!fp) {
		st = say(msg, msg_size, FLIPAA_ERROR_IO, "cannot open presample samples file '%s': %s", path,
		         strerror(errno));
		goto out;
	}
	head = (char *)malloc(t.n + 1);
	if (!head) {
		st = say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
		goto out;
	}
	got = fread(head, 1, t.n, fp);
	if (got != t.n || memcmp(head, t.p, t.n) != 0) {
		/* name the first line that differs */
		size_t i = 0, ls = 0;
		const char *nl;
		while (i < got && i < t.n && head[i] == t.p[i]) {
			if (head[i] == '\n')
				ls = i + 1;
			i++;
		}
		nl = (const char *)memchr(t.p + ls, '\n', t.n - ls);
		if (got < 24 || memcmp(head, FA_SAMPLES_MAGIC, strlen(FA_SAMPLES_MAGIC)) != 0)
			st = say(msg, msg_size, FLIPAA_ERROR_STATS, "'%s' is not a presample samples file", path);
		else
			st = say(msg, msg_size, FLIPAA_ERROR_STATS, "presample samples file '%s' is not of this render: "
			         "this render expects '%.*s' there", path, (int)(nl ? nl - (t.p + ls) : 0), t.p + ls);
		goto out;
	}
	h = fnv1a64(t.p, t.n);
	for (i = 0; i < frame->store.count; i += n) {
		float rec[FA_SAMPLES_CHUNK][4];
		size_t r;
		n = frame->store.count - i < FA_SAMPLES_CHUNK ? frame->store.count - i : FA_SAMPLES_CHUNK;
		bytes = n * sizeof rec[0];
		if (fread(rec, 1, bytes, fp) != bytes)
			break;
		h = fnv1a64_more(h, rec, bytes);
		for (r = 0; r < n; r++) {
			float *ta = (float *)fa_store_tarray(&frame->store);
			memcpy(frame->store.s[i + r].c, rec[r], sizeof frame->store.s[i + r].c);
			if (fa_nonfinite(rec[r][0], rec[r][1], rec[r][2], rec[r][3]))
				fa_store_saw_nonfinite(&frame->store);
			if (!ta && fa_bits_of(rec[r][3]) != 0 && !(ta = fa_store_need_t(&frame->cfg, &frame->store))) {
				st = say(msg, msg_size, FLIPAA_ERROR_NOMEM, "out of memory");
				goto out;
			}
			if (ta)
				ta[i + r] = rec[r][3];
		}
	}
	if (i < frame->store.count || !fgets(check, sizeof check, fp) || fgetc(fp) != EOF) {
		st = say(msg, msg_size, FLIPAA_ERROR_STATS, "presample samples file '%s' is cut short or too long", path);
		goto out;
	}
	{
		char want[64];
		snprintf(want, sizeof want, "check %016" PRIx64 "\n", h);
		if (strcmp(check, want) != 0)
			st = say(msg, msg_size, FLIPAA_ERROR_STATS,
			         "presample samples file '%s': check sum does not match (the file was changed or damaged)", path);
	}
out:
	if (st != FLIPAA_OK && frame->store.s) {
		float *ta = (float *)fa_store_tarray(&frame->store);
		memset(frame->store.s, 0, frame->store.count * sizeof(fa_stored));
		if (ta)
			memset(ta, 0, frame->store.count * sizeof *ta);
	}
	if (fp)
		fclose(fp);
	free(head);
	free(t.p);
	return st;
}
