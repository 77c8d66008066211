/*
 * flipaa-stats - combine and check presample statistics files (the
 * hand-off of a frame rendered in pieces, see flipaa.h).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa.h"

#include <stdio.h>
#include <string.h>

static int usage(FILE *to)
{
	fprintf(to,
	        "usage: flipaa-stats merge -o OUT FILE...   combine the files of one frame's windows\n"
	        "       flipaa-stats check FILE...          validate the files (same frame, no overlap)\n"
	        "                                           and print them combined\n");
	return to == stdout ? 0 : 2;
}

int main(int argc, char **argv)
{
	char msg[1024];
	const char *out;
	int first;
	flipaa_status st;
	if (argc >= 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0))
		return usage(stdout);
	if (argc >= 5 && strcmp(argv[1], "merge") == 0 && strcmp(argv[2], "-o") == 0) {
		out = argv[3];
		first = 4;
	} else if (argc >= 3 && strcmp(argv[1], "check") == 0) {
		out = "-";
		first = 2;
	} else {
		return usage(stderr);
	}
	msg[0] = 0;
	st = flipaa_stats_merge((const char *const *)(argv + first), argc - first, out, msg, sizeof msg);
	if (st != FLIPAA_OK) {
		fprintf(stderr, "flipaa-stats: %s\n", msg[0] ? msg : flipaa_status_string(st));
		return 1;
	}
	return 0;
}
