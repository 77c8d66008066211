/*
 * flipaa.h - the public interface of libflipaa, an adaptive anti-aliasing
 * kernel for packet ray tracers.
 *
 * Copyright (C) 2026 the flipaa authors.
 * SPDX-License-Identifier: AGPL-3.0-or-later
 *
 * ---------------------------------------------------------------------------
 * Introduction
 * ---------------------------------------------------------------------------
 * libflipaa decides where a ray tracer should spend rays. It implements the
 * scheme "primary pattern -> pair-wise gradients -> threshold -> extra
 * samples where the gradient is high -> box filter":
 *
 *   1. Primary pass.  Every pixel is sampled with a sparse primary pattern
 *      whose samples lie on pixel edges and corners and are therefore
 *      shared with neighbouring pixels: FLIPTRI (3 samples per pixel,
 *      1.25 unique rays per pixel), FLIPQUAD (4 samples, 2.0 rays/pixel)
 *      or CORNERS (the pixel's 4 corners, 1.0 ray/pixel, stock POV-Ray
 *      method 2's base).
 *      Patterns are mirrored by the pixel's *global* x/y parity, which is
 *      what makes the sharing work.
 *   2. Detection.  For each pixel, the gradients between every pair of its
 *      primary samples (3 for FLIPTRI, 6 for FLIPQUAD and CORNERS) are
 *      measured on display-encoded colour (clamped to [0,1] and raised to
 *      1/gamma) as POV-Ray measures them: |dr| + |dg| + |db| (+ |dt| with
 *      transmit).
 *   3. Threshold.  The frame's mean gradient times a scale, clamped to
 *      [floor, cap] (cap wins if floor > cap); a fixed user value; or the
 *      previous frame's mean, clamped the same way.
 *   4. Refinement.  Pixels whose largest gradient exceeds the threshold get
 *      RGSS-4 or N-rooks-16 extra samples, optionally escalated once more:
 *      the whole pixel, or (FLIPAA_FLAG_QUADRANTS) only the quadrants its
 *      differing samples point at.
 *   5. Reconstruction.  A box filter: equal weights over every sample of
 *      the pixel (primary samples may weigh less), or with per-quadrant
 *      escalation equal weights per quadrant; with FLIPAA_FLAG_EDGE an
 *      escalated pixel whose samples fit one straight edge is its coverage
 *      of the edge's two sides instead.
 *
 * Rays are handed to the caller four at a time, as structure-of-arrays
 * packets with an `int valid[4]` mask (-1 active, 0 inactive), the
 * convention of Embree's RTCRay4.
 *
 * ---------------------------------------------------------------------------
 * Coordinates
 * ---------------------------------------------------------------------------
 * Pixel (i, j) has i = 0..width-1 left to right, j = 0..height-1 top to
 * bottom.  Inside a pixel, (u, v) in [0,1]^2 with v pointing down.  A
 * pattern point (u, v) of pixel (i, j) is handed to the tracer at the
 * POV-Ray 3.7 trace coordinates
 *
 *      x = i - 0.5 + u,   y = j - 0.5 + v
 *
 * so the pixel centre is (i, j), exactly where POV-Ray traces +AM0.
 *
 * ---------------------------------------------------------------------------
 * Two ways to render a frame
 * ---------------------------------------------------------------------------
 * FLIPAA_THRESHOLD_FRAME (the paper's frame-average threshold):
 *
 *      flipaa_frame_create(&cfg, width, height, &window, &frame);
 *      for every tile, in any order, on any thread:   (pass 1)
 *          flipaa_presample(frame, &tile, trace, user, &stats);
 *      flipaa_frame_finish_presample(frame);          (single thread)
 *      for every tile, in any order, on any thread:   (pass 2)
 *          flipaa_render_tile(frame, &tile, trace, user, out, stride,
 *                             counts, counts_stride, &stats);
 *      flipaa_frame_destroy(frame);
 *
 *   Pass 1 traces every unique primary sample of the window exactly once
 *   (each sample belongs to one pixel of the window; the tile holding that
 *   pixel traces it) into a frame store.  The threshold is an exact integer
 *   reduction, so its bits depend neither on tile order nor thread count.
 *
 * FLIPAA_THRESHOLD_FIXED and FLIPAA_THRESHOLD_PREVIOUS (one pass):
 *
 *      flipaa_frame_create(...);
 *      [flipaa_frame_set_previous_mean(frame, mean_of_last_frame);]
 *      for every tile: flipaa_render_tile(...);
 *      flipaa_frame_mean(frame, &mean);   -- for the next frame
 *
 *   No frame store is allocated: each call traces the primary samples its
 *   pixels need into per-call storage.  Samples on a tile's border are then
 *   traced by both tiles that need them (same position, same colour), so the
 *   image is still independent of the tiling; the extra rays are counted in
 *   flipaa_stats.primary_rays.
 *
 * Tiles of one frame must not overlap; the union of all tiles must be the
 * window.  Concurrent calls on disjoint tiles of the same frame are safe.
 *
 * ---------------------------------------------------------------------------
 * Memory
 * ---------------------------------------------------------------------------
 * Frame mode keeps one record per unique primary sample of the window,
 * its r, g and b as 3 floats (FLIPAA_SAMPLE_BYTES, 12 bytes), and one byte
 * per pixel of the window (its gradient's bucket after the presample pass,
 * its decision after flipaa_frame_finish_presample, so tile calls decide
 * nothing again):
 *      FLIPTRI   1.25 samples/pixel -> 16 bytes per pixel
 *      FLIPQUAD  2.00 samples/pixel -> 25 bytes per pixel
 * (plus one line of samples along the window's right and bottom edge).
 * Transmit takes FLIPAA_TRANSMIT_BYTES (4) more per sample in an array of
 * its own, which the presample pass allocates when it meets the first
 * sample whose transmit is not 0 (most scenes rendered without +UA have
 * none): then 21 and 33 bytes per pixel.  Filter is not kept (see
 * flipaa_render_tile).
 * The whole store lives through pass 1.  In pass 2 (on Linux, with the
 * library's own allocator) the store's pages that no row still to render
 * reads are given back to the system (madvise) as the rows before the first
 * unfinished one complete, so a render from the top down holds a shrinking
 * store beside the renderer's growing image; a tile whose first row is one
 * of the leading rows already rendered in full is refused
 * (FLIPAA_ERROR_RECT) instead of reading them.  A row counts the pixels its
 * tiles rendered, so overlapping tiles (outside the contract) can make it
 * count as full early.
 * Every frame with a gamma other than 1 also keeps its encoding table
 * (under 1 MB, every mode).
 * The first-hit signals (FLIPAA_FLAGS_SIGNALS) add FLIPAA_SIGNAL_BYTES (8)
 * per sample in an array of their own, only when asked for: 10 bytes per
 * pixel with FLIPTRI, 16 with FLIPQUAD.
 * flipaa_frame_bytes() returns the exact figure.  Every tile call also
 * allocates per-call scratch of about 22 bytes per pixel of the tile (the
 * staged output among it) plus about 150 bytes per column, freed before it
 * returns; one-pass modes add the tile's own samples to that and keep no
 * frame store.
 *
 * ---------------------------------------------------------------------------
 * Errors
 * ---------------------------------------------------------------------------
 * Every function returns a flipaa_status; flipaa_status_string() turns it
 * into an English message.  Arguments are validated by flipaa_frame_create
 * and at the entry of each tile call; the per-sample hot path does not
 * check.  The values of flipaa_status are pinned and will not change.
 *
 * ---------------------------------------------------------------------------
 * Experimental API
 * ---------------------------------------------------------------------------
 * The pattern helpers at the end of this header are for tests and tools;
 * their names and semantics may change in any release.  They are declared
 * only when FLIPAA_EXPERIMENTAL_API is defined before this header is
 * included (zstd's ZSTD_STATIC_LINKING_ONLY idea), so a caller who uses
 * them says so.
 */
#ifndef FLIPAA_H
#define FLIPAA_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FLIPAA_VERSION_MAJOR 0
#define FLIPAA_VERSION_MINOR 1
#define FLIPAA_VERSION_PATCH 0
#define FLIPAA_VERSION_STRING "0.1.0"

/** Largest accepted image width or height. */
#define FLIPAA_MAX_DIM 65536

/** Deepest FLIPAA_REFINE_TREE level: cells of 1/2^FLIPAA_TREE_MAX_DEPTH px. */
#define FLIPAA_TREE_MAX_DEPTH 4

/** Bytes of frame store per unique primary sample (see "Memory"). */
#define FLIPAA_SAMPLE_BYTES 12
/** Bytes more per sample once some sample's transmit is not 0 (see "Memory"). */
#define FLIPAA_TRANSMIT_BYTES 4
/** Bytes more per sample with a first-hit signal flag (see "Memory"). */
#define FLIPAA_SIGNAL_BYTES 8

/** Offset `a` of the FLIPQUAD pattern: T = (a,0), R = (1,a), B = (1-a,1),
 *  L = (0,1-a).  1/4 (the public shader's choice) keeps every sample on a
 *  1/16 pixel lattice, which the dense-field playback needs; 1/3 would put
 *  the rotated-grid points exactly on the pixel edges' thirds. */
#define FLIPAA_FLIPQUAD_A 0.25

/* ------------------------------------------------------------------------- */
/* Status codes (values pinned)                                              */
/* ------------------------------------------------------------------------- */
typedef enum flipaa_status {
	FLIPAA_OK              = 0,
	FLIPAA_ERROR_NULL      = 1,  /* a required pointer argument is NULL */
	FLIPAA_ERROR_SIZE      = 2,  /* width/height outside 1..FLIPAA_MAX_DIM */
	FLIPAA_ERROR_RECT      = 3,  /* window/tile empty or outside the image, or
	                                (FRAME mode) a tile over rows already rendered */
	FLIPAA_ERROR_PRESET    = 4,  /* unknown preset (value or name) */
	FLIPAA_ERROR_THRESHOLD = 5,  /* threshold_scale, escalate_scale, threshold_floor,
	                                threshold_cap, threshold_fixed or primary_weight
	                                of flipaa_config, or the mean given to
	                                flipaa_frame_set_previous_mean, NaN or out of
	                                its range */
	FLIPAA_ERROR_GAMMA     = 6,  /* gamma not in [0.1, 10] */
	FLIPAA_ERROR_JITTER    = 7,  /* jitter not in [0, 1] */
	FLIPAA_ERROR_OPTION    = 8,  /* unknown enum value, name or flag bit */
	FLIPAA_ERROR_NOMEM     = 9,  /* an allocation failed */
	FLIPAA_ERROR_STATE     = 10, /* call out of order for the threshold mode */
	FLIPAA_ERROR_ABORTED   = 11, /* the trace callback returned nonzero */
	FLIPAA_ERROR_STRIDE    = 12, /* output stride smaller than the tile */
	FLIPAA_ERROR_ISA       = 13, /* requested instruction set not available */
	FLIPAA_ERROR_IO        = 14, /* a statistics file cannot be read or written */
	FLIPAA_ERROR_STATS     = 15  /* a statistics file is malformed, of other
	                                settings or another frame, or incomplete */
} flipaa_status;

/** English message for a status, never NULL ("unknown status" for values
 *  outside the enum). */
const char *flipaa_status_string(flipaa_status status);

/* ------------------------------------------------------------------------- */
/* Configuration                                                             */
/* ------------------------------------------------------------------------- */
typedef enum flipaa_primary {
	FLIPAA_PRIMARY_FLIPTRI  = 0,  /* 3 samples/pixel, 1.25 rays/pixel */
	FLIPAA_PRIMARY_FLIPQUAD = 1,  /* 4 samples/pixel, 2.00 rays/pixel */
	FLIPAA_PRIMARY_CORNERS  = 2   /* 4 samples/pixel, 1 ray/pixel: the
	                                 pixel's corners, each shared by four
	                                 pixels (as stock method 2's) */
} flipaa_primary;

typedef enum flipaa_refine {
	FLIPAA_REFINE_NONE     = 0,
	FLIPAA_REFINE_RGSS4    = 1,   /* 4 rotated-grid samples, one packet */
	FLIPAA_REFINE_NROOKS16 = 2,   /* 16 N-rooks samples, four packets */
	FLIPAA_REFINE_TREE     = 3    /* hierarchical: the pixel's quadrants on a
	                                 lattice shared with its neighbours, then
	                                 sub-cells where their corners still
	                                 differ, to tree_depth (FLIPTRI or
	                                 CORNERS; escalate must be NONE) */
} flipaa_refine;

/** Gradients and thresholds are in gradient units: the sum of the encoded
 *  channel differences of step 2, 0..3 (0..4 with transmit).
 *  Threshold modes; names "frame", "previous", "fixed"
 *  (flipaa_threshold_mode_name). */
typedef enum flipaa_threshold_mode {
	FLIPAA_THRESHOLD_FRAME    = 0, /* mean gradient of this frame (2 passes) */
	FLIPAA_THRESHOLD_PREVIOUS = 1, /* mean gradient of the previous frame */
	FLIPAA_THRESHOLD_FIXED    = 2  /* threshold_fixed */
} flipaa_threshold_mode;
#define FLIPAA_THRESHOLD_MODE_COUNT 3

/** Option bits of flipaa_config.flags (0x2 was a detection flag that
 *  measured no better; it is not reused).  FLIPAA_FLAG_EDGE is on in fast
 *  and high; FLIPAA_FLAG_NOISE only in its own presets (fast-noise,
 *  tree-noise): measured, it lost against the curve it started from
 *  (HACKING, "Noise and edges"). */
#define FLIPAA_FLAG_BLOCK2X2  0x1u /* refine all of an aligned 2x2 pixel block
                                      when any of its pixels exceeds */
#define FLIPAA_FLAG_QUADRANTS 0x4u /* escalate per pixel quadrant: only the
                                      quadrants that a differing pair of
                                      nearby samples crosses get their share
                                      of the escalation pattern, and a refined
                                      pixel is the mean of its quadrants'
                                      means (a stratified box filter) */
#define FLIPAA_FLAG_NOISE     0x8u /* samples that do not fit one edge (no two
                                      levels: noise, a ramp, fine texture) are
                                      not refined further: with
                                      FLIPAA_FLAG_BLOCK2X2 such a block refines
                                      only its own exceeding pixels, such a
                                      refined pixel does not escalate, and
                                      FLIPAA_REFINE_TREE does not divide such
                                      cells */
#define FLIPAA_FLAG_EDGE      0x10u /* RGSS-4 / N-rooks refinement: an
                                      escalated pixel whose samples fit one
                                      straight edge is resolved from the
                                      edge's coverage of it instead of the box
                                      filter (Iourcha et al. 2009); on in fast
                                      and high */
#define FLIPAA_FLAG_OBJECT_EDGES 0x20u /* first-hit signal: a pixel two of whose
                                      primary samples hit different objects
                                      (or one hits nothing) is refined
                                      whatever their colours (pbrt-v2's
                                      adaptive sampler does this with shape
                                      ids); the callback reports an object id
                                      per primary ray (flipaa_trace_args) */
#define FLIPAA_FLAG_TEXTURE_GRADIENT 0x40u /* the paper's texture-aware
                                      gradient: a pair of primary samples on
                                      the same object is compared as if both
                                      had the pair's average texture
                                      intensity (each colour scaled by
                                      mean / own pigment intensity), so
                                      texture variation alone does not
                                      refine while shadow, highlight and
                                      reflection boundaries still do; the
                                      frame mean is taken on these gradients.
                                      The callback reports an object id and
                                      the pigment intensity per primary ray */
#define FLIPAA_FLAG_HALO      0x80u /* FLIPTRI with RGSS-4 / N-rooks escalation:
                                      a refined pixel also escalates where a
                                      neighbour's primary sample half a pixel
                                      outside it (next to its own edge
                                      samples, on the same lines) differs
                                      from its nearest sample by more than
                                      the escalation threshold: per quadrant
                                      (that sample's) with
                                      FLIPAA_FLAG_QUADRANTS, else the whole
                                      pixel; and a pixel that is not refined
                                      is, where a halo sample differs from
                                      its nearest primary by as much (not
                                      with FLIPAA_FLAG_TEXTURE_GRADIENT).  A
                                      feature that the pixel's own samples
                                      miss while its neighbour's see it.
                                      Where after that no sample of the
                                      pixel comes within the threshold of a
                                      halo sample, one more sample looks in
                                      the corner where that sample's line
                                      enters the pixel (a cell of 1/8
                                      pixel): a sliver or a tiny emitter
                                      just over the border (with equal
                                      weights, without FLIPAA_FLAG_QUADRANTS,
                                      it weighs only where it differs from
                                      all of them).  Without
                                      FLIPAA_FLAG_QUADRANTS a pixel that
                                      only its halo refined escalates only
                                      for its own samples' range.  The store then also holds those
                                      neighbour samples of the pixels on a
                                      window's or tile's border (a ring one
                                      pixel wide, inside the image).  No
                                      effect without such an escalation
                                      (FLIPQUAD, the tree, none); on in
                                      fast and high */
#define FLIPAA_FLAG_NOISE_TREE 0x100u /* FLIPTRI with RGSS-4 and quadrant
                                      escalation (FLIPAA_FLAG_QUADRANTS) and
                                      FLIPAA_FLAG_HALO: a refined pixel whose
                                      three primary samples and halo look
                                      like noise (the test of
                                      FLIPAA_FLAG_NOISE: no two levels, as in
                                      texture, grain and shading) is refined
                                      by the tree (FLIPAA_REFINE_TREE to
                                      tree_depth, its lattice shared with the
                                      neighbours) instead; the others as
                                      without the flag.  No effect without
                                      that refinement and the halo; on in
                                      preset hybrid */
#define FLIPAA_FLAGS_SIGNALS  (FLIPAA_FLAG_OBJECT_EDGES | FLIPAA_FLAG_TEXTURE_GRADIENT)
#define FLIPAA_FLAGS_ALL      0x1fdu

/** Instruction sets of the kernels; names "auto", "scalar", "sse2",
 *  "sse41" (flipaa_isa_name). */
typedef enum flipaa_isa {
	FLIPAA_ISA_AUTO   = 0, /* widest available; env FLIPAA_ISA=<name> overrides */
	FLIPAA_ISA_SCALAR = 1,
	FLIPAA_ISA_SSE2   = 2,
	FLIPAA_ISA_SSE41  = 3
} flipaa_isa;
#define FLIPAA_ISA_COUNT 4

/** Named presets, names "paper-tri", "paper-quad", "fast", "high", "tree",
 *  "fast-noise", "tree-noise", "corners", "corners-tree", "hybrid"
 *  (flipaa_preset_name).  The PAPER_* ones follow the paper as written;
 *  the others are this project's tuned settings (see README). */
typedef enum flipaa_preset {
	FLIPAA_PRESET_PAPER_TRI  = 0, /* FLIPTRI + RGSS-4, frame mean x1 */
	FLIPAA_PRESET_PAPER_QUAD = 1, /* FLIPQUAD + N-rooks-16, frame mean x1 */
	FLIPAA_PRESET_FAST       = 2, /* tuned default */
	FLIPAA_PRESET_HIGH       = 3, /* tuned high quality */
	FLIPAA_PRESET_TREE       = 4, /* fast's detection, hierarchical refinement */
	FLIPAA_PRESET_FAST_NOISE = 5, /* fast + FLIPAA_FLAG_NOISE */
	FLIPAA_PRESET_TREE_NOISE = 6, /* tree + FLIPAA_FLAG_NOISE */
	FLIPAA_PRESET_CORNERS    = 7, /* fast's refinement on a CORNERS base */
	FLIPAA_PRESET_CORNERS_TREE = 8, /* tree's refinement on a CORNERS base */
	FLIPAA_PRESET_HYBRID     = 9  /* fast + FLIPAA_FLAG_NOISE_TREE */
} flipaa_preset;
#define FLIPAA_PRESET_COUNT 10

/** Optional allocator (zstd's customMem idea); NULL alloc = malloc/free.
 *  Tests use it to inject allocation failures. */
typedef struct flipaa_allocator {
	void *(*alloc)(void *opaque, size_t size);
	void (*free)(void *opaque, void *ptr);
	void *opaque;
} flipaa_allocator;

typedef struct flipaa_config {
	flipaa_primary primary;
	flipaa_refine refine;          /* first refinement level */
	flipaa_refine escalate;        /* second level for refined pixels whose
	                                  samples still disagree; NONE = off */
	flipaa_threshold_mode threshold_mode;
	double threshold_scale;        /* FRAME/PREVIOUS: threshold = scale x mean,
	                                  0 < scale <= 1000 */
	double threshold_floor;        /* FRAME/PREVIOUS: never below this,
	                                  gradient units, 0 <= floor <= 4 */
	double threshold_cap;          /* FRAME/PREVIOUS: never above this, gradient
	                                  units, 0..4: a gradient above the cap is
	                                  always refined (POV-Ray's +A maps here) */
	double threshold_fixed;        /* FIXED: the threshold; PREVIOUS: used
	                                  for the first frame; 0..4 */
	double primary_weight;         /* weight of each primary sample in a
	                                  refined pixel, relative to 1 for each
	                                  refinement sample, 0..1 (1 = the paper's
	                                  equal weights; primary samples sit on the
	                                  pixel's border and see half outside it;
	                                  both groups are centred on the pixel, so
	                                  any weight keeps the image in place) */
	double escalate_scale;         /* escalate when a refined pixel's sample
	                                  range exceeds escalate_scale x threshold
	                                  (FLIPAA_REFINE_TREE: divide a cell whose
	                                  corners differ by more);
	                                  0 < escalate_scale <= 1000 */
	int tree_depth;                /* FLIPAA_REFINE_TREE: the finest cell is
	                                  1/2^tree_depth px, 1..4 (POV-Ray: +R
	                                  minus 1, as method 2's finest grid) */
	int use_transmit;              /* nonzero: transmit takes part (POV-Ray +UA) */
	double gamma;                  /* encoding exponent for detection, like
	                                  POV-Ray's Antialias_Gamma; 0.1..10 */
	double jitter;                 /* refinement jitter 0..1 (POV-Ray: Jitter_Amount,
	                                  0 with -J); 1 moves an RGSS or N-rooks point
	                                  up to a quarter of its stratum either way,
	                                  a tree point a quarter of its spacing */
	unsigned flags;                /* FLIPAA_FLAG_* */
	flipaa_isa isa;
	flipaa_allocator allocator;
} flipaa_config;

/** Fill *cfg with a preset.  @return FLIPAA_OK, FLIPAA_ERROR_NULL or
 *  FLIPAA_ERROR_PRESET. */
flipaa_status flipaa_config_preset(flipaa_config *cfg, flipaa_preset preset);

/* Names.  Each *_name function returns the name of a value (NULL if the
 * value is unknown), and walking the values 0 .. *_COUNT - 1 lists every
 * valid name (for error messages and usage texts).  Each *_from_name sets
 * *out and returns FLIPAA_OK, or FLIPAA_ERROR_NULL, or for a name that is
 * not one of them (exact, case-sensitive match) FLIPAA_ERROR_PRESET
 * (presets) or FLIPAA_ERROR_OPTION (modes, ISAs). */
const char *flipaa_preset_name(flipaa_preset preset);
flipaa_status flipaa_preset_from_name(const char *name, flipaa_preset *out);
const char *flipaa_threshold_mode_name(flipaa_threshold_mode mode);
flipaa_status flipaa_threshold_mode_from_name(const char *name, flipaa_threshold_mode *out);
const char *flipaa_isa_name(flipaa_isa isa);
flipaa_status flipaa_isa_from_name(const char *name, flipaa_isa *out);

/** Check a configuration without creating a frame.  @return the status
 *  flipaa_frame_create would give for it. */
flipaa_status flipaa_config_check(const flipaa_config *cfg);

/* ------------------------------------------------------------------------- */
/* Rays                                                                      */
/* ------------------------------------------------------------------------- */
/** What a packet is for (flipaa_trace_args.kind). */
#define FLIPAA_RAYS_PRIMARY  0u
#define FLIPAA_RAYS_REFINE   1u
#define FLIPAA_RAYS_ESCALATE 2u

/** One packet handed to the trace callback.  Lanes are never reordered or
 *  compacted: lane k of x/y is answered in lane k of r/g/b/f/t.  Inactive
 *  lanes (valid[k] == 0) hold unspecified positions and must not be traced;
 *  the caller's values in them are ignored.  Colours are linear, in the
 *  renderer's working space; any float is accepted (non-finite ones are
 *  handled, see flipaa_stats.nonfinite_samples). */
typedef struct flipaa_trace_args {
	const int *valid;      /* [4]: -1 active, 0 inactive */
	const double *x;       /* [4]: trace coordinates, see "Coordinates" */
	const double *y;       /* [4] */
	float *r, *g, *b;      /* [4] each, written by the callback */
	float *f, *t;          /* [4] filter and transmit, written by the callback
	                          (filter only marks a sample non-finite: the
	                          library does not carry it, see
	                          flipaa_render_tile) */
	unsigned kind;         /* FLIPAA_RAYS_* */
	int active;            /* number of active lanes, 1..4 */
	void *user;            /* the pointer given to the tile call */
	/* First-hit signals, only in primary packets of a frame whose flags ask
	 * for them (FLIPAA_FLAGS_SIGNALS), else NULL.  The library fills them
	 * with 0 before the call; a callback that leaves a lane so says "no
	 * hit" and "no pigment" (that lane's pairs are compared on colour). */
	uint32_t *object;      /* [4]: nonzero id of the object the ray hits
	                          first, equal for the same object and different
	                          for different ones; 0 = the ray hits nothing */
	float *texture;        /* [4]: FLIPAA_FLAG_TEXTURE_GRADIENT: intensity of
	                          the pigment at that hit (> 0; 0 = none) */
} flipaa_trace_args;

/** @return 0 to go on, nonzero to abort the tile call (which then returns
 *  FLIPAA_ERROR_ABORTED and writes nothing to out or counts). */
typedef int (*flipaa_trace_fn)(const flipaa_trace_args *args);

/* ------------------------------------------------------------------------- */
/* Frames and tiles                                                          */
/* ------------------------------------------------------------------------- */
/** Half-open pixel rectangle [x0, x1) x [y0, y1). */
typedef struct flipaa_rect {
	int x0, y0, x1, y1;
} flipaa_rect;

/** Counters of one or more tile calls; add them up with flipaa_stats_add. */
typedef struct flipaa_stats {
	uint64_t pixels;            /* pixels resolved */
	uint64_t primary_rays;      /* primary rays traced */
	uint64_t refine_rays;       /* first-level extra rays */
	uint64_t escalate_rays;     /* second-level extra rays (FLIPAA_FLAG_HALO's
	                               corner samples included) */
	uint64_t packets;           /* packets handed to the callback */
	uint64_t active_lanes;      /* sum of active lanes over those packets */
	uint64_t pixels_refined;    /* pixels that got first-level samples */
	uint64_t pixels_escalated;  /* pixels that got second-level samples */
	uint64_t nonfinite_samples; /* samples with a NaN/Inf channel */
	uint64_t pixels_object_edge;/* FLIPAA_FLAG_OBJECT_EDGES: pixels decided for
	                               refinement by the object signal alone (their
	                               colour gradient stays under the threshold) */
	uint64_t pixels_texture_quiet; /* FLIPAA_FLAG_TEXTURE_GRADIENT: pixels whose
	                               colour gradient exceeds the threshold but
	                               whose texture-aware gradient does not */
} flipaa_stats;

void flipaa_stats_add(flipaa_stats *sum, const flipaa_stats *add);

typedef struct flipaa_frame flipaa_frame;

/** Create a frame of width x height pixels rendering `window` (NULL = the
 *  whole image).  Validates cfg and sizes.  @return FLIPAA_OK and *out, or
 *  an error and *out = NULL. */
flipaa_status flipaa_frame_create(const flipaa_config *cfg, int width, int height,
                                  const flipaa_rect *window, flipaa_frame **out);

/** Free a frame (NULL is accepted). */
void flipaa_frame_destroy(flipaa_frame *frame);

/** Bytes the frame holds (frame store + bookkeeping; the per-call scratch
 *  of tile calls is not included, see "Memory"). */
size_t flipaa_frame_bytes(const flipaa_frame *frame);

/** The ISA the frame's kernels run on (never FLIPAA_ISA_AUTO). */
flipaa_isa flipaa_frame_isa(const flipaa_frame *frame);

/** Pass 1 of FRAME mode: trace the primary samples owned by the tile's
 *  pixels into the frame store.  @return FLIPAA_ERROR_STATE in other modes
 *  or after flipaa_frame_finish_presample; FLIPAA_ERROR_NOMEM when the first
 *  transmit that is not 0 needs the store's transmit array (see "Memory")
 *  and it cannot be allocated. */
flipaa_status flipaa_presample(flipaa_frame *frame, const flipaa_rect *tile,
                               flipaa_trace_fn trace, void *user,
                               flipaa_stats *stats);

/** End of pass 1 (call once, from one thread, when every tile of the window
 *  has been presampled): computes the threshold.  @return
 *  FLIPAA_ERROR_STATE if not in FRAME mode or called twice. */
flipaa_status flipaa_frame_finish_presample(flipaa_frame *frame);

/** Detect, refine and resolve one tile.  Writes 5 floats (r, g, b, f, t)
 *  per pixel to out, f always 0: POV-Ray's output never reads a pixel's
 *  filter (its alpha is 1 - transmit), so the library does not carry it
 *  and keeps 4 floats per stored sample.  Pixel (i, j) of the tile is at
 *  out[(j - tile->y0) * out_stride + (i - tile->x0) * 5], out_stride in
 *  floats >= 5 * tile width.  If counts is not NULL, also writes the number
 *  of samples averaged into each pixel (1..255) at
 *  counts[(j - y0) * counts_stride + (i - x0)].  stats may be NULL. */
flipaa_status flipaa_render_tile(flipaa_frame *frame, const flipaa_rect *tile,
                                 flipaa_trace_fn trace, void *user,
                                 float *out, size_t out_stride,
                                 uint8_t *counts, size_t counts_stride,
                                 flipaa_stats *stats);

/** The threshold the frame's decisions use, in gradient units.  @return
 *  FLIPAA_ERROR_STATE in FRAME mode before flipaa_frame_finish_presample. */
flipaa_status flipaa_frame_threshold(const flipaa_frame *frame, double *threshold);

/** PREVIOUS mode: the mean gradient of the previous frame (from
 *  flipaa_frame_mean).  Call before the first tile. */
flipaa_status flipaa_frame_set_previous_mean(flipaa_frame *frame, double mean);

/** Mean pair-wise gradient over every pixel resolved or presampled so far,
 *  in gradient units; bit-identical for any tiling and thread count.
 *  @return FLIPAA_ERROR_STATE if no pixel has been measured yet. */
flipaa_status flipaa_frame_mean(const flipaa_frame *frame, double *mean);

/* ------------------------------------------------------------------------- */
/* Patterns: experimental API (see "Experimental API")                       */
/* ------------------------------------------------------------------------- */
#ifdef FLIPAA_EXPERIMENTAL_API
/** The (u, v) points of a pixel's primary pattern, mirrored for its global
 *  parity.  @return the number of points (3 or 4); 0 for a bad primary or a
 *  pixel outside 0..FLIPAA_MAX_DIM-1. */
int flipaa_primary_points(flipaa_primary primary, int i, int j, double u[4], double v[4]);

/** The unjittered (u, v) points of a refinement pattern for pixel (i, j),
 *  mirrored like the primary pattern.  @return 4 or 16; 0 for NONE, a bad
 *  pattern or a pixel outside 0..FLIPAA_MAX_DIM-1. */
int flipaa_refine_points(flipaa_refine refine, int i, int j, double u[16], double v[16]);

/** Number of unique primary samples the pixels of `window` need; 0 for an
 *  empty window or one outside 0..FLIPAA_MAX_DIM. */
uint64_t flipaa_unique_primary_samples(flipaa_primary primary, const flipaa_rect *window);

/** Number of primary samples a FRAME-mode frame's presample traces: its
 *  window's (flipaa_unique_primary_samples) and, with FLIPAA_FLAG_HALO, the
 *  neighbour samples just outside the window that its border pixels read;
 *  0 for NULL or a one-pass frame. */
uint64_t flipaa_frame_primary_samples(const flipaa_frame *frame);
#endif /* FLIPAA_EXPERIMENTAL_API */

/* ------------------------------------------------------------------------- */
/* Presample statistics: one frame rendered in pieces                        */
/* ------------------------------------------------------------------------- */
/* In FRAME mode the threshold comes from two exact integers of the window,
 * the sum of its pixels' pair-wise gradients and the number of pairs.  A
 * frame cut into windows (strips on several machines) gets the threshold
 * of the whole frame, bit for bit, like this:
 *
 *   for every window w:  presample w, flipaa_frame_finish_presample,
 *                        flipaa_stats_save(frame_w, tag, "w.stats")
 *   once:                flipaa_stats_merge({"1.stats", ...}, n, "all.stats")
 *   for every window w:  presample w again (or keep frame_w),
 *                        flipaa_frame_finish_presample_stats(frame_w, tag,
 *                        "all.stats") instead of finish_presample, render w.
 *
 * The files are small text files (format in handoff.c, version
 * FLIPAA_STATS_VERSION) with the image size, the settings that make the
 * threshold (pattern, transmit, gamma, scale, floor, cap), the
 * caller's tag (its name for scene and frame) and the integers of each
 * window; a check sum ends them.  Errors name the problem in msg (msg_size
 * bytes, may be NULL/0).  A frame with FLIPAA_FLAG_TEXTURE_GRADIENT (whose
 * gradients the files do not describe) cannot use statistics files, nor a
 * frame with either signal flag samples files (they hold no signals):
 * those calls return FLIPAA_ERROR_OPTION. */
#define FLIPAA_STATS_VERSION 1
#define FLIPAA_STATS_TAG_MAX 255       /* bytes; no control characters */
#define FLIPAA_STATS_MAX_WINDOWS 4096

/** Write the statistics of the frame's window (after the presample pass
 *  ended) to path, through path.part and a rename.  @return FLIPAA_OK,
 *  FLIPAA_ERROR_STATE (not FRAME mode or presample not finished),
 *  FLIPAA_ERROR_STATS (bad tag), FLIPAA_ERROR_IO. */
flipaa_status flipaa_stats_save(const flipaa_frame *frame, const char *tag, const char *path,
                                char *msg, size_t msg_size);

/** Combine files of the same frame (same image, settings and tag) into
 *  one holding all their windows, which must not overlap; out_path "-" is
 *  standard output.  @return FLIPAA_OK, FLIPAA_ERROR_IO, FLIPAA_ERROR_STATS. */
flipaa_status flipaa_stats_merge(const char *const *paths, int npaths, const char *out_path,
                                 char *msg, size_t msg_size);

/** End the presample pass like flipaa_frame_finish_presample, but with the
 *  threshold of the union of the file's windows.  The file must match the
 *  frame (image, settings, tag); its windows must tile a rectangle holding
 *  the frame's window; with FLIPAA_FLAG_BLOCK2X2 the window's edges must be
 *  even or edges of that rectangle (so 2x2 decisions match the whole).
 *  Where the file's
 *  windows tile the frame's window, their integers must equal what this
 *  presample measured (else the file is of another scene).  On any error
 *  the frame cannot render.  @return FLIPAA_OK, FLIPAA_ERROR_STATE,
 *  FLIPAA_ERROR_IO, FLIPAA_ERROR_STATS. */
flipaa_status flipaa_frame_finish_presample_stats(flipaa_frame *frame, const char *tag, const char *path,
                                                  char *msg, size_t msg_size);

/** Write the frame's presample samples (FRAME mode, after its presample
 *  pass) to path: 16 bytes per sample (r, g, b, transmit) plus a header.  A later
 *  render of the same window loads them with flipaa_samples_load instead
 *  of tracing them again.  @return FLIPAA_OK, FLIPAA_ERROR_STATE,
 *  FLIPAA_ERROR_STATS (bad tag), FLIPAA_ERROR_IO. */
flipaa_status flipaa_samples_save(const flipaa_frame *frame, const char *tag, const char *path,
                                  char *msg, size_t msg_size);

/** Fill the frame store from a samples file in place of flipaa_presample
 *  on every tile; then end the presample pass as usual.  The file must be
 *  of the same image, window, pattern, transmit, gamma and tag, whole and
 *  undamaged.  @return FLIPAA_OK, FLIPAA_ERROR_STATE (not FRAME mode or
 *  presample already ended), FLIPAA_ERROR_IO, FLIPAA_ERROR_STATS. */
flipaa_status flipaa_samples_load(flipaa_frame *frame, const char *tag, const char *path,
                                  char *msg, size_t msg_size);

#ifdef __cplusplus
}
#endif

#endif /* FLIPAA_H */
