/*
 * scratch.c - per-call scratch: one allocation, laid out in one place for
 * every caller (a tile call, the end of the presample pass).
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * One allocation per call keeps the allocator's failure points few and
 * countable (the tests inject failures through cfg->allocator).  Every
 * buffer starts on a 16-byte boundary.
 */
#include "flipaa_impl.h"

#include <string.h>

enum {
	PART_ROW_E, PART_ROW_BAD, PART_ROW_GMAX, PART_ROW_GSUM, PART_DECISION,
	PART_PRIM_COLOUR, PART_REFINED_SUM, PART_COUNT, PART_PRIM_WEIGHT, PART_SAMPLES,
	PART_OUT, PART_COUNTS, PART_ROW_SIG, PART_AUX, PART_ROW_SBAD, PART_ROW_IDX, PART_ROW_IDX_PREV,
	PART_RESOLVE_IDX, PART_MEMO, PART_SAMPLES_T, PARTS
};

flipaa_status fa_scratch_alloc(const flipaa_config *cfg, const fa_scratch_size *size, fa_scratch *sc)
{
	/* elements and element size of each part; the signals' parts only
	 * when the frame asks for them */
	const size_t sig = fa_signals_on(cfg) ? 1 : 0;
	const size_t count[PARTS] = {
		16 * size->row, size->row, size->row, size->row, size->decide,
		4 * FA_CH * size->resolve, FA_CH * size->resolve, size->resolve, size->resolve,
		size->samples ? size->samples + 1 : 0, 5 * size->tile, size->tile, sig * size->row, sig * size->samples, 4 * size->row, 4 * size->row,
		4 * size->row, 4 * size->resolve, size->memo, size->samples
	};
	const size_t elem[PARTS] = {
		sizeof(uint16_t), 1, sizeof(uint32_t), sizeof(uint32_t), 1,
		sizeof(float), sizeof(float), sizeof(float), sizeof(float), sizeof(fa_stored),
		sizeof(float), 1, 1, sizeof(fa_aux), 1, sizeof(size_t), sizeof(size_t), sizeof(size_t),
		sizeof(fa_memo_entry), sizeof(float)
	};
	size_t offset[PARTS], total = 0;
	int q;
	for (q = 0; q < PARTS; q++) {
		size_t bytes;
		if (!fa_mul_size(count[q], elem[q], &bytes) || bytes > SIZE_MAX - 16 - total)
			return FLIPAA_ERROR_NOMEM;
		offset[q] = total;
		total += (bytes + 15) & ~(size_t)15;
	}
	sc->mem = (unsigned char *)fa_alloc(cfg, total);
	if (!sc->mem)
		return FLIPAA_ERROR_NOMEM;
#define FA_PART(type, q) (count[q] ? (type)(void *)(sc->mem + offset[q]) : NULL)
	sc->rb.n = (int)size->row;
	sc->rb.e = FA_PART(uint16_t *, PART_ROW_E);
	sc->rb.bad = FA_PART(uint8_t *, PART_ROW_BAD);
	sc->rb.gmax = FA_PART(uint32_t *, PART_ROW_GMAX);
	sc->rb.gsum = FA_PART(uint32_t *, PART_ROW_GSUM);
	sc->decision = FA_PART(uint8_t *, PART_DECISION);
	sc->prim_colour = FA_PART(float *, PART_PRIM_COLOUR);
	sc->refined_sum = FA_PART(float *, PART_REFINED_SUM);
	sc->count = FA_PART(float *, PART_COUNT);
	sc->prim_weight = FA_PART(float *, PART_PRIM_WEIGHT);
	sc->samples = FA_PART(fa_stored *, PART_SAMPLES);
	sc->out = FA_PART(float *, PART_OUT);
	sc->counts = FA_PART(uint8_t *, PART_COUNTS);
	sc->rb.sig = FA_PART(uint8_t *, PART_ROW_SIG);
	sc->aux = FA_PART(fa_aux *, PART_AUX);
	sc->rb.sbad = FA_PART(uint8_t *, PART_ROW_SBAD);
	sc->rb.idx = FA_PART(size_t *, PART_ROW_IDX);
	sc->rb.idx_prev = FA_PART(size_t *, PART_ROW_IDX_PREV);
	sc->rb.prev_st = NULL;
	sc->rb.prev_x0 = 0;
	sc->rb.prev_n = 0;
	sc->rb.prev_k = 0;
	sc->prim_idx = FA_PART(size_t *, PART_RESOLVE_IDX);
	sc->memo = FA_PART(fa_memo_entry *, PART_MEMO);
	sc->samples_t = FA_PART(float *, PART_SAMPLES_T);
	sc->memo_mask = size->memo ? size->memo - 1 : 0;
	if (sc->memo)
		memset(sc->memo, 0xff, size->memo * sizeof *sc->memo);   /* every key SIZE_MAX */
#undef FA_PART
	return FLIPAA_OK;
}

void fa_scratch_free(const flipaa_config *cfg, fa_scratch *sc)
{
	fa_free(cfg, sc->mem);
	sc->mem = NULL;
}
