/*
 * replay.c - run a fuzz target over stored inputs without libFuzzer.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 *   replay_<target> [FILE|DIR]...
 *
 * With no argument it replays $srcdir/tests/fuzz/corpus/<target>/ (srcdir
 * defaults to "."), which is how `make check` runs it.  A violated invariant
 * aborts inside the target; an empty or missing corpus is a hard error (99),
 * so a test that silently replays nothing cannot pass.
 */
#include "fuzz_common.h"

#include <dirent.h>
#include <errno.h>
#include <sys/stat.h>

#ifndef FUZZ_TARGET_NAME
#error "FUZZ_TARGET_NAME must name the target"
#endif

static int replay_file(const char *path, long *count)
{
	FILE *fp = fopen(path, "rb");
	uint8_t *buf = NULL;
	size_t n = 0, cap = 0;
	if (!fp) {
		fprintf(stderr, "%s: %s\n", path, strerror(errno));
		return -1;
	}
	for (;;) {
		size_t got;
		if (n == cap) {
			uint8_t *nb;
			cap = cap ? 2 * cap : 4096;
			nb = (uint8_t *)realloc(buf, cap);
			if (!nb) {
				free(buf);
				fclose(fp);
				return -1;
			}
			buf = nb;
		}
		got = fread(buf + n, 1, cap - n, fp);
		n += got;
		if (got == 0)
			break;
	}
	fclose(fp);
	if (getenv("FUZZ_REPLAY_VERBOSE"))
		fprintf(stderr, "replay %s (%zu bytes)\n", path, n);
	LLVMFuzzerTestOneInput(buf, n);
	free(buf);
	(*count)++;
	return 0;
}

static int name_cmp(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static int replay_path(const char *path, long *count)
{
	struct stat sb;
	DIR *d;
	struct dirent *e;
	char **names = NULL;
	size_t n = 0, cap = 0, q;
	int rc = 0;
	if (stat(path, &sb) != 0) {
		fprintf(stderr, "%s: %s\n", path, strerror(errno));
		return -1;
	}
	if (!S_ISDIR(sb.st_mode))
		return replay_file(path, count);
	d = opendir(path);
	if (!d) {
		fprintf(stderr, "%s: %s\n", path, strerror(errno));
		return -1;
	}
	while ((e = readdir(d)) != NULL) {
		if (e->d_name[0] == '.')
			continue;
		if (n == cap) {
			char **nn;
			cap = cap ? 2 * cap : 64;
			nn = (char **)realloc(names, cap * sizeof *names);
			if (!nn) { rc = -1; break; }
			names = nn;
		}
		names[n] = (char *)malloc(strlen(path) + strlen(e->d_name) + 2);
		if (!names[n]) { rc = -1; break; }
		sprintf(names[n], "%s/%s", path, e->d_name);
		n++;
	}
	closedir(d);
	if (n)
		qsort(names, n, sizeof *names, name_cmp); /* a stable order for logs */
	for (q = 0; q < n; q++) {
		if (rc == 0 && replay_file(names[q], count) != 0)
			rc = -1;
		free(names[q]);
	}
	free(names);
	return rc;
}

int main(int argc, char **argv)
{
	long count = 0;
	int i;
	if (argc > 1) {
		for (i = 1; i < argc; i++)
			if (replay_path(argv[i], &count) != 0)
				return 99;
	} else {
		const char *srcdir = getenv("srcdir");
		char *dir;
		if (!srcdir || !*srcdir)
			srcdir = ".";
		dir = (char *)malloc(strlen(srcdir) + sizeof "/tests/fuzz/corpus/" + sizeof FUZZ_TARGET_NAME);
		if (!dir)
			return 99;
		sprintf(dir, "%s/tests/fuzz/corpus/%s", srcdir, FUZZ_TARGET_NAME);
		if (replay_path(dir, &count) != 0) {
			free(dir);
			return 99;
		}
		free(dir);
	}
	if (count == 0) {
		fprintf(stderr, "%s: no inputs replayed\n", FUZZ_TARGET_NAME);
		return 99;
	}
	printf("%s: %ld inputs replayed, all invariants held\n", FUZZ_TARGET_NAME, count);
	return 0;
}
