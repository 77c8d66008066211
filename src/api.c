/*
 * api.c - status strings, names (presets, threshold modes, ISAs), presets
 * and the validation of a configuration.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 */
#include "flipaa_impl.h"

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
	case FLIPAA_ERROR_RECT:      return "rectangle is empty, not inside the image/window, or over rows already rendered";
	case FLIPAA_ERROR_PRESET:    return "unknown preset";
	case FLIPAA_ERROR_THRESHOLD: return "threshold settings out of range (threshold, floor, cap, mean 0..4; scales >0..1000; primary weight 0..1; no NaN)";
	case FLIPAA_ERROR_GAMMA:     return "gamma must be 0.1..10";
	case FLIPAA_ERROR_JITTER:    return "jitter must be 0..1";
	case FLIPAA_ERROR_OPTION:    return "unknown pattern, refinement, mode, ISA, flag or allocator combination";
	case FLIPAA_ERROR_NOMEM:     return "out of memory";
	case FLIPAA_ERROR_STATE:     return "call out of order for the frame's threshold mode";
	case FLIPAA_ERROR_ABORTED:   return "aborted by the trace callback";
	case FLIPAA_ERROR_STRIDE:    return "output stride smaller than the tile";
	case FLIPAA_ERROR_ISA:       return "requested instruction set is not available";
	case FLIPAA_ERROR_IO:        return "a presample statistics file cannot be read or written";
	case FLIPAA_ERROR_STATS:     return "a presample statistics file is malformed or not of this frame";
	}
	return "unknown status";
}

/* ------------------------------------------------------------------------- */
/* Names: the one list of each                                               */
/* ------------------------------------------------------------------------- */
static const char *const preset_names[FLIPAA_PRESET_COUNT] = {
	"paper-tri", "paper-quad", "fast", "high", "tree", "fast-noise", "tree-noise", "corners",
	"corners-tree", "hybrid"
};
static const char *const threshold_mode_names[FLIPAA_THRESHOLD_MODE_COUNT] = {
	"frame", "previous", "fixed"
};
static const char *const isa_names[FLIPAA_ISA_COUNT] = {
	"auto", "scalar", "sse2", "sse41"
};

/* The index of name in names[0..count-1] into *index: FLIPAA_OK,
 * FLIPAA_ERROR_NULL, or `unknown` if it is not there. */
static flipaa_status find_name(const char *const *names, int count, const char *name,
                               const void *out, int *index, flipaa_status unknown)
{
	int i;
	if (!name || !out)
		return FLIPAA_ERROR_NULL;
	for (i = 0; i < count; i++) {
		if (strcmp(name, names[i]) == 0) {
			*index = i;
			return FLIPAA_OK;
		}
	}
	return unknown;
}

const char *flipaa_preset_name(flipaa_preset preset)
{
	return (unsigned)preset < FLIPAA_PRESET_COUNT ? preset_names[preset] : NULL;
}

const char *flipaa_threshold_mode_name(flipaa_threshold_mode mode)
{
	return (unsigned)mode < FLIPAA_THRESHOLD_MODE_COUNT ? threshold_mode_names[mode] : NULL;
}

const char *flipaa_isa_name(flipaa_isa isa)
{
	return (unsigned)isa < FLIPAA_ISA_COUNT ? isa_names[isa] : NULL;
}

flipaa_status flipaa_preset_from_name(const char *name, flipaa_preset *out)
{
	int i = 0;
	flipaa_status st = find_name(preset_names, FLIPAA_PRESET_COUNT, name, out, &i, FLIPAA_ERROR_PRESET);
	if (st == FLIPAA_OK)
		*out = (flipaa_preset)i;
	return st;
}

flipaa_status flipaa_threshold_mode_from_name(const char *name, flipaa_threshold_mode *out)
{
	int i = 0;
	flipaa_status st = find_name(threshold_mode_names, FLIPAA_THRESHOLD_MODE_COUNT, name, out, &i,
	                             FLIPAA_ERROR_OPTION);
	if (st == FLIPAA_OK)
		*out = (flipaa_threshold_mode)i;
	return st;
}

flipaa_status flipaa_isa_from_name(const char *name, flipaa_isa *out)
{
	int i = 0;
	flipaa_status st = find_name(isa_names, FLIPAA_ISA_COUNT, name, out, &i, FLIPAA_ERROR_OPTION);
	if (st == FLIPAA_OK)
		*out = (flipaa_isa)i;
	return st;
}

/* ------------------------------------------------------------------------- */
/* Presets and configuration                                                 */
/* ------------------------------------------------------------------------- */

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
	cfg->use_transmit = 0;
	cfg->gamma = 2.5;
	cfg->jitter = 0.0;
	cfg->flags = 0;
	cfg->tree_depth = 2;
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
	case FLIPAA_PRESET_TREE:
	case FLIPAA_PRESET_FAST_NOISE:
	case FLIPAA_PRESET_TREE_NOISE:
	case FLIPAA_PRESET_CORNERS:
	case FLIPAA_PRESET_CORNERS_TREE:
	case FLIPAA_PRESET_HYBRID:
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
		if (preset == FLIPAA_PRESET_TREE || preset == FLIPAA_PRESET_TREE_NOISE ||
		    preset == FLIPAA_PRESET_CORNERS_TREE) {
			/* tree: fast's detection, then hierarchical refinement to
			 * cells of 1/4 px (POV-Ray's +R3, as method 2), dividing the
			 * cells whose corners differ by over 3 x the threshold; ahead
			 * of fast on shadow and geometric edges, behind it on moire
			 * (README, "How the presets were chosen") */
			cfg->refine = FLIPAA_REFINE_TREE;
			cfg->escalate = FLIPAA_REFINE_NONE;
			cfg->escalate_scale = 3.0;
		} else if (preset == FLIPAA_PRESET_FAST || preset == FLIPAA_PRESET_FAST_NOISE ||
		           preset == FLIPAA_PRESET_CORNERS || preset == FLIPAA_PRESET_HYBRID) {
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
		/* fast, high and corners: escalated pixels whose samples fit one
		 * straight edge are resolved from its coverage; in POV-Ray at
		 * 320x240 +0.00 to +0.80 dB per scene at the same rays, median
		 * speed-up in rays 1.25 -> 1.29 (fast) (HACKING, "Noise and
		 * edges") */
		if (preset == FLIPAA_PRESET_FAST || preset == FLIPAA_PRESET_HIGH ||
		    preset == FLIPAA_PRESET_CORNERS || preset == FLIPAA_PRESET_HYBRID)
			cfg->flags |= FLIPAA_FLAG_EDGE;
		/* fast and high: escalation also where a neighbour's primary
		 * sample half a pixel outside differs (the slivers of dots, lights
		 * and shadow edges that a refined pixel's own seven samples miss;
		 * HACKING, "The halo") */
		if (preset == FLIPAA_PRESET_FAST || preset == FLIPAA_PRESET_HIGH ||
		    preset == FLIPAA_PRESET_HYBRID)
			cfg->flags |= FLIPAA_FLAG_HALO;
		/* corners and corners-tree: stock method 2's base, every pixel
		 * corner traced once and shared by four pixels (1 ray a pixel,
		 * not 1.25), compared in all 6 pairs; corners-tree runs the tree
		 * from it (+AM2's scheme with the frame's threshold, corners
		 * shared across blocks, decisions per 2x2 block).  Ahead of fast
		 * on noise and clean shadow edges (corners) and where most pixels
		 * refine (corners-tree), behind it on checkers and thin wires
		 * (README, "The corners presets") */
		if (preset == FLIPAA_PRESET_CORNERS || preset == FLIPAA_PRESET_CORNERS_TREE)
			cfg->primary = FLIPAA_PRIMARY_CORNERS;
		if (preset == FLIPAA_PRESET_CORNERS) {
			/* a refined pixel's four corners count as one sample (0.25
			 * each) and escalation takes 4 x the threshold: the best of
			 * the variants played on 17 corpus fields at 160x120.  The
			 * halo does not apply (it is FLIPTRI's) */
			cfg->primary_weight = 0.25;
			cfg->escalate_scale = 4.0;
		}
		/* the noise test on fast (as measured: without the reconstruction)
		 * and tree; lost against both presets' curves, so in neither */
		if (preset == FLIPAA_PRESET_FAST_NOISE || preset == FLIPAA_PRESET_TREE_NOISE)
			cfg->flags |= FLIPAA_FLAG_NOISE;
		/* hybrid: fast, with the tree (at +R3, cells of 1/4 px) for the
		 * refined pixels whose primaries and halo look like noise:
		 * texture, grain and shading, which the tree's lattice, shared
		 * with the neighbours, integrates for fewer rays; edges keep
		 * fast's stratified samples, halo and edge coverage.  In POV-Ray
		 * it lifts chess2, wineglass and isocacti and loses on
		 * granite_bumps (README, "The hybrid preset") */
		if (preset == FLIPAA_PRESET_HYBRID)
			cfg->flags |= FLIPAA_FLAG_NOISE_TREE;
		break;
	}
	return FLIPAA_OK;
}

/* every flag a bit of its own (their sum is their OR), and all valid */
_Static_assert(FLIPAA_FLAG_BLOCK2X2 + FLIPAA_FLAG_QUADRANTS + FLIPAA_FLAG_NOISE + FLIPAA_FLAG_EDGE +
               FLIPAA_FLAG_OBJECT_EDGES + FLIPAA_FLAG_TEXTURE_GRADIENT + FLIPAA_FLAG_HALO +
               FLIPAA_FLAG_NOISE_TREE == FLIPAA_FLAGS_ALL &&
               (FLIPAA_FLAG_BLOCK2X2 | FLIPAA_FLAG_QUADRANTS | FLIPAA_FLAG_NOISE | FLIPAA_FLAG_EDGE |
                FLIPAA_FLAG_OBJECT_EDGES | FLIPAA_FLAG_TEXTURE_GRADIENT | FLIPAA_FLAG_HALO |
                FLIPAA_FLAG_NOISE_TREE) == FLIPAA_FLAGS_ALL,
               "two FLIPAA_FLAG_* share a bit, or FLIPAA_FLAGS_ALL misses one");

flipaa_status flipaa_config_check(const flipaa_config *cfg)
{
	if (!cfg)
		return FLIPAA_ERROR_NULL;
	if (!fa_primary_known(cfg->primary) ||
	    (unsigned)cfg->refine > FLIPAA_REFINE_TREE ||
	    (unsigned)cfg->escalate > FLIPAA_REFINE_NROOKS16 ||
	    (unsigned)cfg->threshold_mode >= FLIPAA_THRESHOLD_MODE_COUNT ||
	    (unsigned)cfg->isa >= FLIPAA_ISA_COUNT ||
	    (cfg->flags & ~FLIPAA_FLAGS_ALL) != 0)
		return FLIPAA_ERROR_OPTION;
	/* escalation needs a first level and a different pattern */
	if (cfg->escalate != FLIPAA_REFINE_NONE &&
	    (cfg->refine == FLIPAA_REFINE_NONE || cfg->escalate == cfg->refine))
		return FLIPAA_ERROR_OPTION;
	if ((cfg->allocator.alloc == NULL) != (cfg->allocator.free == NULL))
		return FLIPAA_ERROR_OPTION;
	/* the tree starts from FLIPTRI's half-pixel points or from the
	 * pixel's corners and is its own escalation */
	if (cfg->refine == FLIPAA_REFINE_TREE &&
	    ((cfg->primary != FLIPAA_PRIMARY_FLIPTRI && cfg->primary != FLIPAA_PRIMARY_CORNERS) ||
	     cfg->escalate != FLIPAA_REFINE_NONE))
		return FLIPAA_ERROR_OPTION;
	/* its depth (the hybrid's tree's too, where that applies) names the
	 * finest cell, 1/2^depth px */
	if ((cfg->refine == FLIPAA_REFINE_TREE || fa_noise_tree_on(cfg)) &&
	    (cfg->tree_depth < 1 || cfg->tree_depth > FLIPAA_TREE_MAX_DEPTH))
		return FLIPAA_ERROR_OPTION;
	if (!(cfg->threshold_scale > 0.0 && cfg->threshold_scale <= 1000.0) ||
	    !(cfg->escalate_scale > 0.0 && cfg->escalate_scale <= 1000.0) ||
	    !fa_in_range(cfg->threshold_floor, 0.0, 4.0) ||
	    !fa_in_range(cfg->threshold_cap, 0.0, 4.0) ||
	    !fa_in_range(cfg->threshold_fixed, 0.0, 4.0) ||
	    !fa_in_range(cfg->primary_weight, 0.0, 1.0))
		return FLIPAA_ERROR_THRESHOLD;
	if (!fa_in_range(cfg->gamma, 0.1, 10.0))
		return FLIPAA_ERROR_GAMMA;
	if (!fa_in_range(cfg->jitter, 0.0, 1.0))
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
	sum->pixels_object_edge += add->pixels_object_edge;
	sum->pixels_texture_quiet += add->pixels_texture_quiet;
}
