// harness.h - shared declarations of the flipaa-render test harness.
//
// Copyright (C) 2026 the flipaa authors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// The harness renders images through libflipaa with a trace callback that
// either reads a dense no-AA render (dense-field playback, FieldSource
// below) or evaluates an analytic shading function, and scores the result
// against a reference with OpenImageIO.
//
// Dense-field playback: a scene is rendered once without anti-aliasing at S
// times the target size; every ray the kernel asks for is then answered by
// the dense sample at its position instead of by the ray tracer, so one
// dense render serves any number of sampling configurations.  Every pattern
// point of the kernel lies on a 1/16-pixel lattice, so with S = 8 or 16 no
// position needs rounding (rounded() counts those that do).
#ifndef FLIPAA_HARNESS_H
#define FLIPAA_HARNESS_H

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#define FLIPAA_EXPERIMENTAL_API 1 // flipaa_unique_primary_samples in the checks
#include "flipaa.h"

namespace harness {

// A linear RGB float image, row-major, 3 floats per pixel.
struct Image {
	int width = 0, height = 0;
	std::vector<float> rgb;
	Image() = default;
	Image(int w, int h) : width(w), height(h), rgb(size_t(w) * size_t(h) * 3, 0.0f) {}
	float *at(int i, int j) { return &rgb[(size_t(j) * size_t(width) + size_t(i)) * 3]; }
	const float *at(int i, int j) const { return &rgb[(size_t(j) * size_t(width) + size_t(i)) * 3]; }
};

// Something that answers "what colour is seen at trace position (x, y)".
// Trace coordinates as in flipaa.h: pixel (i, j) is centred on (i, j) and
// covers [i-0.5, i+0.5] x [j-0.5, j+0.5].  Must be thread safe.
class Source {
public:
	virtual ~Source() = default;
	virtual void sample(double x, double y, float rgb[3]) const = 0;
	// Short name for the result table.
	virtual std::string name() const = 0;
	int width = 0, height = 0; // target image size
};

// ---- dense field playback (field.cpp) ----
class FieldSource : public Source {
public:
	// Loads an EXR (or any OIIO-readable float image) of (S*W) x (S*H).
	// Returns nullptr and sets err on failure.
	static std::unique_ptr<FieldSource> load(const std::string &path, int scale,
	                                         std::string &err);
	void sample(double x, double y, float rgb[3]) const override;
	std::string name() const override { return label; }
	// The shifted box reference: the box filter over the pixel, integrated
	// with the trapezoid rule on the dense lattice, i.e. weights
	// 1/2, 1, ..., 1, 1/2 over the (S+1)^2 dense points of each pixel
	// (shifted by the same +1/(2S) pixel as the playback, see field.cpp),
	// indices clamped at the field border.
	Image reference() const;
	uint64_t rounded() const { return nrounded.load(); }
	void reset_rounded() { nrounded = 0; }

	int scale = 1;
	int dense_w = 0, dense_h = 0;
	std::vector<float> dense; // dense_w * dense_h * 3
	std::string label;

private:
	int index(double pos, int limit) const;
	mutable std::atomic<uint64_t> nrounded{0};
};

// ---- analytic scenes (scenes.cpp) ----
// Names of the analytic scenes, in table order.
const std::vector<std::string> &scene_names();
// nullptr if the name is unknown.
std::unique_ptr<Source> make_scene(const std::string &name, int width, int height);
// Brute-force reference: 64x64 stratified samples per pixel, each jittered
// inside its stratum by a fixed-seed hash.  Cached as EXR in cache_dir (if
// not empty) under a name keyed by scene, size and sample count.
Image scene_reference(const Source &scene, const std::string &scene_name,
                      const std::string &cache_dir, int threads, bool verbose);
// Version of the scene definitions; part of the cache key.
constexpr int kSceneVersion = 1;
constexpr int kReferenceGrid = 64;

// ---- integer hash used for jitter (scenes.cpp) ----
uint32_t hash4(uint32_t a, uint32_t b, uint32_t c, uint32_t d);
inline double hash_unit(uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
	return double(hash4(a, b, c, d) >> 8) * (1.0 / 16777216.0);
}

// ---- rendering (render.cpp) ----
struct RenderResult {
	Image image;
	std::vector<uint8_t> counts; // samples per pixel, width*height
	uint64_t rays = 0;           // total rays traced
	uint64_t pixels = 0;
	uint64_t refined = 0;        // pixels refined (kernel) or 0
	uint64_t escalated = 0;
	double threshold = -1.0;     // kernel threshold (metric units), -1 if none
	flipaa_stats stats{};
	double seconds = 0.0;
	std::string error;           // empty on success
	std::string check_failures;  // kernel bookkeeping inconsistencies, empty if none
};

// Anchors: "noaa" (centre sample), "grid10" (3x3 stratum centres + the
// centre, equal weights, like POV-Ray +AM1 +A0.0 +R3 without jitter),
// "rooks8" (the standard 8x rotated/N-rooks MSAA positions).
const std::vector<std::string> &anchor_names();
bool is_anchor(const std::string &name);
RenderResult render_anchor(const Source &src, const std::string &anchor, int threads);

// Stock POV-Ray anti-aliasing played on a source (stock.cpp): the seven
// settings of the corpus by their corpus-report names (stock_names()), and
// any "am1-|am2-" + "default" (+A0.3) | "a<T>" | "uniform" (+A0.0) +
// optionally "-r<R>" (default +R3).
struct StockSetting {
	int method = 2;         // 1: +AM1, 2: +AM2
	double threshold = 0.3; // +A, 0..1
	int depth = 3;          // +R, 1..9
};
const std::vector<std::string> &stock_names();
// false: not a stock name; true with err set: a stock name that is wrong
bool parse_stock(const std::string &name, StockSetting &s, std::string &err);
// gamma: the antialias gamma the colours are compared at (POV-Ray's +AG)
RenderResult render_stock(const Source &src, const StockSetting &s, double gamma);

struct KernelOptions {
	flipaa_config cfg{};
	int threads = 1;
	int tile = 32;
};
RenderResult render_kernel(const Source &src, const KernelOptions &opt);

// ---- scoring and output (metrics.cpp) ----
// Errors are computed on the display encoding POV-Ray writes by default to
// PNG: linear working-space value clamped to [0,1], raised to 1/2.2 and
// quantised to 8 bits.  RMSE/PSNR/max are over all three channels (units of
// full scale, 1.0 = 255/255); the shares count pixels where any channel is
// off by more than 2/255 (resp. 8/255).  The linear metrics (clamped [0,1],
// not quantised) are given alongside.
struct Metrics {
	double rmse = 0, psnr = 0, maxerr = 0;
	double share2 = 0, share8 = 0;           // fraction of pixels
	double missed8 = -1;                     // fraction of pixels off by > 8/255
	                                         // that were not refined; -1: no counts
	double lin_rmse = 0, lin_psnr = 0, lin_maxerr = 0;
};
constexpr double kDisplayGamma = 2.2;
// counts (may be null): samples per pixel; a pixel with at most
// `unrefined_max` samples counts as not refined (for missed8).
Metrics score(const Image &img, const Image &ref, const std::vector<uint8_t> *counts = nullptr,
              int unrefined_max = 0);

bool write_image(const Image &img, const std::string &path, std::string &err);
bool write_counts(const std::vector<uint8_t> &counts, int w, int h,
                  const std::string &path, std::string &err);
bool read_image(const std::string &path, Image &img, std::string &err);

} // namespace harness

// Run f(0) .. f(n-1) on `threads` threads (the caller's thread among them),
// each k taken once from a shared counter.
template <class F> void parallel_for(int n, int threads, F f)
{
	std::atomic<int> next{0};
	auto work = [&]() {
		for (;;) {
			int k = next.fetch_add(1);
			if (k >= n)
				return;
			f(k);
		}
	};
	std::vector<std::thread> pool;
	for (int t = 1; t < threads; ++t)
		pool.emplace_back(work);
	work();
	for (auto &t : pool)
		t.join();
}

#endif
