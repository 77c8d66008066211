// render.cpp - anchors (fixed sampling patterns) and the libflipaa driver.
//
// Copyright (C) 2026 the flipaa authors.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "harness.h"

namespace harness {

namespace {

double now_seconds()
{
	using clock = std::chrono::steady_clock;
	return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

// Pattern points (u, v) in [0,1]^2 of one anchor.
std::vector<std::pair<double, double>> anchor_points(const std::string &name)
{
	std::vector<std::pair<double, double>> p;
	if (name == "noaa") {
		p.push_back({0.5, 0.5});
	} else if (name == "grid10") {
		// POV-Ray +AM1 +R3 without jitter: the centre sample plus a 3x3
		// grid at the stratum centres, all weighted equally.
		p.push_back({0.5, 0.5});
		for (int b = 0; b < 3; ++b)
			for (int a = 0; a < 3; ++a)
				p.push_back({(a + 0.5) / 3.0, (b + 0.5) / 3.0});
	} else if (name == "rooks8") {
		// The standard 8x multisample positions, in 1/16 pixel from the
		// centre; x and y are each a permutation of odd sixteenths.
		static const int off[8][2] = {{1, -3}, {-1, 3}, {5, 1}, {-3, -5},
		                              {-5, 5}, {-7, -1}, {3, 7}, {7, -7}};
		for (auto &o : off)
			p.push_back({(8 + o[0]) / 16.0, (8 + o[1]) / 16.0});
	}
	return p;
}

struct TraceCtx {
	const Source *src;
	std::atomic<uint64_t> rays{0};
	std::atomic<uint64_t> bad_active{0};   // args->active != popcount(valid)
	std::atomic<uint64_t> outside{0};      // positions outside the image
};

int trace_cb(const flipaa_trace_args *a)
{
	TraceCtx *ctx = static_cast<TraceCtx *>(a->user);
	const Source *s = ctx->src;
	int n = 0;
	uint64_t out = 0;
	for (int k = 0; k < 4; ++k) {
		if (!a->valid[k])
			continue;
		++n;
		double x = a->x[k], y = a->y[k];
		if (!(x >= -0.5 - 1e-9 && x <= s->width - 0.5 + 1e-9 && y >= -0.5 - 1e-9 &&
		      y <= s->height - 0.5 + 1e-9))
			++out;
		float c[3];
		s->sample(x, y, c);
		a->r[k] = c[0];
		a->g[k] = c[1];
		a->b[k] = c[2];
		a->f[k] = 0.0f;
		a->t[k] = 0.0f;
	}
	ctx->rays.fetch_add(uint64_t(n), std::memory_order_relaxed);
	if (n != a->active)
		ctx->bad_active.fetch_add(1, std::memory_order_relaxed);
	if (out)
		ctx->outside.fetch_add(out, std::memory_order_relaxed);
	return 0;
}

} // namespace

const std::vector<std::string> &anchor_names()
{
	static const std::vector<std::string> names = {"noaa", "grid10", "rooks8"};
	return names;
}

bool is_anchor(const std::string &name)
{
	for (auto &n : anchor_names())
		if (n == name)
			return true;
	return false;
}

RenderResult render_anchor(const Source &src, const std::string &anchor, int threads)
{
	RenderResult r;
	auto pts = anchor_points(anchor);
	if (pts.empty()) {
		r.error = "unknown anchor " + anchor;
		return r;
	}
	const int W = src.width, H = src.height;
	r.image = Image(W, H);
	r.counts.assign(size_t(W) * size_t(H), uint8_t(pts.size()));
	double t0 = now_seconds();
	parallel_for(H, threads, [&](int j) {
		for (int i = 0; i < W; ++i) {
			double acc[3] = {0, 0, 0};
			for (auto &p : pts) {
				float c[3];
				src.sample(i - 0.5 + p.first, j - 0.5 + p.second, c);
				acc[0] += c[0];
				acc[1] += c[1];
				acc[2] += c[2];
			}
			float *o = r.image.at(i, j);
			for (int k = 0; k < 3; ++k)
				o[k] = float(acc[k] / double(pts.size()));
		}
	});
	r.seconds = now_seconds() - t0;
	r.pixels = uint64_t(W) * uint64_t(H);
	r.rays = r.pixels * pts.size();
	return r;
}

namespace {

std::string status_msg(const char *what, flipaa_status st)
{
	return std::string(what) + ": " + flipaa_status_string(st) + " (" +
	       std::to_string(int(st)) + ")";
}

// One frame through the kernel.  prev_mean >= 0: PREVIOUS mode's mean.
RenderResult kernel_frame(const Source &src, const KernelOptions &opt, double prev_mean,
                          double *mean_out)
{
	RenderResult r;
	const int W = src.width, H = src.height;
	flipaa_frame *frame = nullptr;
	flipaa_status st = flipaa_frame_create(&opt.cfg, W, H, nullptr, &frame);
	if (st != FLIPAA_OK) {
		r.error = status_msg("flipaa_frame_create", st);
		return r;
	}
	if (prev_mean >= 0.0) {
		st = flipaa_frame_set_previous_mean(frame, prev_mean);
		if (st != FLIPAA_OK) {
			r.error = status_msg("flipaa_frame_set_previous_mean", st);
			flipaa_frame_destroy(frame);
			return r;
		}
	}
	std::vector<flipaa_rect> tiles;
	const int T = opt.tile > 0 ? opt.tile : 32;
	for (int y = 0; y < H; y += T)
		for (int x = 0; x < W; x += T)
			tiles.push_back({x, y, std::min(x + T, W), std::min(y + T, H)});

	std::vector<float> out(size_t(W) * size_t(H) * 5, 0.0f);
	r.counts.assign(size_t(W) * size_t(H), 0);
	TraceCtx ctx;
	ctx.src = &src;
	std::mutex mu;
	flipaa_stats total{};
	flipaa_status first_err = FLIPAA_OK;
	const char *err_where = "";

	auto run_pass = [&](bool presample) {
		parallel_for(int(tiles.size()), opt.threads, [&](int k) {
			const flipaa_rect &t = tiles[size_t(k)];
			flipaa_stats s{};
			flipaa_status e;
			if (presample) {
				e = flipaa_presample(frame, &t, trace_cb, &ctx, &s);
			} else {
				size_t off = size_t(t.y0) * size_t(W) + size_t(t.x0);
				e = flipaa_render_tile(frame, &t, trace_cb, &ctx, out.data() + off * 5,
				                       size_t(W) * 5, r.counts.data() + off, size_t(W), &s);
			}
			std::lock_guard<std::mutex> lock(mu);
			flipaa_stats_add(&total, &s);
			if (e != FLIPAA_OK && first_err == FLIPAA_OK) {
				first_err = e;
				err_where = presample ? "flipaa_presample" : "flipaa_render_tile";
			}
		});
	};

	double t0 = now_seconds();
	if (opt.cfg.threshold_mode == FLIPAA_THRESHOLD_FRAME) {
		run_pass(true);
		if (first_err == FLIPAA_OK) {
			st = flipaa_frame_finish_presample(frame);
			if (st != FLIPAA_OK) {
				first_err = st;
				err_where = "flipaa_frame_finish_presample";
			}
		}
	}
	if (first_err == FLIPAA_OK)
		run_pass(false);
	r.seconds = now_seconds() - t0;
	if (first_err != FLIPAA_OK) {
		r.error = status_msg(err_where, first_err);
		flipaa_frame_destroy(frame);
		return r;
	}
	double thr = -1.0;
	if (flipaa_frame_threshold(frame, &thr) == FLIPAA_OK)
		r.threshold = thr;
	if (mean_out) {
		double m = -1.0;
		*mean_out = flipaa_frame_mean(frame, &m) == FLIPAA_OK ? m : -1.0;
	}
	flipaa_frame_destroy(frame);

	r.image = Image(W, H);
	for (size_t p = 0; p < size_t(W) * size_t(H); ++p)
		for (int c = 0; c < 3; ++c)
			r.image.rgb[p * 3 + size_t(c)] = out[p * 5 + size_t(c)];
	r.stats = total;
	r.pixels = total.pixels;
	r.rays = total.primary_rays + total.refine_rays + total.escalate_rays;
	r.refined = total.pixels_refined;
	r.escalated = total.pixels_escalated;

	// Cross-checks of the kernel's bookkeeping against what the callback saw.
	std::string warn;
	if (ctx.rays.load() != r.rays)
		warn += " rays traced by the callback (" + std::to_string(ctx.rays.load()) +
		        ") != primary+refine+escalate (" + std::to_string(r.rays) + ");";
	if (ctx.rays.load() != total.active_lanes)
		warn += " active_lanes (" + std::to_string(total.active_lanes) +
		        ") != rays seen;";
	if (ctx.bad_active.load())
		warn += " " + std::to_string(ctx.bad_active.load()) +
		        " packets with active != number of valid lanes;";
	if (ctx.outside.load())
		warn += " " + std::to_string(ctx.outside.load()) + " positions outside the image;";
	if (r.pixels != uint64_t(W) * uint64_t(H))
		warn += " stats.pixels (" + std::to_string(r.pixels) + ") != W*H;";
	if (opt.cfg.threshold_mode == FLIPAA_THRESHOLD_FRAME) {
		flipaa_rect win = {0, 0, W, H};
		uint64_t want = flipaa_unique_primary_samples(opt.cfg.primary, &win);
		if (total.primary_rays != want)
			warn += " FRAME mode primary_rays (" + std::to_string(total.primary_rays) +
			        ") != flipaa_unique_primary_samples (" + std::to_string(want) + ");";
	}
	for (size_t p = 0; p < r.counts.size(); ++p)
		if (r.counts[p] == 0) {
			warn += " pixel without samples in the count map;";
			break;
		}
	r.check_failures = warn;
	return r;
}

} // namespace

RenderResult render_kernel(const Source &src, const KernelOptions &opt)
{
	if (opt.cfg.threshold_mode == FLIPAA_THRESHOLD_PREVIOUS) {
		// A still frame played twice: the first frame (threshold_fixed)
		// gives the mean, the second frame is the one reported.
		double mean = -1.0;
		RenderResult first = kernel_frame(src, opt, -1.0, &mean);
		if (!first.error.empty())
			return first;
		if (mean < 0.0) {
			first.error = "flipaa_frame_mean failed after the first frame";
			return first;
		}
		return kernel_frame(src, opt, mean, nullptr);
	}
	return kernel_frame(src, opt, -1.0, nullptr);
}

} // namespace harness
