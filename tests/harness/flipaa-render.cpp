// flipaa-render - standalone harness for libflipaa.
//
// Copyright (C) 2026 the flipaa authors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Renders an image through the kernel with a trace callback that either
// plays back a dense no-AA field (--field; dense-field playback, harness.h)
// or evaluates an analytic scene (--scene), and prints result rows
// (rays/pixel, refined share, error against the reference) for the kernel
// and for fixed anchors.
// Run with --help for the options.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "harness.h"

using namespace harness;

namespace {

const char *kUsage =
	"usage: flipaa-render (--field FILE.exr --scale S | --scene NAME --size WxH) [options]\n"
	"\n"
	"source\n"
	"  --field FILE     dense no-AA render (S*W x S*H, linear float, e.g. POV-Ray +FE)\n"
	"  --scale S        its scale factor over the target image\n"
	"  --scene NAME     analytic scene: zoneplate siemens lines checker shadow\n"
	"                   highlights ramp flat\n"
	"  --size WxH       target size of an analytic scene (default 160x120)\n"
	"  --cache DIR      where analytic references (64x64 stratified samples per\n"
	"                   pixel) are cached (default: $FLIPAA_REF_CACHE, else none)\n"
	"methods (rows; default: the anchors and one kernel row)\n"
	"  --method M       add a row; M is an anchor (noaa, grid10 = 3x3 grid + centre,\n"
	"                   rooks8 = 8 N-rooks), a preset name (@PRESETS@)\n"
	"                   'kernel' (the --preset plus overrides) or stock POV-Ray:\n"
	"                   am1-|am2- then default (+A0.3) | a<T> | uniform (+A0.0),\n"
	"                   optionally -r<R> (default +R3), e.g. am2-a0.1, am2-uniform-r2\n"
	"                   (stock.cpp: POV-Ray's rules, no jitter, one block)\n"
	"  --all            the anchors and the five presets\n"
	"  --stock          the corpus's seven stock settings (am1-default, am1-a0.1,\n"
	"                   am1-uniform-r3, am2-default, am2-a0.1, am2-uniform-r2,\n"
	"                   am2-uniform-r3), compared at --gamma (default 2.5, +AG's)\n"
	"kernel configuration (overrides apply to every kernel row)\n"
	"  --preset NAME    base preset of the 'kernel' row (default fast)\n"
	"  --primary tri|quad|corners  --refine none|rgss4|nrooks16|tree  --escalate none|rgss4|nrooks16\n"
	"  --depth N        tree refinement: finest cell 1/2^N px (1..4)\n"
	"  --mode @MODES@ (previous: the frame is played twice, the\n"
	"                   second one reported)\n"
	"  --thr-scale X  --thr-floor X  --thr-cap X  --thr-fixed X  --esc-scale X\n"
	"  --primary-weight W  weight of primary samples in refined pixels (0..1)\n"
	"  --gamma G  --jitter J  --transmit\n"
	"  --block2x2  --quadrants  --noise  --edge  --halo  --no-flags  --isa @ISAS@\n"
	"                   (each flag replaces the preset's flags: list them all)\n"
	"  --threads N      tiles rendered by N threads (default 1)\n"
	"  --tile N         tile size in pixels (default 32)\n"
	"output\n"
	"  --out FILE       image of the first kernel row (else of the only row):\n"
	"                   .png/.tif = display-encoded 8-bit, .exr = linear float\n"
	"  --counts FILE    its sample-count map (grey, scaled to the largest count)\n"
	"  --out-dir DIR    every row: DIR/<source>-<method>.png, .exr, -counts.png\n"
	"  --ref FILE       write the reference image\n"
	"  --format table|kv  (default table; kv = one key=value line per row)\n"
	"  --no-header      omit the table header\n"
	"  --show-config    print each kernel row's configuration (stderr)\n"
	"checks (exit status 3 when one fails)\n"
	"  kernel bookkeeping is always checked: rays seen by the callback against\n"
	"  flipaa_stats, active lanes, positions inside the image, every pixel\n"
	"  sampled, FRAME-mode primary rays = flipaa_unique_primary_samples\n"
	"  --check-tiling   render every kernel row again with 2 threads and 7x7\n"
	"                   tiles and require bit-identical images and counts\n"
	"\n"
	"Errors are on the display encoding of POV-Ray's default PNG output: linear\n"
	"value clamped to [0,1], ^(1/2.2), quantised to 8 bits; RMSE/PSNR/max over\n"
	"R, G, B in units of full scale; >2 and >8 = share of pixels with a channel\n"
	"off by more than 2/255 and 8/255.  linPSNR: clamped linear values.\n";

// The library's names of values 0 .. count-1 of an enum, joined by sep.
template <class E> std::string names(const char *(*name)(E), int count, const char *sep)
{
	std::string s;
	for (int v = 0; v < count; ++v)
		s += std::string(v ? sep : "") + name(E(v));
	return s;
}

std::string usage_text()
{
	std::string u = kUsage;
	const std::pair<const char *, std::string> fill[] = {
		{"@PRESETS@", names(flipaa_preset_name, FLIPAA_PRESET_COUNT, ", ")},
		{"@MODES@", names(flipaa_threshold_mode_name, FLIPAA_THRESHOLD_MODE_COUNT, "|")},
		{"@ISAS@", names(flipaa_isa_name, FLIPAA_ISA_COUNT, "|")},
	};
	for (auto &f : fill)
		u.replace(u.find(f.first), std::strlen(f.first), f.second);
	return u;
}

[[noreturn]] void usage_error(const std::string &msg)
{
	std::fprintf(stderr, "flipaa-render: %s\n(see --help)\n", msg.c_str());
	std::exit(1);
}

double parse_double(const char *opt, const char *s)
{
	char *end = nullptr;
	errno = 0;
	double v = std::strtod(s, &end);
	if (errno || end == s || *end)
		usage_error(std::string("bad number for ") + opt + ": " + s);
	return v;
}

int parse_int(const char *opt, const char *s)
{
	char *end = nullptr;
	errno = 0;
	long v = std::strtol(s, &end, 10);
	if (errno || end == s || *end || v < -1000000 || v > 1000000)
		usage_error(std::string("bad integer for ") + opt + ": " + s);
	return int(v);
}

flipaa_refine parse_refine(const char *s)
{
	if (!std::strcmp(s, "none")) return FLIPAA_REFINE_NONE;
	if (!std::strcmp(s, "rgss4")) return FLIPAA_REFINE_RGSS4;
	if (!std::strcmp(s, "nrooks16")) return FLIPAA_REFINE_NROOKS16;
	if (!std::strcmp(s, "tree")) return FLIPAA_REFINE_TREE;
	usage_error(std::string("bad refinement: ") + s);
}

// Config overrides, applied on top of a preset.
struct Overrides {
	bool primary = false, refine = false, escalate = false, mode = false;
	bool thr_scale = false, thr_floor = false, thr_cap = false, thr_fixed = false;
	bool esc_scale = false, pweight = false, gamma = false, jitter = false;
	bool transmit = false, flags = false, isa = false, depth = false;
	flipaa_config v{};
	bool any() const
	{
		return primary || refine || escalate || mode || thr_scale || thr_floor || thr_cap ||
		       thr_fixed || esc_scale || pweight || gamma || jitter || transmit || flags || isa || depth;
	}
	void apply(flipaa_config &c) const
	{
		if (primary) c.primary = v.primary;
		if (refine) c.refine = v.refine;
		if (escalate) c.escalate = v.escalate;
		if (mode) c.threshold_mode = v.threshold_mode;
		if (thr_scale) c.threshold_scale = v.threshold_scale;
		if (thr_floor) c.threshold_floor = v.threshold_floor;
		if (thr_cap) c.threshold_cap = v.threshold_cap;
		if (thr_fixed) c.threshold_fixed = v.threshold_fixed;
		if (esc_scale) c.escalate_scale = v.escalate_scale;
		if (pweight) c.primary_weight = v.primary_weight;
		if (gamma) c.gamma = v.gamma;
		if (jitter) c.jitter = v.jitter;
		if (transmit) c.use_transmit = v.use_transmit;
		if (flags) c.flags = v.flags;
		if (isa) c.isa = v.isa;
		if (depth) c.tree_depth = v.tree_depth;
	}
};

struct Row {
	std::string source, method;
	RenderResult res;
	Metrics m;
	uint64_t rounded = 0;
	bool kernel = false;
	int kprim = 0;      // primary samples per pixel of a kernel row
};

void print_header()
{
	std::printf("%-18s %-12s %8s %8s %8s %9s %8s %7s %7s %7s %8s %8s %9s\n", "source", "method",
	            "rays/px", "refined", "escal.", "threshold", "RMSE", "PSNR", "max", ">2/255",
	            ">8/255", "missed8", "linPSNR");
}

void print_row(const Row &r, bool kv, bool field)
{
	double px = r.res.pixels ? double(r.res.pixels) : 1.0;
	double rays = double(r.res.rays) / px;
	double ref = double(r.res.refined) / px, esc = double(r.res.escalated) / px;
	if (kv) {
		std::printf("source=%s method=%s rays=%.4f refined=%.4f escalated=%.4f threshold=%.6g "
		            "rmse=%.6f psnr=%.3f max=%.5f share2=%.5f share8=%.5f missed8=%.5f "
		            "lin_rmse=%.6f lin_psnr=%.3f rounded=%llu seconds=%.3f\n",
		            r.source.c_str(), r.method.c_str(), rays, ref, esc, r.res.threshold,
		            r.m.rmse, r.m.psnr, r.m.maxerr, r.m.share2, r.m.share8, r.m.missed8, r.m.lin_rmse,
		            r.m.lin_psnr, (unsigned long long)r.rounded, r.res.seconds);
	} else {
		char thr[32];
		if (r.res.threshold >= 0)
			std::snprintf(thr, sizeof thr, "%9.5f", r.res.threshold);
		else
			std::snprintf(thr, sizeof thr, "%9s", "-");
		char refs[16], escs[16];
		if (r.kernel) {
			std::snprintf(refs, sizeof refs, "%7.2f%%", 100 * ref);
			std::snprintf(escs, sizeof escs, "%7.2f%%", 100 * esc);
		} else {
			std::snprintf(refs, sizeof refs, "%8s", "-");
			std::snprintf(escs, sizeof escs, "%8s", "-");
		}
		char missed[16];
		if (r.m.missed8 >= 0)
			std::snprintf(missed, sizeof missed, "%7.2f%%", 100 * r.m.missed8);
		else
			std::snprintf(missed, sizeof missed, "%8s", "-");
		std::printf("%-18s %-12s %8.3f %s %s %s %8.5f %7.2f %7.4f %6.2f%% %7.2f%% %s %9.2f",
		            r.source.c_str(), r.method.c_str(), rays, refs, escs, thr, r.m.rmse,
		            r.m.psnr, r.m.maxerr, 100 * r.m.share2, 100 * r.m.share8, missed,
		            r.m.lin_psnr);
		if (field)
			std::printf("  rounded=%llu", (unsigned long long)r.rounded);
		std::printf("\n");
	}
	std::fflush(stdout);
}

bool ensure_dir(const std::string &d)
{
	if (d.empty())
		return true;
	if (mkdir(d.c_str(), 0777) == 0 || errno == EEXIST)
		return true;
	std::fprintf(stderr, "flipaa-render: cannot create %s: %s\n", d.c_str(), std::strerror(errno));
	return false;
}

} // namespace

int main(int argc, char **argv)
{
	std::string field, scene, cache, out, counts, out_dir, ref_out, format = "table";
	int fscale = 0, W = 160, H = 120, threads = 1, tile = 32;
	std::string preset_name = "fast";
	std::vector<std::string> methods;
	bool all = false, header = true, check_tiling = false, show_config = false;
	Overrides ov;
	if (const char *e = std::getenv("FLIPAA_REF_CACHE"))
		cache = e;

	for (int k = 1; k < argc; ++k) {
		std::string a = argv[k];
		auto val = [&]() -> const char * {
			if (k + 1 >= argc)
				usage_error("missing value for " + a);
			return argv[++k];
		};
		if (a == "--help" || a == "-h") {
			std::fputs(usage_text().c_str(), stdout);
			return 0;
		} else if (a == "--field") field = val();
		else if (a == "--scale") fscale = parse_int("--scale", val());
		else if (a == "--scene") scene = val();
		else if (a == "--size") {
			const char *s = val();
			if (std::sscanf(s, "%dx%d", &W, &H) != 2 || W < 1 || H < 1 || W > 16384 || H > 16384)
				usage_error(std::string("bad --size ") + s);
		} else if (a == "--cache") cache = val();
		else if (a == "--method") methods.push_back(val());
		else if (a == "--all") all = true;
		else if (a == "--preset") preset_name = val();
		else if (a == "--primary") {
			std::string s = val();
			ov.primary = true;
			if (s == "tri" || s == "fliptri") ov.v.primary = FLIPAA_PRIMARY_FLIPTRI;
			else if (s == "quad" || s == "flipquad") ov.v.primary = FLIPAA_PRIMARY_FLIPQUAD;
			else if (s == "corners") ov.v.primary = FLIPAA_PRIMARY_CORNERS;
			else usage_error("bad --primary " + s);
		} else if (a == "--refine") { ov.refine = true; ov.v.refine = parse_refine(val()); }
		else if (a == "--escalate") { ov.escalate = true; ov.v.escalate = parse_refine(val()); }
		else if (a == "--mode") {
			const char *s = val();
			ov.mode = true;
			if (flipaa_threshold_mode_from_name(s, &ov.v.threshold_mode) != FLIPAA_OK)
				usage_error(std::string("bad --mode ") + s + " (valid: " +
				            names(flipaa_threshold_mode_name, FLIPAA_THRESHOLD_MODE_COUNT, ", ") + ")");
		} else if (a == "--thr-scale") { ov.thr_scale = true; ov.v.threshold_scale = parse_double(a.c_str(), val()); }
		else if (a == "--thr-floor") { ov.thr_floor = true; ov.v.threshold_floor = parse_double(a.c_str(), val()); }
		else if (a == "--thr-cap") { ov.thr_cap = true; ov.v.threshold_cap = parse_double(a.c_str(), val()); }
		else if (a == "--thr-fixed") { ov.thr_fixed = true; ov.v.threshold_fixed = parse_double(a.c_str(), val()); }
		else if (a == "--esc-scale") { ov.esc_scale = true; ov.v.escalate_scale = parse_double(a.c_str(), val()); }
		else if (a == "--primary-weight") { ov.pweight = true; ov.v.primary_weight = parse_double(a.c_str(), val()); }
		else if (a == "--gamma") { ov.gamma = true; ov.v.gamma = parse_double(a.c_str(), val()); }
		else if (a == "--jitter") { ov.jitter = true; ov.v.jitter = parse_double(a.c_str(), val()); }
		else if (a == "--transmit") { ov.transmit = true; ov.v.use_transmit = 1; }
		else if (a == "--block2x2") { ov.flags = true; ov.v.flags |= FLIPAA_FLAG_BLOCK2X2; }
		else if (a == "--quadrants") { ov.flags = true; ov.v.flags |= FLIPAA_FLAG_QUADRANTS; }
		else if (a == "--noise") { ov.flags = true; ov.v.flags |= FLIPAA_FLAG_NOISE; }
		else if (a == "--edge") { ov.flags = true; ov.v.flags |= FLIPAA_FLAG_EDGE; }
		else if (a == "--halo") { ov.flags = true; ov.v.flags |= FLIPAA_FLAG_HALO; }
		else if (a == "--depth") { ov.depth = true; ov.v.tree_depth = parse_int("--depth", val()); }
		else if (a == "--no-flags") { ov.flags = true; ov.v.flags = 0; }
		else if (a == "--isa") {
			const char *s = val();
			ov.isa = true;
			if (flipaa_isa_from_name(s, &ov.v.isa) != FLIPAA_OK)
				usage_error(std::string("bad --isa ") + s + " (valid: " +
				            names(flipaa_isa_name, FLIPAA_ISA_COUNT, ", ") + ")");
		} else if (a == "--threads") threads = parse_int("--threads", val());
		else if (a == "--tile") tile = parse_int("--tile", val());
		else if (a == "--out") out = val();
		else if (a == "--counts") counts = val();
		else if (a == "--out-dir") out_dir = val();
		else if (a == "--ref") ref_out = val();
		else if (a == "--format") format = val();
		else if (a == "--no-header") header = false;
		else if (a == "--check-tiling") check_tiling = true;
		else if (a == "--show-config") show_config = true;
		else if (a == "--stock") {
			for (auto &n : stock_names())
				methods.push_back(n);
		}
		else usage_error("unknown option " + a);
	}
	if (field.empty() == scene.empty())
		usage_error("give exactly one of --field and --scene");
	if (!field.empty() && fscale < 1)
		usage_error("--field needs --scale S (S >= 1)");
	if (threads < 1 || threads > 256)
		usage_error("--threads must be 1..256");
	if (tile < 1)
		usage_error("--tile must be >= 1");
	if (format != "table" && format != "kv")
		usage_error("--format is table or kv");
	flipaa_preset base_preset;
	if (flipaa_preset_from_name(preset_name.c_str(), &base_preset) != FLIPAA_OK)
		usage_error("unknown preset '" + preset_name + "' (valid: " +
		            names(flipaa_preset_name, FLIPAA_PRESET_COUNT, ", ") + ")");

	if (all) {
		for (auto &n : anchor_names())
			methods.push_back(n);
		for (int p = 0; p < FLIPAA_PRESET_COUNT; ++p)
			methods.push_back(flipaa_preset_name(flipaa_preset(p)));
	}
	for (const std::string &m : methods) {
		StockSetting ss;
		std::string err;
		if (parse_stock(m, ss, err) && !err.empty())
			usage_error(err);
	}
	if (methods.empty()) {
		for (auto &n : anchor_names())
			methods.push_back(n);
		methods.push_back("kernel");
	}

	// ---- source and reference ----
	std::unique_ptr<Source> src;
	FieldSource *fsrc = nullptr;
	Image ref;
	if (!field.empty()) {
		std::string err;
		std::unique_ptr<FieldSource> f = FieldSource::load(field, fscale, err);
		if (!f) {
			std::fprintf(stderr, "flipaa-render: %s\n", err.c_str());
			return 1;
		}
		ref = f->reference();
		fsrc = f.get();
		src = std::move(f);
	} else {
		src = make_scene(scene, W, H);
		if (!src)
			usage_error("unknown scene " + scene);
		if (!ensure_dir(cache))
			return 1;
		ref = scene_reference(*src, scene, cache, threads, false);
	}
	if (!ref_out.empty()) {
		std::string err;
		if (!write_image(ref, ref_out, err)) {
			std::fprintf(stderr, "flipaa-render: %s: %s\n", ref_out.c_str(), err.c_str());
			return 1;
		}
	}
	if (!ensure_dir(out_dir))
		return 1;

	// ---- rows ----
	if (format == "table" && header) {
		if (fsrc)
			std::printf("# field %s: %dx%d target, scale %d; reference: shifted box "
			            "(trapezoid over (S+1)^2 dense points)\n",
			            src->name().c_str(), src->width, src->height, fsrc->scale);
		else
			std::printf("# scene %s: %dx%d; reference: %dx%d jittered stratified samples/px\n",
			            src->name().c_str(), src->width, src->height, kReferenceGrid,
			            kReferenceGrid);
		print_header();
	}
	int status = 0;
	bool wrote_single = false;
	for (const std::string &m : methods) {
		Row row;
		row.source = src->name();
		row.method = m;
		if (fsrc)
			fsrc->reset_rounded();
		StockSetting ss;
		std::string serr;
		if (is_anchor(m)) {
			row.res = render_anchor(*src, m, threads);
		} else if (parse_stock(m, ss, serr)) {
			// POV-Ray's default antialias gamma unless --gamma says otherwise
			row.res = render_stock(*src, ss, ov.gamma ? ov.v.gamma : 2.5);
		} else {
			flipaa_preset p = base_preset;
			if (m != "kernel" && flipaa_preset_from_name(m.c_str(), &p) != FLIPAA_OK)
				usage_error("unknown method " + m);
			KernelOptions ko;
			flipaa_status st = flipaa_config_preset(&ko.cfg, p);
			if (st != FLIPAA_OK) {
				std::fprintf(stderr, "flipaa-render: flipaa_config_preset(%s): %s\n", m.c_str(),
				             flipaa_status_string(st));
				return 2;
			}
			ov.apply(ko.cfg);
			if (m == "kernel")
				row.method = std::string(flipaa_preset_name(p)) + (ov.any() ? "*" : "");
			else if (ov.any())
				row.method += "*";
			st = flipaa_config_check(&ko.cfg);
			if (st != FLIPAA_OK) {
				std::fprintf(stderr, "flipaa-render: configuration of %s rejected: %s\n",
				             m.c_str(), flipaa_status_string(st));
				return 2;
			}
			ko.threads = threads;
			ko.tile = tile;
			if (show_config) {
				const flipaa_config &c = ko.cfg;
				std::fprintf(stderr,
				             "config %s: primary=%d refine=%d escalate=%d mode=%d scale=%g "
				             "floor=%g cap=%g fixed=%g escalate_scale=%g "
				             "transmit=%d gamma=%g jitter=%g flags=0x%x isa=%d\n",
				             row.method.c_str(), int(c.primary), int(c.refine), int(c.escalate),
				             int(c.threshold_mode), c.threshold_scale, c.threshold_floor,
				             c.threshold_cap, c.threshold_fixed, c.escalate_scale,
				             c.use_transmit, c.gamma, c.jitter, c.flags,
				             int(c.isa));
			}
			row.res = render_kernel(*src, ko);
			row.kernel = true;
			row.kprim = ko.cfg.primary == FLIPAA_PRIMARY_FLIPTRI ? 3 : 4;
			if (row.res.error.empty() && check_tiling) {
				KernelOptions k2 = ko;
				k2.threads = 2;
				k2.tile = 7; // odd: tiles start on both pixel parities
				RenderResult r2 = render_kernel(*src, k2);
				if (!r2.error.empty() || r2.image.rgb != row.res.image.rgb ||
				    r2.counts != row.res.counts) {
					std::fprintf(stderr, "flipaa-render: %s: tiling check failed: image or "
					             "counts differ between tile %d/threads %d and tile 7/threads 2%s\n",
					             m.c_str(), tile, threads, r2.error.empty() ? "" : r2.error.c_str());
					status = 3;
				}
			}
		}
		if (!row.res.check_failures.empty()) {
			std::fprintf(stderr, "flipaa-render: %s: kernel check failed:%s\n", m.c_str(),
			             row.res.check_failures.c_str());
			status = 3;
		}
		if (!row.res.error.empty()) {
			std::fprintf(stderr, "flipaa-render: %s: %s\n", m.c_str(), row.res.error.c_str());
			status = 2;
			continue;
		}
		if (fsrc)
			row.rounded = fsrc->rounded();
		row.m = score(row.res.image, ref, row.kernel ? &row.res.counts : nullptr, row.kprim);
		print_row(row, format == "kv", fsrc != nullptr);

		std::string err;
		bool single_target = !wrote_single && (row.kernel || methods.size() == 1);
		if (single_target && (!out.empty() || !counts.empty())) {
			wrote_single = true;
			if (!out.empty() && !write_image(row.res.image, out, err))
				std::fprintf(stderr, "flipaa-render: %s: %s\n", out.c_str(), err.c_str()), status = 1;
			if (!counts.empty() &&
			    !write_counts(row.res.counts, src->width, src->height, counts, err))
				std::fprintf(stderr, "flipaa-render: %s: %s\n", counts.c_str(), err.c_str()), status = 1;
		}
		if (!out_dir.empty()) {
			std::string base = out_dir + "/" + row.source + "-" + row.method;
			if (!write_image(row.res.image, base + ".png", err) ||
			    !write_image(row.res.image, base + ".exr", err) ||
			    !write_counts(row.res.counts, src->width, src->height, base + "-counts.png", err))
				std::fprintf(stderr, "flipaa-render: %s: %s\n", base.c_str(), err.c_str()), status = 1;
		}
	}
	return status;
}
